#!/usr/bin/env python3
"""Issue 40's bar: a bag recorded here, which no test wrote, imported with --robot.

    bench/recording_bar.py WORKDIR [--record-s 20]

The test arm (test/data/robots/three_link_arm_short.yaml: 10 ms control period) is simulated
by sim_node in real time at its 2 ms physics step, so joint_states comes at 500 Hz; an outside
controller (this script, rospy) publishes Float64MultiArray commands at 100 Hz on its own timer,
a PD law to a posture, and pauses for 0.3 s after every sim reset (the attempts); a second
publisher puts a few JointStates with a NaN and without a joint on joint_states. A plain
`rosbag record` of joint_states and command, then `copycat import-bag --robot` at the 10 ms
period (no marker: the pauses split the attempts), `copycat train --method bc_oh`, `copycat
evaluate --robot`, and `copycat export` / `import-dataset` / `export` again (byte-compared).
Prints what it measured. Needs a sourced devel space."""
import argparse
import os
import re
import subprocess
import sys
import threading
import time

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.join(HERE, "..", "test", "ros"))
import ros_test_util  # noqa: F401,E402
from ros_test_util import connected_topics, copycat, start_recorder, stop_group  # noqa: E402

ROBOT = os.path.join(HERE, "..", "test", "data", "robots", "three_link_arm_short.yaml")
POSTURE = [0.8, -0.6]


def run(*args):
    r = subprocess.run([copycat()] + list(args), capture_output=True, text=True)
    if r.returncode != 0:
        sys.exit("copycat %s failed:\n%s%s" % (args[0], r.stdout, r.stderr))
    return r.stdout + r.stderr


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("workdir")
    ap.add_argument("--record-s", type=float, default=20.0)
    a = ap.parse_args()
    os.makedirs(a.workdir, exist_ok=True)
    # The sim's robot file: the same arm at its physics step (joint_states at 500 Hz), 3 s episodes.
    text = open(ROBOT).read()
    text = re.sub(r"control_period_s: [0-9.]+", "control_period_s: 0.002", text)
    text = re.sub(r"episode_steps: \d+", "episode_steps: 1500", text)
    text = re.sub(r"model: (\S+)", "model: " + os.path.join(os.path.dirname(os.path.abspath(ROBOT)), "three_link_arm.xml"), text)
    sim_robot = os.path.join(a.workdir, "sim_500hz.yaml")
    open(sim_robot, "w").write(text)

    import rospy
    from sensor_msgs.msg import JointState
    from std_msgs.msg import Float64MultiArray, Header

    rospy.init_node("recording_bar", disable_signals=True)
    lock = threading.Lock()
    latest = {}
    paused_until = [0.0]
    pub = rospy.Publisher("command", Float64MultiArray, queue_size=10)
    bad = rospy.Publisher("joint_states", JointState, queue_size=10)

    def on_state(m):
        if len(m.velocity) == len(m.name) and all(x == x for x in m.position):
            with lock:
                latest.update({n: (p, v) for n, p, v in zip(m.name, m.position, m.velocity)})

    def on_start(_):
        with lock:
            paused_until[0] = time.time() + 0.3

    rospy.Subscriber("joint_states", JointState, on_state, queue_size=100)
    rospy.Subscriber("episode_start", Header, on_start, queue_size=10)
    procs = []
    try:
        sim = subprocess.Popen(["rosrun", "copycat_imitation", "sim_node", "__name:=rec_sim", "_robot_config:=" + sim_robot,
                                "_mode:=realtime", "_rate_hz:=500", "_publish_tf:=false", "_wait_for_subscribers:=0",
                                "_publish_clock:=false"], start_new_session=True)
        procs.append(sim)
        while not latest:
            time.sleep(0.05)
        raw = os.path.join(a.workdir, "raw.bag")
        rec = start_recorder(raw, "rec_record", ["/joint_states", "/command"])
        procs.append(rec)
        while "/joint_states" not in connected_topics("/rec_record", "/recording_bar"):
            time.sleep(0.05)
        begin = time.time()
        injected = 0
        next_bad = begin + 2.0
        while time.time() < begin + a.record_s:  # the controller's 100 Hz timer
            now = time.time()
            with lock:
                state = dict(latest)
                paused = now < paused_until[0]
            if not paused and "shoulder" in state:
                u = [max(-1.0, min(1.0, 1.5 * (POSTURE[i] - state[j][0]) - 0.1 * state[j][1]))
                     for i, j in enumerate(["shoulder", "elbow"])]
                pub.publish(Float64MultiArray(data=u))
            if now >= next_bad and injected < 6:  # a NaN, then a message without the elbow
                js = JointState(name=["shoulder", "elbow", "wrist"], position=[float("nan"), 0.0, 0.0])
                if injected % 2:
                    js = JointState(name=["shoulder", "wrist"], position=[0.0, 0.0])
                js.header.stamp = rospy.Time.now()
                bad.publish(js)
                injected += 1
                next_bad = now + 2.5
            time.sleep(max(0.0, 0.01 - (time.time() - now)))
        stop_group(rec)
        procs.remove(rec)
    finally:
        for p in procs:
            stop_group(p)
    print(subprocess.run(["rosbag", "info", raw], capture_output=True, text=True).stdout)
    demos = os.path.join(a.workdir, "demos.bag")
    print(run("import-bag", "--robot", ROBOT, "--in", raw, "--out", demos))
    policy = os.path.join(a.workdir, "bc_oh.ckpt")
    print(run("train", "--method", "bc_oh", "--demos", demos, "--iterations", "10000", "--out", policy).strip())
    print(run("evaluate", "--robot", ROBOT, "--policy", policy, "--demos", demos))
    h1, back, h2 = (os.path.join(a.workdir, n) for n in ("d.hdf5", "back.bag", "d2.hdf5"))
    print(run("export", "--demos", demos, "--out", h1).strip())
    print(run("import-dataset", "--in", h1, "--robot", ROBOT, "--out", back).strip())
    run("export", "--demos", back, "--out", h2)
    same = subprocess.run(["/usr/bin/python3", "-c", (
        "import h5py, numpy as np, sys\n"
        "a, b = h5py.File(sys.argv[1]), h5py.File(sys.argv[2])\n"
        "def items(f):\n"
        "    out = {}\n"
        "    f.visititems(lambda n, o: out.__setitem__(n, o[()]) if hasattr(o, 'shape') else None)\n"
        "    return out\n"
        "x, y = items(a), items(b)\n"
        "print('datasets', len(x), 'identical' if x.keys() == y.keys() and all(np.array_equal(x[k].view(np.uint8), "
        "y[k].view(np.uint8)) for k in x) else 'DIFFERENT')\n"), h1, h2], capture_output=True, text=True)
    print("export -> import-dataset -> export, every dataset byte-compared:", same.stdout.strip(), same.stderr.strip())


if __name__ == "__main__":
    main()
