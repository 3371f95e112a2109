#!/usr/bin/env python3
"""Your robot, the whole loop over ROS with standard messages only (issues 39 and 40).

1. sim_node serves a robot file in real time and the scripted expert drives it to a posture
   (Float64MultiArray on command; each 3 s episode a step response from the reset);
2. a plain `rosbag record` of joint_states, command and episode_start;
3. `copycat import-bag --robot` makes demonstrations of it;
4. `copycat train` trains bc_oh and fca on them, and `copycat evaluate --robot` tracks them in
   closed loop: bc_oh far closer to the demonstrations than a zero command;
5. policy_node ~io:=standard with each policy drives the same sim: its commands are finite and
   within the robot file's limits, bc_oh's arm reaches the expert's posture (a zero command
   leaves it at its reset), and when joint_states stop, the commands stop within
   ~stale_after_s."""
import json
import math
import os
import re
import shutil
import subprocess
import tempfile
import threading
import time
import unittest

import ros_test_util  # noqa: F401  (ROS's modules on sys.path)
from ros_test_util import connected_topics, copycat, start_recorder, stop_group

import rospy  # noqa: E402
import rostest  # noqa: E402
from sensor_msgs.msg import JointState  # noqa: E402
from std_msgs.msg import Float64MultiArray, Header  # noqa: E402

DATA = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "data", "robots")
ROBOT = os.path.join(DATA, "three_link_arm_short.yaml")
REFERENCE = os.path.join(DATA, "three_link_arm_posture.yaml")
POSTURE = {"shoulder": 0.8, "elbow": -0.6}  # the reference's targets
LIMITS = [(-1.0, 1.0), (-1.0, 1.0)]
RECORD_S = 25.0
STALE_AFTER_S = 0.1
TOPICS = ["/joint_states", "/command", "/episode_start"]


def rosrun(node, name, **params):
    return subprocess.Popen(["rosrun", "copycat_imitation", node, "__name:=" + name] +
                            ["_%s:=%s" % kv for kv in params.items()], start_new_session=True)


class RobotLoop(unittest.TestCase):
    def setUp(self):
        self.lock = threading.Lock()
        self.states, self.commands, self.starts = [], [], []
        rospy.Subscriber("joint_states", JointState, self.on_state, queue_size=1000)
        rospy.Subscriber("command", Float64MultiArray, self.on_command, queue_size=1000)
        rospy.Subscriber("episode_start", Header, self.on_start, queue_size=100)
        self.dir = tempfile.mkdtemp(prefix="copycat_robot_loop_")
        self.procs = []

    def tearDown(self):
        for p in self.procs:
            stop_group(p)

    def on_state(self, m):
        with self.lock:
            self.states.append((time.time(), dict(zip(m.name, m.position))))

    def on_command(self, m):
        with self.lock:
            self.commands.append((time.time(), list(m.data)))

    def on_start(self, m):
        with self.lock:
            self.starts.append(time.time())

    def start(self, proc):
        self.procs.append(proc)
        return proc

    def stop(self, proc):
        stop_group(proc)
        self.procs.remove(proc)

    def wait_for(self, what, predicate, timeout=60.0):
        deadline = time.time() + timeout
        while not predicate():
            self.assertLess(time.time(), deadline, "timed out waiting for " + what)
            time.sleep(0.05)

    def run_copycat(self, *args):
        r = subprocess.run([copycat()] + list(args), capture_output=True, text=True, timeout=600)
        self.assertEqual(r.returncode, 0, "copycat %s failed:\n%s%s" % (args[0], r.stdout, r.stderr))
        return r.stdout

    def posture_error(self, since, until):
        """The RMS distance of the arm from the posture over the second half of each whole episode
        between `since` and `until` (after its step response), and that of its reset posture (what
        a zero command leaves it at)."""
        with self.lock:
            states, starts = list(self.states), [s for s in self.starts if since <= s]
        err, still = [], []
        for a, b in zip(starts, starts[1:]):
            if b > until:
                break
            episode = [q for t, q in states if a <= t < b]
            if not episode:
                continue
            for q in episode[len(episode) // 2:]:
                err.append(sum((q[j] - x) ** 2 for j, x in POSTURE.items()) / len(POSTURE))
                still.append(sum((episode[0][j] - x) ** 2 for j, x in POSTURE.items()) / len(POSTURE))
        self.assertGreater(len(err), 50, "no whole episode between %.1f and %.1f" % (since, until))
        return math.sqrt(sum(err) / len(err)), math.sqrt(sum(still) / len(still))

    def drive(self, policy, name, seconds):
        """policy_node ~io:=standard on `policy` for `seconds`; its commands in that time."""
        with self.lock:
            first = len(self.commands)
        node = self.start(rosrun("policy_node", name, io="standard", robot_config=ROBOT, policy=policy,
                                 stale_after_s=STALE_AFTER_S))
        self.wait_for(name + "'s commands", lambda: len(self.commands) > first + 10)
        began = time.time()
        time.sleep(seconds)
        ended = time.time()
        with self.lock:
            sent = [(t, c) for t, c in self.commands[first:] if began <= t <= ended]
        for _, c in sent:
            self.assertEqual(len(c), len(LIMITS), c)
            for x, (lo, hi) in zip(c, LIMITS):
                self.assertTrue(math.isfinite(x) and lo <= x <= hi, "%s: command %s outside the limits" % (name, c))
        rate = len(sent) / (ended - began)
        print("%s: %d commands in %.1f s (%.0f Hz; the control rate is 100 Hz)" % (name, len(sent), ended - began, rate))
        # Liveness, not timing: about one command per control period, none twice.
        self.assertGreater(rate, 50, name)
        self.assertLess(rate, 150, name)
        return node, began, ended

    def test_record_import_train_and_drive(self):
        print("files of this run (kept if it fails): " + self.dir)
        sim = self.start(rosrun("sim_node", "loop_sim", robot_config=ROBOT, mode="realtime", rate_hz=100,
                                publish_tf="false", wait_for_subscribers=0, publish_clock="false"))
        self.wait_for("joint_states", lambda: len(self.states) > 0)
        raw = os.path.join(self.dir, "raw.bag")
        recorder = self.start(start_recorder(raw, "loop_record", TOPICS))
        # The recorder connects to each topic once it has a publisher: the sim's first, then the
        # expert's command.
        recorded = lambda: connected_topics("/loop_record", "/robot_loop_test")  # noqa: E731
        self.wait_for("the recorder on the sim's topics", lambda: {"/joint_states", "/episode_start"} <= recorded())
        expert = self.start(rosrun("scripted_expert", "loop_expert", robot_config=ROBOT, reference=REFERENCE))
        self.wait_for("the recorder on command", lambda: set(TOPICS) <= recorded())
        time.sleep(RECORD_S)
        self.stop(expert)
        self.stop(recorder)
        self.assertTrue(os.path.exists(raw))

        demos = os.path.join(self.dir, "demos.bag")
        out = self.run_copycat("import-bag", "--robot", ROBOT, "--in", raw, "--out", demos,
                               "--marker-topic", "episode_start")
        print(out)
        m = re.search(r"(\d+) episodes, (\d+) ticks at 0\.0100 s \(hold\); (\d+) samples dropped", out)
        self.assertIsNotNone(m, out)
        self.assertGreaterEqual(int(m.group(1)), 6, out)  # 3 s episodes in 25 s (split at episode_start)
        self.assertEqual(int(m.group(3)), 0, out)

        policies = {}
        # bc_oh at 10k iterations: at 3k, some recordings gave a policy that in the live loop now and
        # then settled far from the posture (5 recordings, 2026-12-24: 3 of 43 episodes beyond the
        # bar below, up to 2.2 from the posture; at 10k none of 45, at most 0.15). fca only has to
        # command within the limits and stop.
        for method, iterations in (("bc_oh", 10000), ("fca", 3000)):
            policies[method] = os.path.join(self.dir, method + ".ckpt")
            self.run_copycat("train", "--method", method, "--demos", demos, "--iterations", str(iterations),
                             "--out", policies[method])
            ev = json.loads(self.run_copycat("evaluate", "--robot", ROBOT, "--policy", policies[method], "--demos",
                                             demos, "--all-demos", "--json"))
            print("%s closed-loop RMSE %.4f, zero command %.4f, open-loop replay %.4f" %
                  (method, ev["policy_rmse"], ev["zero_rmse"], ev["replay_rmse"]))
            # Measured 2026-12-22 on 4 recordings: bc_oh 0.03-0.05 against 0.56; fca 0.08-0.32.
            if method == "bc_oh":
                self.assertLess(ev["policy_rmse"], 0.5 * ev["zero_rmse"], method)
            # The open-loop replay is for scale only: how well it reproduces the recording depends on
            # when each command reached the sim's step in real time (0.0000 to 0.07 seen here).
            self.assertTrue(math.isfinite(ev["replay_rmse"]))

        # bc_oh drives the sim: the arm goes to the expert's posture, episode after episode.
        node, began, ended = self.drive(policies["bc_oh"], "loop_policy_bc_oh", 7.0)
        error, still = self.posture_error(began, ended)
        print("bc_oh: %.4f from the posture; a zero command leaves it %.4f away" % (error, still))
        self.assertLess(error, 0.5 * still)
        self.stop(node)
        # fca's commands too; then joint_states stop, and so do its commands.
        node, _, _ = self.drive(policies["fca"], "loop_policy_fca", 2.0)
        self.stop(sim)
        stopped = time.time()
        with self.lock:
            last_state = self.states[-1][0]
        time.sleep(1.0)
        with self.lock:
            late = [t for t, _ in self.commands if t > last_state + STALE_AFTER_S + 0.3]
        self.assertEqual(late, [], "commands %.3f s after the last joint_states" %
                         ((late[0] - last_state) if late else 0))
        print("joint_states stopped at %.3f; last command %.3f s after it" %
              (stopped, self.commands[-1][0] - last_state))
        # Passed: the bags and checkpoints (about 20 MB) go. A failed run keeps them in self.dir,
        # named at the start, to drive its policies again.
        shutil.rmtree(self.dir)


if __name__ == "__main__":
    rospy.init_node("robot_loop_test")
    rostest.rosrun("copycat_imitation", "robot_loop", RobotLoop)
