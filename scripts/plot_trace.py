#!/usr/bin/env python3
"""Draws `copycat evaluate --trace` rollouts: joint-position observations and actions over
time, one or more traces overlaid (e.g. BC-OH beside FCA on the same seed), so that a
copycat policy's repeated actions can be seen.
    scripts/plot_trace.py OUT.png TRACE.csv [TRACE.csv ...] [--episode E] [--steps N] [--dims 0,1,2]"""
import argparse
import csv
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def load(path, episode, steps):
    rows = [r for r in csv.DictReader(open(path)) if int(r["episode"]) == episode][:steps]
    if not rows:
        sys.exit(f"plot_trace: {path} has no step of episode {episode}")
    obs = sorted((k for k in rows[0] if k.startswith("obs_")), key=lambda k: int(k[4:]))
    act = sorted((k for k in rows[0] if k.startswith("act_")), key=lambda k: int(k[4:]))
    t = [int(r["step"]) for r in rows]
    return t, {k: [float(r[k]) for r in rows] for k in obs + act}, obs, act, sum(float(r["reward"]) for r in rows)


def main() -> int:
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("png")
    p.add_argument("traces", nargs="+")
    p.add_argument("--episode", type=int, default=0)
    p.add_argument("--steps", type=int, default=300, help="first N steps (default 300)")
    p.add_argument("--dims", default="", help="comma-separated observation/action indices (default: all)")
    a = p.parse_args()
    dims = {int(d) for d in a.dims.split(",") if d != ""}
    fig, (top, bottom) = plt.subplots(2, 1, figsize=(9, 6), sharex=True)
    for n, path in enumerate(a.traces):
        t, series, obs, act, ret = load(path, a.episode, a.steps)
        style = ["-", "--", ":", "-."][n % 4]
        for k in obs:
            if not dims or int(k[4:]) in dims:
                top.plot(t, series[k], style, lw=1, label=f"{path}: {k}" if n == 0 or len(a.traces) < 3 else None)
        for k in act:
            if not dims or int(k[4:]) in dims:
                bottom.plot(t, series[k], style, lw=1, label=f"{path} (return {ret:.0f}): {k}")
    top.set_ylabel("joint position observation")
    bottom.set_ylabel("action")
    bottom.set_xlabel(f"step (episode {a.episode})")
    for ax in (top, bottom):
        ax.grid(alpha=0.3)
        ax.legend(fontsize=6, ncol=2)
    fig.tight_layout()
    fig.savefig(a.png, dpi=100)
    return 0


if __name__ == "__main__":
    sys.exit(main())
