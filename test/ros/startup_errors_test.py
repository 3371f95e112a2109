#!/usr/bin/env python3
"""Every node that cannot start says why: on stderr, on /rosout, through roslaunch's console
and in roslaunch's per-process log file. Each node is started as a user would, with rosrun
(which also checks that rosrun finds the package's executables in the devel space)."""
import os
import signal
import subprocess
import tempfile
import threading
import time
import unittest

import ros_test_util  # noqa: F401,E402  (ROS's modules on sys.path)

import rospy  # noqa: E402
import rostest  # noqa: E402
from rosgraph_msgs.msg import Log  # noqa: E402

# (node, private parameters, what stderr and /rosout must say)
CASES = [
    ("sim_node", ["_robot:=bogus"], "unknown robot 'bogus'; expected one of: hopper"),
    ("sim_node", ["_model:=/nonexistent.xml"], "model file '/nonexistent.xml' does not exist"),
    ("sim_node", ["_bogus_param:=1"], "unknown parameter '/{name}/bogus_param'; /{name} takes: action_source"),
    ("sim_node", ["_mode:=fast"], "~mode is 'fast'; expected lockstep or realtime"),
    ("policy_node", ["_policy:=/nonexistent.ckpt"], "policy checkpoint '/nonexistent.ckpt' does not exist"),
    ("policy_node", ["_bogus:=1"], "unknown parameter '/{name}/bogus'"),
    ("expert_node", ["_robot:=bogus"], "unknown robot 'bogus'; expected one of"),
    ("expert_node", ["_expert:=/nonexistent.ckpt"], "checkpoint '/nonexistent.ckpt': cannot be opened"),
    ("expert_node", ["_bogus:=1"], "unknown parameter '/{name}/bogus'; /{name} takes: expert, robot"),
    ("demo_recorder", ["_robot:=bogus"], "unknown robot 'bogus'"),
    ("demo_recorder", ["_bogus:=1"], "unknown parameter '/{name}/bogus'"),
    ("trainer_node", ["_method:=bogus"], "unknown method 'bogus'; expected one of: bc_so"),
    ("trainer_node", ["_demos:=/nonexistent.bag"], "bag '/nonexistent.bag': cannot be opened (No such file"),
    ("trainer_node", ["_bogus:=1"], "unknown parameter '/{name}/bogus'"),
    ("dagger_node", ["_robot:=bogus"], "unknown robot 'bogus'"),
    ("dagger_node", ["_expert:=/nonexistent.ckpt"], "checkpoint '/nonexistent.ckpt': cannot be opened"),
    ("dagger_node", ["_bogus:=1"], "unknown parameter '/{name}/bogus'"),
]


class StartupErrors(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.lock = threading.Lock()
        cls.logs = []
        # /rosout_agg: what the rosout node received (it is the subscriber a failing node waits for).
        sub = rospy.Subscriber("/rosout_agg", Log, cls.on_log)
        until = time.time() + 30
        while sub.get_num_connections() == 0 and time.time() < until:  # else the first ones are lost
            time.sleep(0.05)
        assert sub.get_num_connections() > 0, "no connection to rosout's /rosout_agg"

    @classmethod
    def on_log(cls, m):
        with cls.lock:
            cls.logs.append(m)

    def rosout_has(self, name, text, timeout=10.0):
        until = time.time() + timeout
        while time.time() < until:
            with self.lock:
                if any(m.name == name and m.level == Log.FATAL and text in m.msg for m in self.logs):
                    return True
            time.sleep(0.05)
        return False

    def test_each_node_says_why_on_stderr_and_rosout(self):
        for k, (node, params, expected) in enumerate(CASES):
            name = "startup_case_%d" % k
            text = expected.format(name=name)
            p = subprocess.run(["rosrun", "copycat_imitation", node, "__name:=" + name] + params,
                               stdout=subprocess.PIPE, stderr=subprocess.PIPE, timeout=60,
                               universal_newlines=True)
            what = "%s %s: rc %d, stderr: %s" % (node, " ".join(params), p.returncode, p.stderr)
            self.assertEqual(p.returncode, 1, what)
            self.assertIn(text, p.stderr, what)
            self.assertIn("/" + name + ": ", p.stderr, what)  # the message names the node
            self.assertTrue(self.rosout_has("/" + name, text), "/rosout_agg lacks it: " + what)

    def test_rosrun_finds_the_command_line_tool(self):
        p = subprocess.run(["rosrun", "copycat_imitation", "copycat", "--help"], stdout=subprocess.PIPE,
                           stderr=subprocess.PIPE, timeout=60, universal_newlines=True)
        self.assertEqual(p.returncode, 0, p.stderr)
        self.assertIn("usage: copycat <command>", p.stdout)

    def test_a_nodelet_that_fails_says_why_and_fails_its_load(self):
        p = subprocess.run(["rosrun", "nodelet", "nodelet", "standalone", "copycat_imitation/PolicyNodelet",
                            "__name:=startup_nodelet", "_policy:=/nonexistent.ckpt"],
                           stdout=subprocess.PIPE, stderr=subprocess.PIPE, timeout=60, universal_newlines=True)
        self.assertNotEqual(p.returncode, 0, p.stderr)
        self.assertIn("/startup_nodelet: ~policy: policy checkpoint '/nonexistent.ckpt' does not exist",
                      p.stdout + p.stderr)

    def roslaunch(self, args, expected, log_dir):
        """Runs roslaunch until `expected` shows in its console output (or 90 s), then stops it."""
        env = dict(os.environ, ROS_LOG_DIR=log_dir)
        proc = subprocess.Popen(["roslaunch"] + args, stdout=subprocess.PIPE, stderr=subprocess.STDOUT,
                                env=env, universal_newlines=True)
        lines, seen = [], threading.Event()

        def read():
            for line in proc.stdout:
                lines.append(line)
                if all(e in "".join(lines) for e in expected):
                    seen.set()
        reader = threading.Thread(target=read, daemon=True)
        reader.start()
        seen.wait(90)
        proc.send_signal(signal.SIGINT)
        try:
            proc.wait(30)
        except subprocess.TimeoutExpired:
            proc.kill()
            proc.wait()
        reader.join(5)
        return "".join(lines)

    def test_roslaunch_of_a_failing_graph_shows_why(self):
        log_dir = tempfile.mkdtemp(prefix="copycat_startup_")
        # Two processes: the policy process dies and its message is in the console.
        out = self.roslaunch(["copycat_imitation", "live_control.launch", "policy:=/nonexistent.ckpt",
                              "in_process:=false"],
                             ["/policy: ~policy: policy checkpoint '/nonexistent.ckpt' does not exist",
                              "process has died"], log_dir)
        self.assertIn("/policy: ~policy: policy checkpoint '/nonexistent.ckpt' does not exist", out, out)
        # In one manager: the manager says why and the nodelet's load fails.
        out = self.roslaunch(["copycat_imitation", "live_control.launch", "policy:=/nonexistent.ckpt"],
                             ["/policy: ~policy: policy checkpoint '/nonexistent.ckpt' does not exist",
                              "Failed to load nodelet"], log_dir)
        self.assertIn("/policy: ~policy: policy checkpoint '/nonexistent.ckpt' does not exist", out, out)
        self.assertIn("Failed to load nodelet", out, out)
        # output="log": the console still shows it (stderr), and the log file that roslaunch
        # names in "process has died [... __log:=<dir>/failing_sim-1.log]" exists and holds it.
        launch = os.path.join(os.path.dirname(os.path.abspath(__file__)), "startup_error_log.launch")
        out = self.roslaunch([launch], ["process has died"], log_dir)
        self.assertIn("/failing_sim: unknown robot 'no_such_robot'", out, out)
        named = [a[len("__log:="):] for a in out.split() if a.startswith("__log:=")]
        self.assertTrue(named, out)
        path = named[-1].rstrip("].")
        self.assertTrue(os.path.isfile(path), "roslaunch names %s, which does not exist:\n%s" % (path, out))
        with open(path) as f:
            text = f.read()
        self.assertIn("/failing_sim: unknown robot 'no_such_robot'", text, text)


if __name__ == "__main__":
    rospy.init_node("startup_errors_test")
    rostest.rosrun("copycat_imitation", "startup_errors", StartupErrors)
