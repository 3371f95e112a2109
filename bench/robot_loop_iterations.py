#!/usr/bin/env python3
"""How many iterations bc_oh needs for robot_loop.test's live loop (docs/your_robot.md).

For each of N fresh recordings (the test's own: sim_node in real time, the scripted expert,
`rosbag record` for 25 s, `copycat import-bag --robot`), trains bc_oh at each budget and lets
policy_node ~io:=standard drive the sim twice for 16 s, printing the arm's distance from the
expert's posture in each whole episode (the RMS over its second half, as the test measures it).
Runs its own master on port 11499:

    source devel/setup.bash && /usr/bin/python3 bench/robot_loop_iterations.py [recordings] [budgets]

e.g. `bench/robot_loop_iterations.py 5 3000,10000` (2026-12-24: 3 of 43 episodes beyond the
test's bar at 3k, none of 45 at 10k)."""
import math
import os
import shutil
import subprocess
import sys
import time
import unittest

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "test", "ros"))
import ros_test_util  # noqa: E402,F401  (ROS's modules on sys.path)
from ros_test_util import connected_topics, start_recorder  # noqa: E402

import robot_loop_test as rl  # noqa: E402
import rospy  # noqa: E402

BUDGETS = [3000, 10000]


class Budgets(rl.RobotLoop):
    def per_episode(self, since, until):
        with self.lock:
            states, starts = list(self.states), [s for s in self.starts if since <= s]
        out = []
        for a, b in zip(starts, starts[1:]):
            if b > until:
                break
            half = [q for t, q in states if a <= t < b]
            half = half[len(half) // 2:]
            out.append(round(math.sqrt(sum(sum((q[j] - x) ** 2 for j, x in rl.POSTURE.items()) / len(rl.POSTURE)
                                           for q in half) / len(half)), 3))
        return out

    def test_budgets(self):
        self.start(rl.rosrun("sim_node", "loop_sim", robot_config=rl.ROBOT, mode="realtime", rate_hz=100,
                             publish_tf="false", wait_for_subscribers=0, publish_clock="false"))
        self.wait_for("joint_states", lambda: len(self.states) > 0)
        raw = os.path.join(self.dir, "raw.bag")
        recorder = self.start(start_recorder(raw, "loop_record", rl.TOPICS))
        recorded = lambda: connected_topics("/loop_record", "/robot_loop_test")  # noqa: E731
        self.wait_for("the recorder", lambda: {"/joint_states", "/episode_start"} <= recorded())
        expert = self.start(rl.rosrun("scripted_expert", "loop_expert", robot_config=rl.ROBOT,
                                      reference=rl.REFERENCE))
        self.wait_for("the recorder on command", lambda: set(rl.TOPICS) <= recorded())
        time.sleep(rl.RECORD_S)
        self.stop(expert)
        self.stop(recorder)
        demos = os.path.join(self.dir, "demos.bag")
        self.run_copycat("import-bag", "--robot", rl.ROBOT, "--in", raw, "--out", demos,
                         "--marker-topic", "episode_start")
        for iterations in BUDGETS:
            policy = os.path.join(self.dir, "bc_oh_%d.ckpt" % iterations)
            self.run_copycat("train", "--method", "bc_oh", "--demos", demos, "--iterations", str(iterations),
                             "--out", policy)
            errors = []
            for k in range(2):
                node, began, ended = self.drive(policy, "drive_%d_%d" % (iterations, k), 16.0)
                errors += self.per_episode(began, ended)
                self.stop(node)
            print("RESULT bc_oh %d iterations: per-episode distance from the posture %s" % (iterations, errors),
                  flush=True)
        shutil.rmtree(self.dir)

    def test_record_import_train_and_drive(self):
        pass


def main():
    global BUDGETS
    recordings = int(sys.argv[1]) if len(sys.argv) > 1 else 5
    if len(sys.argv) > 2:
        BUDGETS = [int(b) for b in sys.argv[2].split(",")]
    os.environ["ROS_MASTER_URI"] = "http://localhost:11499"
    master = subprocess.Popen(["roscore", "-p", "11499"], stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL,
                              start_new_session=True)
    try:
        time.sleep(3)
        rospy.init_node("robot_loop_test")
        for _ in range(recordings):
            unittest.TextTestRunner(verbosity=0).run(Budgets("test_budgets"))
    finally:
        rl.stop_group(master)


if __name__ == "__main__":
    main()
