#!/usr/bin/env python3
"""view.launch under a virtual X server: RViz draws the robot.

Starts Xvfb (a free display, -displayfd), runs `roslaunch copycat_imitation view.launch
robot:=hopper` on it, and grabs the screen with ffmpeg's x11grab until RViz has drawn (or a
deadline passes: a wait for readiness, not a timed assertion). The screenshot must show the
robot: enough pixels of the hopper's URDF colour (rgba 0.8 0.6 0.4, shaded), which neither
RViz's background, grid, panels nor an error status contain. The last screenshot is kept as
view_hopper.png beside the test results."""
import os
import signal
import subprocess
import sys
import time
import unittest

import rostest  # noqa: E402

WIDTH, HEIGHT = 1024, 720


def robot_pixels(rgb):
    n = 0
    for i in range(0, len(rgb) - 2, 3):
        r, g, b = rgb[i], rgb[i + 1], rgb[i + 2]
        if r > g + 20 and g > b + 20 and r > 90:
            n += 1
    return n


class ViewUnderXvfb(unittest.TestCase):
    def setUp(self):
        read_fd, write_fd = os.pipe()
        self.xvfb = subprocess.Popen(
            ["Xvfb", "-displayfd", str(write_fd), "-screen", "0", "%dx%dx24" % (WIDTH, HEIGHT), "-nolisten", "tcp"],
            pass_fds=(write_fd,), stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
        os.close(write_fd)
        with os.fdopen(read_fd) as f:
            number = f.readline().strip()
        self.assertTrue(number.isdigit(), "Xvfb did not report a display")
        self.display = ":" + number
        env = dict(os.environ, DISPLAY=self.display, LIBGL_ALWAYS_SOFTWARE="1")
        self.launch = subprocess.Popen(
            ["roslaunch", "copycat_imitation", "view.launch", "robot:=hopper"],
            env=env, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, start_new_session=True)

    def tearDown(self):
        for p in (self.launch, self.xvfb):
            if p.poll() is None:
                try:
                    os.killpg(p.pid, signal.SIGINT) if p is self.launch else p.terminate()
                    p.wait(timeout=30)
                except (subprocess.TimeoutExpired, ProcessLookupError):
                    p.kill()

    def grab(self):
        shot = subprocess.run(
            ["ffmpeg", "-hide_banner", "-loglevel", "error", "-f", "x11grab", "-video_size",
             "%dx%d" % (WIDTH, HEIGHT), "-i", self.display, "-frames:v", "1", "-f", "rawvideo", "-pix_fmt",
             "rgb24", "-"], capture_output=True, timeout=60)
        self.assertEqual(shot.returncode, 0, shot.stderr.decode(errors="replace"))
        self.assertEqual(len(shot.stdout), WIDTH * HEIGHT * 3)
        return shot.stdout

    def save(self, rgb):
        out = os.path.join(os.environ.get("ROS_TEST_RESULTS_DIR", "/tmp"), "view_hopper.png")
        os.makedirs(os.path.dirname(out), exist_ok=True)
        subprocess.run(["ffmpeg", "-hide_banner", "-loglevel", "error", "-y", "-f", "rawvideo", "-pix_fmt", "rgb24",
                        "-s", "%dx%d" % (WIDTH, HEIGHT), "-i", "-", out], input=rgb, check=True)
        print("screenshot: " + out)

    def test_rviz_shows_the_robot(self):
        deadline = time.time() + 150
        best, rgb = 0, b""
        while time.time() < deadline:
            self.assertIsNone(self.launch.poll(), "roslaunch exited: " +
                              (self.launch.stderr.read().decode(errors="replace") if self.launch.poll() is not None else ""))
            rgb = self.grab()
            best = robot_pixels(rgb)
            if best > 1500:
                break
            time.sleep(2)
        self.save(rgb)
        # The hopper (about 1.6 m tall, 4 m away) covers thousands of pixels at 1024x720.
        self.assertGreater(best, 1500, "the screenshot has %d robot-coloured pixels" % best)
        # Not a blank or one-colour screen: RViz's background, grid and robot are all there.
        colours = len({rgb[i:i + 3] for i in range(0, len(rgb), 3 * 97)})
        self.assertGreater(colours, 20)


if __name__ == "__main__":
    rostest.rosrun("copycat_imitation", "view_rviz", ViewUnderXvfb, sys.argv)
