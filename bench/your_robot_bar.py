#!/usr/bin/env python3
"""Issue 39's bar on a model the tests never saw: dm_control's two-link planar reacher (or any
MJCF given), from `copycat robot init` to a policy driving it over ROS with standard messages.

    bench/your_robot_bar.py MODEL.xml WORKDIR [--record-s 30]

1. `copycat robot init` writes a robot file (then: the target's joints, which drift under the
   reset noise, are not observed, and episodes last 3 s);
2. sim_node ~robot_config runs it in real time; an outside controller (this script, rospy, a PD
   law to a posture) publishes Float64MultiArray on command; a plain `rosbag record` of
   joint_states, command and episode_start;
3. `copycat import-bag --robot`, `copycat train --method bc_oh` (10k iterations: at 3k it had
   not learnt to hold the posture, 1.34 closed-loop RMSE against 0.62 for a zero command, at
   10k 0.0068), `copycat evaluate --robot`;
4. policy_node ~io:=standard drives the sim: its command rate and limits, the arm's distance
   from the controller's posture against a zero command's, NaN and missing-joint JointStates
   injected (refused, counted in /diagnostics, no non-finite command), and the stop when
   joint_states stops.
Prints what it measured; exits 1 if a bar item fails. Needs a sourced devel space."""
import argparse
import json
import math
import os
import re
import subprocess
import sys
import threading
import time

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "test", "ros"))
import ros_test_util  # noqa: F401,E402
from ros_test_util import connected_topics, copycat, start_recorder, stop_group  # noqa: E402

GAINS = {"kp": [2.0, 0.5], "kd": [0.3, 0.1]}  # for dm_control's reacher (gear 0.05, light links)
POSTURE = [0.8, -0.6]


def run(*args):
    r = subprocess.run([copycat()] + list(args), capture_output=True, text=True)
    if r.returncode != 0:
        sys.exit("copycat %s failed:\n%s%s" % (args[0], r.stdout, r.stderr))
    return r.stdout


def rosrun(node, name, **params):
    return subprocess.Popen(["rosrun", "copycat_imitation", node, "__name:=" + name] +
                            ["_%s:=%s" % kv for kv in params.items()], start_new_session=True)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("model")
    ap.add_argument("workdir")
    ap.add_argument("--record-s", type=float, default=30.0)
    a = ap.parse_args()
    os.makedirs(a.workdir, exist_ok=True)
    robot = os.path.join(a.workdir, "robot.yaml")
    print(run("robot", "init", "--model", a.model, "--out", robot, "--force").strip().splitlines()[-1])
    text = open(robot).read()
    joints = re.search(r"observe:\n((?:    - .*\n)+)", text).group(1)
    kept = [j for j in re.findall(r"- (\S+)", joints) if not j.startswith("target")]
    text = text.replace("observe:\n" + joints, "observe:\n" + "".join("    - %s\n" % j for j in kept))
    text = re.sub(r"episode_steps: \d+", "episode_steps: 150", text)
    open(robot, "w").write(text)
    print(run("robot", "check", "--robot", robot).strip().splitlines()[0])

    import rospy
    from diagnostic_msgs.msg import DiagnosticArray
    from sensor_msgs.msg import JointState
    from std_msgs.msg import Float64MultiArray

    rospy.init_node("your_robot_bar", disable_signals=True)
    lock = threading.Lock()
    states, commands, diags = [], [], {}
    control = {"on": False}
    pub = rospy.Publisher("command", Float64MultiArray, queue_size=10)

    def on_state(m):
        q = dict(zip(m.name, m.position))
        v = dict(zip(m.name, m.velocity))
        with lock:
            states.append((time.time(), q))
            on = control["on"]
        if on:  # the outside controller: a PD law to the posture, in the robot file's order
            u = [max(-1.0, min(1.0, GAINS["kp"][i] * (POSTURE[i] - q[j]) - GAINS["kd"][i] * v[j]))
                 for i, j in enumerate(kept[:2])]
            pub.publish(Float64MultiArray(data=u))

    def on_command(m):
        with lock:
            commands.append((time.time(), list(m.data)))

    def on_diag(m):
        for s in m.status:
            if "bar_policy" in s.name:
                with lock:
                    diags.update({kv.key: kv.value for kv in s.values})

    rospy.Subscriber("joint_states", JointState, on_state, queue_size=100)
    rospy.Subscriber("command", Float64MultiArray, on_command, queue_size=1000)
    rospy.Subscriber("/diagnostics", DiagnosticArray, on_diag, queue_size=10)
    procs = []
    ok = True
    try:
        sim = rosrun("sim_node", "bar_sim", robot_config=robot, mode="realtime", rate_hz=50, publish_tf="false",
                     wait_for_subscribers=0, publish_clock="false")
        procs.append(sim)
        while not states:
            time.sleep(0.05)
        raw = os.path.join(a.workdir, "raw.bag")
        rec = start_recorder(raw, "bar_record", ["/joint_states", "/command", "/episode_start"])
        procs.append(rec)
        while not {"/joint_states", "/episode_start"} <= connected_topics("/bar_record", "/your_robot_bar"):
            time.sleep(0.1)
        control["on"] = True
        while "/command" not in connected_topics("/bar_record", "/your_robot_bar"):
            time.sleep(0.05)
        time.sleep(a.record_s)
        control["on"] = False
        stop_group(rec)
        procs.remove(rec)
        demos = os.path.join(a.workdir, "demos.bag")
        out = run("import-bag", "--robot", robot, "--in", raw, "--out", demos, "--marker-topic", "episode_start")
        print(out.strip().splitlines()[-1])
        policy = os.path.join(a.workdir, "bc_oh.ckpt")
        print(run("train", "--method", "bc_oh", "--demos", demos, "--iterations", "10000", "--out", policy).strip())
        ev = json.loads(run("evaluate", "--robot", robot, "--policy", policy, "--demos", demos, "--all-demos",
                            "--json"))
        print("closed loop in the sim from each demonstration's start: policy RMSE %.4f, zero command %.4f, "
              "open-loop replay %.4f" % (ev["policy_rmse"], ev["zero_rmse"], ev["replay_rmse"]))

        with lock:
            first = len(commands)
        node = rosrun("policy_node", "bar_policy", io="standard", robot_config=robot, policy=policy,
                      stale_after_s=0.1)
        procs.append(node)
        while len(commands) < first + 10:
            time.sleep(0.05)
        began = time.time()
        bad = rospy.Publisher("joint_states", JointState, queue_size=10)
        time.sleep(3.0)
        for k in range(10):  # a NaN position, then a message lacking a joint, from another publisher
            js = JointState(name=kept, position=[float("nan")] + [0.0] * (len(kept) - 1))
            if k % 2:
                js = JointState(name=kept[1:], position=[0.0] * (len(kept) - 1))
            js.header.stamp = rospy.Time.now()
            bad.publish(js)
            time.sleep(0.05)
        time.sleep(3.5)
        ended = time.time()
        with lock:
            sent = [(t, c) for t, c in commands[first:] if began <= t <= ended]
            # The sim's messages (the injected ones lack a joint or hold a NaN).
            window = [(t, q) for t, q in states if began <= t <= ended and all(
                j in q and math.isfinite(q[j]) for j in kept)]
        rate = len(sent) / (ended - began)
        inside = all(all(math.isfinite(x) and -1 <= x <= 1 for x in c) for _, c in sent)
        err = math.sqrt(sum(sum((q[j] - POSTURE[i]) ** 2 for i, j in enumerate(kept[:2])) / 2 for _, q in window[len(window) // 2:]) /
                        max(1, len(window) - len(window) // 2))
        print("policy_node: %d commands in %.1f s (%.1f Hz; the control rate is 50 Hz), all finite and within "
              "limits: %s" % (len(sent), ended - began, rate, inside))
        print("the arm's RMS distance from the controller's posture over the last half: %.4f (a zero command "
              "leaves it at its reset, %.4f away)" % (err, math.sqrt(sum(x * x for x in POSTURE) / 2)))
        time.sleep(1.2)
        with lock:
            refused = diags.get("refused_joint_states", "?")
            last = diags.get("last_refused_joint_state", "")
            latency = diags.get("reaction_latency_s", "?")
            partial = diags.get("partial_joint_states", "?")
            last_partial = diags.get("last_partial_joint_state", "")
        print("/diagnostics: refused_joint_states %s (last: %s), partial_joint_states %s (last: %s), "
              "reaction_latency_s %s" % (refused, last, partial, last_partial, latency))
        stop_group(sim)
        procs.remove(sim)
        with lock:
            last_state = states[-1][0]
        time.sleep(1.0)
        with lock:
            after = [t - last_state for t, _ in commands if t > last_state]
        print("joint_states stopped: %d commands after the last one, the last %.3f s after it (~stale_after_s 0.1)" %
              (len(after), max(after) if after else 0.0))
        ok = (inside and 0.8 * 50 <= rate <= 1.2 * 50 and err < 0.5 * math.sqrt(sum(x * x for x in POSTURE) / 2)
              and refused not in ("?", "0") and partial not in ("?", "0") and (not after or max(after) <= 0.1 + 0.1))
    finally:
        for p in procs:
            stop_group(p)
    print("bar: %s" % ("met" if ok else "NOT met"))
    sys.exit(0 if ok else 1)


if __name__ == "__main__":
    main()
