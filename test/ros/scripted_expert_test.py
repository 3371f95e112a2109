#!/usr/bin/env python3
"""The scripted expert's arm follows its reference: over a few seconds the shoulder's and the
elbow's positions track the targets it publishes on expert/reference far better than an arm
that stands still does, and every command stays within the robot file's limits."""
import math
import threading
import time
import unittest

import ros_test_util  # noqa: F401,E402  (ROS's modules on sys.path)

import rospy  # noqa: E402
import rostest  # noqa: E402
from sensor_msgs.msg import JointState  # noqa: E402
from std_msgs.msg import Float64MultiArray  # noqa: E402

LIMITS = [(-1, 1), (-1, 1), (-0.5, 0.5)]


class ScriptedExpert(unittest.TestCase):
    def test_the_arm_follows_the_reference(self):
        lock = threading.Lock()
        target, pairs, commands = {}, [], []

        def on_reference(m):
            with lock:
                target.update(dict(zip(m.name, m.position)))

        def on_state(m):
            with lock:
                if "shoulder" in target and "elbow" in target:
                    q = dict(zip(m.name, m.position))
                    pairs.append((q["shoulder"], target["shoulder"], q["elbow"], target["elbow"]))

        def on_command(m):
            with lock:
                commands.append(list(m.data))

        rospy.Subscriber("expert/reference", JointState, on_reference)
        rospy.Subscriber("joint_states", JointState, on_state)
        rospy.Subscriber("command", Float64MultiArray, on_command)
        until = time.time() + 60
        while time.time() < until:
            with lock:
                if len(pairs) > 0:
                    break
            time.sleep(0.05)
        time.sleep(5.0)
        with lock:
            samples, sent = list(pairs), list(commands)
        self.assertGreater(len(samples), 100)
        self.assertGreater(len(sent), 100)
        for c in sent:
            self.assertEqual(len(c), 3)
            for x, (lo, hi) in zip(c, LIMITS):
                self.assertTrue(math.isfinite(x) and lo <= x <= hi, c)

        def rmse(values):
            return math.sqrt(sum(v * v for v in values) / len(values))

        for j, name in ((0, "shoulder"), (2, "elbow")):
            tracking = rmse([s[j] - s[j + 1] for s in samples])
            still = rmse([samples[0][j] - s[j + 1] for s in samples])  # an arm that never moved
            print("%s: tracking RMSE %.4f, standing still %.4f" % (name, tracking, still))
            # Measured 2026-12-22 with the gains of three_link_arm_reference.yaml: shoulder 0.19
            # against 0.46, elbow 0.05 against 0.29.
            self.assertLess(tracking, 0.7 * still, name)


if __name__ == "__main__":
    rospy.init_node("scripted_expert_test")
    rostest.rosrun("copycat_imitation", "scripted_expert", ScriptedExpert)
