#!/usr/bin/env python3
"""A client with its own seeds drives sim_node episode by episode (~auto_episodes false):
every ~reset gets exactly one episode, whose first observation the reply names, with no
action timeout. Run by rospy_client_seeds.test three times: started paused, not paused, and
with an expert_node publishing on the same action topic (refused by ~action_source)."""
import os
import sys
import threading
import time
import unittest

for prefix in os.environ.get("CMAKE_PREFIX_PATH", "").split(":"):
    path = os.path.join(prefix, "lib", "python3", "dist-packages")
    if prefix and os.path.isdir(path) and path not in sys.path:
        sys.path.insert(0, path)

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
        self.status = None
        self.pub = rospy.Publisher("action", Action, queue_size=100, tcp_nodelay=True)
        rospy.Subscriber("observation", Observation, self.on_obs, tcp_nodelay=True)
        rospy.Subscriber("step_info", StepInfo, self.on_info, tcp_nodelay=True)
        rospy.Subscriber("sim/status", SimStatus, self.on_status)

    def on_obs(self, m):
        with self.lock:
            self.steps[m.episode] = self.steps.get(m.episode, 0) + 1
            if m.step == 0:
                self.assertNotIn(m.episode, self.first, "episode %d's step 0 published twice" % m.episode)
                self.first[m.episode] = (m.step, tuple(m.positions))
        # A constant push: Hopper falls within a few hundred steps, so episodes end.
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
            self.assertEqual(sorted(self.first), [0, 1, 2])
            self.assertEqual(self.status.action_timeouts, 0, self.status.last_error)
            # Three seeds, three different first states.
            self.assertEqual(len({self.first[e][1] for e in self.first}), 3)
            if rospy.get_param("~expert_beside", False):
                # The expert's actions got their answer: refused and counted, never stepped on.
                self.assertGreater(self.status.rejected_actions, 0)
                self.assertIn("~action_source", self.status.last_error)


if __name__ == "__main__":
    rospy.init_node("rospy_client_seeds")
    rostest.rosrun("copycat_imitation", "rospy_client_seeds", SeededClient)
