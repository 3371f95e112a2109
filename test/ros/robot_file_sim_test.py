#!/usr/bin/env python3
"""sim_node with ~robot_config, seen only through standard messages: joint_states of the
robot file's observed joints by name (position, velocity, effort), commands as
std_msgs/Float64MultiArray on `command` in the file's order and as trajectory_msgs/JointTrajectory
on `joint_trajectory`; a command of the wrong length or with a NaN is refused and counted."""
import math
import threading
import time
import unittest

import ros_test_util  # noqa: F401,E402  (ROS's modules on sys.path)

import rospy  # noqa: E402
import rostest  # noqa: E402
from copycat_imitation.msg import SimStatus  # noqa: E402
from sensor_msgs.msg import JointState  # noqa: E402
from std_msgs.msg import Float64MultiArray  # noqa: E402
from trajectory_msgs.msg import JointTrajectory, JointTrajectoryPoint  # noqa: E402


class RobotFileSim(unittest.TestCase):
    def setUp(self):
        self.lock = threading.Lock()
        self.state, self.status = None, None
        rospy.Subscriber("joint_states", JointState, self.on_state)
        rospy.Subscriber("sim/status", SimStatus, self.on_status)
        self.command = rospy.Publisher("command", Float64MultiArray, queue_size=1)
        self.trajectory = rospy.Publisher("joint_trajectory", JointTrajectory, queue_size=1)

    def on_state(self, m):
        with self.lock:
            self.state = m

    def on_status(self, m):
        with self.lock:
            self.status = m

    def wait_for(self, what, timeout=20.0):
        until = time.time() + timeout
        while time.time() < until:
            with self.lock:
                if what():
                    return True
            time.sleep(0.02)
        return False

    def position(self, joint):
        with self.lock:
            return self.state.position[self.state.name.index(joint)]

    def send(self, values, seconds):
        until = time.time() + seconds
        while time.time() < until:
            self.command.publish(Float64MultiArray(data=values))
            time.sleep(0.02)

    def test_standard_messages_drive_the_robot_file_robot(self):
        self.assertTrue(self.wait_for(lambda: self.state is not None and self.status is not None), "no joint_states")
        with self.lock:
            self.assertEqual(list(self.state.name), ["shoulder", "elbow", "wrist", "target_x", "target_y"])
            self.assertEqual(len(self.state.velocity), 5)
            self.assertEqual(len(self.state.effort), 5)
        for _ in range(100):  # both publishers connected
            if self.command.get_num_connections() > 0 and self.trajectory.get_num_connections() > 0:
                break
            time.sleep(0.05)
        # A positive shoulder torque turns the shoulder one way, a negative one the other.
        before = self.position("shoulder")
        self.send([0.5, 0.0, 0.0], 1.0)
        after = self.position("shoulder")
        self.assertGreater(after - before, 0.05, (before, after))
        # The effort it reports is the command's (gear 1).
        with self.lock:
            self.assertAlmostEqual(self.state.effort[0], 0.5, places=6)
        # Wrong length and NaN: refused, counted, never applied.
        with self.lock:
            rejected = self.status.rejected_actions
        self.send([1.0, 2.0], 0.3)
        self.assertTrue(self.wait_for(lambda: self.status.rejected_actions > rejected), "not refused")
        with self.lock:
            self.assertIn("command: a command of 2 values; expected 3", self.status.last_error)
            rejected = self.status.rejected_actions
        self.send([float("nan"), 0.0, 0.0], 0.3)
        self.assertTrue(self.wait_for(lambda: self.status.rejected_actions > rejected), "NaN not refused")
        with self.lock:
            self.assertIn("command element 0 is nan", self.status.last_error)
            effort = self.state.effort[0]
        self.assertTrue(math.isfinite(effort))
        # A joint trajectory by joint name (shuffled order), efforts for these motors.
        start = self.position("shoulder")
        until = time.time() + 1.0
        while time.time() < until:
            t = JointTrajectory(joint_names=["wrist", "elbow", "shoulder"])
            t.points = [JointTrajectoryPoint(effort=[0.0, 0.0, -0.5], time_from_start=rospy.Duration(0.02))]
            self.trajectory.publish(t)
            time.sleep(0.02)
        self.assertLess(self.position("shoulder") - start, -0.05)


if __name__ == "__main__":
    rospy.init_node("robot_file_sim_test")
    rostest.rosrun("copycat_imitation", "robot_file_sim", RobotFileSim)
