#!/usr/bin/env python3
"""A client with its own seeds drives sim_node episode by episode (~auto_episodes false):
every ~reset gets exactly one episode, whose first observation the reply names, with no
action timeout. Run by rospy_client_seeds.test three times: started paused, not paused, and
with an expert_node publishing on the same action topic (refused by ~action_source)."""
import threading
import time
import unittest

import ros_test_util  # noqa: F401,E402  (ROS's modules on sys.path)

import rospy  # noqa: E402
import rostest  # noqa: E402
from copycat_imitation.msg import Action, Observation, SimStatus, StepInfo  # noqa: E402
from copycat_imitation.srv import Reset  # noqa: E402
from std_srvs.srv import SetBool  # noqa: E402


class SeededClient(unittest.TestCase):
    def setUp(self):
        self.lock = threading.Lock()
        self.first = {}      # episode -> (step, positions) of its first observation
        self.steps = {}      # episode -> observations heard
        self.ended = set()   # episodes whose step_info said done
        self.repeated_first = []  # episodes whose step 0 was published more than once
        self.status = None
        self.pub = rospy.Publisher("action", Action, queue_size=100, tcp_nodelay=True)
        rospy.Subscriber("observation", Observation, self.on_obs, tcp_nodelay=True)
        rospy.Subscriber("step_info", StepInfo, self.on_info, tcp_nodelay=True)
        rospy.Subscriber("sim/status", SimStatus, self.on_status)

    def on_obs(self, m):
        with self.lock:
            self.steps[m.episode] = self.steps.get(m.episode, 0) + 1
            if m.step == 0:
                if m.episode in self.first:  # checked by the test (a callback cannot fail it)
                    self.repeated_first.append(m.episode)
                self.first[m.episode] = (m.step, tuple(m.positions))
        # A constant push: Hopper falls within a few hundred steps, so episodes end.
        if not rospy.is_shutdown():
            self.pub.publish(Action(episode=m.episode, step=m.step, action=[1.0, -1.0, 1.0], source="rospy"))

    def on_info(self, m):
        with self.lock:
            if m.terminated or m.truncated:
                self.ended.add(m.episode)

    def on_status(self, m):
        with self.lock:
            self.status = m

    def wait_for(self, what, timeout=30.0):
        deadline = time.time() + timeout
        while time.time() < deadline:
            with self.lock:
                if what():
                    return True
            time.sleep(0.01)
        return False

    def test_each_reset_is_exactly_one_episode_without_timeouts(self):
        if rospy.get_param("~auto_episodes", False):
            return self.reset_while_start_paused_is_the_first_episode()
        paused = rospy.get_param("~start_paused")
        rospy.wait_for_service("sim/reset", 20)
        reset = rospy.ServiceProxy("sim/reset", Reset)
        pause = rospy.ServiceProxy("sim/pause", SetBool)
        # Let every connection come up (the publisher's too) before the first episode.
        self.assertTrue(self.wait_for(lambda: self.pub.get_num_connections() > 0), "sim never subscribed")
        time.sleep(0.5)
        with self.lock:
            self.assertEqual(self.steps, {}, "the sim started an episode on its own")
        replies = []
        for k, seed in enumerate([11, 22, 33]):
            r = reset(True, seed)
            self.assertTrue(r.ok, r.message)
            self.assertEqual((r.episode, r.step), (k, 0))
            replies.append(r)
            if paused and k == 0:
                time.sleep(0.3)
                with self.lock:
                    self.assertEqual(self.steps.get(0, 0), 1, "stepped while paused")
                self.assertTrue(pause(False).success)
            self.assertTrue(self.wait_for(lambda: k in self.ended), "episode %d did not end" % k)
            time.sleep(0.2)
            with self.lock:
                self.assertNotIn(k + 1, self.steps, "an episode the client did not ask for started")
        self.assertTrue(self.wait_for(lambda: self.status is not None and self.status.episode == 2))
        with self.lock:
            self.assertEqual(self.repeated_first, [], "step 0 published twice")
            self.assertEqual(sorted(self.first), [0, 1, 2])
            self.assertEqual(self.status.action_timeouts, 0, self.status.last_error)
            # Three seeds, three different first states.
            self.assertEqual(len({self.first[e][1] for e in self.first}), 3)
            if rospy.get_param("~expert_beside", False):
                # The expert's actions got their answer: refused and counted, never stepped on.
                self.assertGreater(self.status.rejected_actions, 0)
                self.assertIn("~action_source", self.status.last_error)


    def reset_while_start_paused_is_the_first_episode(self):
        """~auto_episodes true, ~start_paused: a seeded ~reset while paused is episode 0, and the
        unpause continues it instead of starting (and publishing step 0 of) another."""
        rospy.wait_for_service("sim/reset", 20)
        reset = rospy.ServiceProxy("sim/reset", Reset)
        pause = rospy.ServiceProxy("sim/pause", SetBool)
        self.assertTrue(self.wait_for(lambda: self.pub.get_num_connections() > 0), "sim never subscribed")
        r = reset(True, 11)
        self.assertTrue(r.ok, r.message)
        self.assertEqual((r.episode, r.step), (0, 0))
        self.assertTrue(self.wait_for(lambda: 0 in self.first), "no first observation")
        with self.lock:
            first = self.first[0]
        self.assertTrue(pause(False).success)
        self.assertTrue(self.wait_for(lambda: self.steps.get(0, 0) > 20), "episode 0 did not continue")
        with self.lock:
            self.assertEqual(self.first[0], first)
            self.assertEqual(self.repeated_first, [], "step 0 published twice")
            self.assertEqual(self.status.action_timeouts if self.status else 0, 0)


if __name__ == "__main__":
    rospy.init_node("rospy_client_seeds")
    rostest.rosrun("copycat_imitation", "rospy_client_seeds", SeededClient)
