#!/usr/bin/env python3
"""Where DAgger's expert labels fall against the demonstrations: reads the aggregated bag that
`copycat train --method dagger --out P` writes to P.dagger/aggregated.bag (its long episodes are
the offline demonstrations, its short ones the labelled samples, the label being the last
action of each) and prints, for both, the action size, the change from the previous action
(for a labelled sample: from the learner's executed action) and, on Reacher, the fingertip's
distance to the target (the last three observation values).
    /usr/bin/python3 scripts/dagger_labels.py P.dagger/aggregated.bag"""
import collections
import sys

import numpy as np
import rosbag


def read(path):
    """episode -> (observations, actions), each steps x dim, in step order."""
    obs, act = collections.defaultdict(dict), collections.defaultdict(dict)
    robot = ""
    with rosbag.Bag(path) as bag:
        for topic, msg, _ in bag.read_messages(topics=["observation", "action", "/copycat/metadata"]):
            if topic == "observation":
                obs[msg.episode][msg.step] = msg.positions
            elif topic == "action":
                act[msg.episode][msg.step] = msg.action
            elif "robot:" in msg.data:
                robot = msg.data.split("robot:")[1].split()[0]
    episodes = {}
    for e in obs:
        steps = sorted(obs[e])
        if sorted(act[e]) != steps:
            sys.exit(f"dagger_labels: episode {e} of {path} has observations and actions of other steps")
        episodes[e] = (np.array([obs[e][s] for s in steps]), np.array([act[e][s] for s in steps]))
    return robot, episodes


def line(name, values):
    p = np.percentile(values, [50, 90, 99])
    return f"| {name} | {len(values)} | {values.mean():.4f} | {p[0]:.4f} | {p[1]:.4f} | {p[2]:.4f} |"


def main():
    if len(sys.argv) != 2:
        sys.exit(__doc__)
    robot, episodes = read(sys.argv[1])
    lengths = collections.Counter(len(a) for _, a in episodes.values())
    short = min(lengths)
    demos = [v for v in episodes.values() if len(v[1]) > short]
    labelled = [v for v in episodes.values() if len(v[1]) == short]
    if not demos or not labelled or short < 2:
        sys.exit(f"dagger_labels: expected long demonstration episodes and short labelled samples "
                 f"(>= 2 steps), got episode lengths {dict(lengths)}")
    demo_a = np.concatenate([a for _, a in demos])
    demo_change = np.concatenate([np.linalg.norm(np.diff(a, axis=0), axis=1) for _, a in demos])
    label_a = np.array([a[-1] for _, a in labelled])
    label_change = np.array([np.linalg.norm(a[-1] - a[-2]) for _, a in labelled])
    print(f"{robot}: {len(demos)} demonstration episodes ({len(demo_a)} steps), {len(labelled)} labelled samples\n")
    print("| quantity | n | mean | median | p90 | p99 |\n|---|---|---|---|---|---|")
    print(line("demonstrations: |a_t|", np.linalg.norm(demo_a, axis=1)))
    print(line("labels: |a_t|", np.linalg.norm(label_a, axis=1)))
    print(line("demonstrations: |a_t - a_{t-1}|", demo_change))
    print(line("labels: |label - learner's a_{t-1}|", label_change))
    if robot == "reacher":  # observation: cos q, sin q, target xy, fingertip - target (3)
        print(line("demonstrations: fingertip-target distance",
                   np.concatenate([np.linalg.norm(o[:, -3:], axis=1) for o, _ in demos])))
        print(line("labels: fingertip-target distance", np.array([np.linalg.norm(o[-1, -3:]) for o, _ in labelled])))


if __name__ == "__main__":
    main()
