#!/usr/bin/env python3
"""An independent client of sim_node, in rospy: it only knows the topics and services."""
import math
import threading
import time
import unittest

# catkin's run_tests may start this script with an empty PYTHONPATH; the generated message
# modules live in the devel space, which CMAKE_PREFIX_PATH names.
import ros_test_util  # noqa: F401,E402  (ROS's modules on sys.path)

import rospy  # noqa: E402
import rostest  # noqa: E402
from copycat_imitation.msg import Action, Observation, StepInfo  # noqa: E402
from copycat_imitation.srv import Reset  # noqa: E402
from std_srvs.srv import SetBool, Trigger  # noqa: E402


class SimClient(unittest.TestCase):
    def setUp(self):
        self.lock = threading.Lock()
        self.observations, self.infos = [], []
        self.pub = rospy.Publisher("action", Action, queue_size=100, tcp_nodelay=True)
        rospy.Subscriber("observation", Observation, self.on_obs, tcp_nodelay=True)
        rospy.Subscriber("step_info", StepInfo, self.on_info)

    def on_obs(self, m):
        with self.lock:
            self.observations.append((m.episode, m.step, len(m.positions)))
        a = Action(episode=m.episode, step=m.step, action=[0.1, -0.1, 0.0], source="rospy")
        self.pub.publish(a)

    def on_info(self, m):
        with self.lock:
            self.infos.append(m)

    def wait_for(self, what, timeout=20.0):
        deadline = time.time() + timeout
        while time.time() < deadline:
            with self.lock:
                if what():
                    return True
            time.sleep(0.01)
        return False

    def test_drives_the_sim_through_topics_and_services(self):
        self.assertTrue(self.wait_for(lambda: len(self.observations) >= 30), "no lock-step progress")
        with self.lock:
            obs = list(self.observations)
            infos = list(self.infos)
        # Each observation is the next step, the next episode's first, or the same one again:
        # when no action comes within ~action_timeout (under load this client's first action
        # can go out before the sim's connection to it is up), the sim publishes it once more.
        for (e0, s0, n0), (e1, s1, _) in zip(obs, obs[1:]):
            self.assertEqual(n0, 5)  # Hopper: qpos[1:6]
            self.assertTrue((e1 == e0 and s1 in (s0, s0 + 1)) or (e1 == e0 + 1 and s1 == 0), (e0, s0, e1, s1))
        self.assertTrue(all(math.isfinite(i.reward) for i in infos))

        rospy.wait_for_service("sim/reset", 10)
        pause = rospy.ServiceProxy("sim/pause", SetBool)
        step = rospy.ServiceProxy("sim/step", Trigger)
        reset = rospy.ServiceProxy("sim/reset", Reset)
        self.assertFalse(step().success)  # not paused
        self.assertTrue(pause(True).success)
        time.sleep(0.3)
        with self.lock:
            n = len(self.infos)
        time.sleep(0.3)
        with self.lock:
            self.assertEqual(len(self.infos), n, "stepped while paused")
        r = reset(True, 7)
        self.assertTrue(r.ok)
        self.assertTrue(self.wait_for(lambda: self.observations[-1][:2] == (r.episode, 0)), "no reset observation")
        self.assertTrue(step().success)
        self.assertTrue(self.wait_for(lambda: len(self.infos) == n + 1), "~step did not take one step")
        self.assertTrue(pause(False).success)
        self.assertTrue(self.wait_for(lambda: len(self.infos) > n + 20), "did not resume")


if __name__ == "__main__":
    rospy.init_node("rospy_client")
    rostest.rosrun("copycat_imitation", "rospy_client", SimClient)
