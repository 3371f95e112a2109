#!/usr/bin/env python3
"""A plain `rosbag record` of a live lock-step run imports and trains.

The graph (rosbag_record.test): sim_node in lock-step, started paused and stopping after 3
episodes, and the Hopper expert. This test starts `rosbag record` on the package's four
topics, unpauses the sim only once the recorder is connected to every one of them, counts
the sim's steps on step_info, stops the recorder with SIGINT after the last episode, and then
runs `copycat import-bag` (every episode complete: none dropped, no gap) and `copycat train`
on the result."""
import os
import re
import subprocess
import sys
import tempfile
import threading
import time
import unittest

import ros_test_util  # noqa: F401,E402  (ROS's modules on sys.path)
from ros_test_util import connected_topics, copycat, start_recorder, stop_group  # noqa: E402

import rospy  # noqa: E402
import rostest  # noqa: E402
from copycat_imitation.msg import StepInfo  # noqa: E402
from std_srvs.srv import SetBool  # noqa: E402

TOPICS = ["/observation", "/full_state", "/action", "/step_info"]
EPISODES = 3
RECORDER = "/raw_record"


class RosbagRecordOfALiveRun(unittest.TestCase):
    def setUp(self):
        self.lock = threading.Lock()
        self.steps, self.episodes = 0, 0
        rospy.Subscriber("step_info", StepInfo, self.on_info, queue_size=10000)
        self.dir = tempfile.mkdtemp(prefix="copycat_rosbag_record_")
        self.raw = os.path.join(self.dir, "raw.bag")

    def on_info(self, m):
        with self.lock:
            self.steps += 1
            if m.terminated or m.truncated:
                self.episodes += 1

    def run_copycat(self, *args):
        r = subprocess.run([copycat()] + list(args), capture_output=True, text=True, timeout=600)
        self.assertEqual(r.returncode, 0, "copycat %s failed:\n%s%s" % (args[0], r.stdout, r.stderr))
        return r.stdout

    def test_record_import_train(self):
        record = start_recorder(self.raw, RECORDER[1:], TOPICS)
        try:
            deadline = time.time() + 60
            while not set(TOPICS) <= connected_topics(RECORDER, "/rosbag_record_test"):
                self.assertLess(time.time(), deadline, "rosbag record connected to %s only" %
                                connected_topics(RECORDER, "/rosbag_record_test"))
                time.sleep(0.1)
            rospy.wait_for_service("sim/pause", timeout=30)
            self.assertTrue(rospy.ServiceProxy("sim/pause", SetBool)(False).success)
            deadline = time.time() + 300
            while True:
                with self.lock:
                    if self.episodes >= EPISODES:
                        break
                self.assertLess(time.time(), deadline, "the sim did not finish %d episodes" % EPISODES)
                time.sleep(0.1)
            time.sleep(1.0)  # the recorder's last messages
        finally:
            stop_group(record)
        with self.lock:
            steps = self.steps
        self.assertTrue(os.path.exists(self.raw), record.stderr.read().decode(errors="replace"))

        demos = os.path.join(self.dir, "demos.bag")
        expert = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "experts", "hopper", "expert.ckpt")
        out = self.run_copycat("import-bag", "--in", self.raw, "--env", "hopper", "--expert", expert, "--out", demos)
        m = re.search(r"(\d+) episodes, (\d+) transitions \(dropped (\d+) unfinished, (\d+) joined late", out)
        self.assertIsNotNone(m, out)
        self.assertEqual(int(m.group(1)), EPISODES, out)
        self.assertEqual(int(m.group(2)), steps, "the bag's transitions vs the sim's steps: " + out)
        self.assertEqual((int(m.group(3)), int(m.group(4))), (0, 0), out)

        policy = os.path.join(self.dir, "policy.ckpt")
        self.run_copycat("train", "--method", "bc_oh", "--demos", demos, "--iterations", "200", "--out", policy)
        self.assertTrue(os.path.getsize(policy) > 0)


if __name__ == "__main__":
    rospy.init_node("rosbag_record_test")
    rostest.rosrun("copycat_imitation", "rosbag_record", RosbagRecordOfALiveRun, sys.argv)
