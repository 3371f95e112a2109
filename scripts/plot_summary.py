#!/usr/bin/env python3
"""The one figure of docs/results.md's summary: per robot, each method's normalized return
(mean over seeds, with its 95% bootstrap interval) as a bar, and the paper's Table 1 value for
the same method normalized by the paper's expert return as a black mark. Reads the
paper_comparison.csv that `copycat experiment --report` writes.

usage: plot_summary.py paper_comparison.csv out.png [method ...]
       (default methods: the paper's eight offline methods and its two DAgger budgets)
"""
import csv
import math
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

DEFAULT_METHODS = ["bc_so", "bc_oh", "bc_oh_rnn", "dropout_bc", "fca_no_adversary", "fca_no_tca", "fca_no_ib",
                   "fca", "dagger_100", "dagger_1000"]
ROBOTS = ["hopper", "walker2d", "half_cheetah", "ant", "humanoid", "reacher"]


def number(text):
    return float(text) if text not in ("", "nan") else math.nan


def main(argv):
    if len(argv) < 3:
        sys.exit(__doc__)
    methods = argv[3:] or DEFAULT_METHODS
    rows = {}
    with open(argv[1]) as f:
        for r in csv.DictReader(f):
            method = r["method"]
            if r["robot"] == "humanoid":  # the paper's Humanoid DAgger budgets are 100k and 500k queries
                method = {"dagger_100000": "dagger_100", "dagger_500000": "dagger_1000"}.get(method, method)
            rows[(r["robot"], method)] = r
    robots = [r for r in ROBOTS if any((r, m) in rows for m in methods)]
    if not robots:
        sys.exit("plot_summary: no rows of %s in %s" % (", ".join(methods), argv[1]))
    fig, axes = plt.subplots(len(robots), 1, figsize=(9, 1.9 * len(robots)), sharex=True)
    if len(robots) == 1:
        axes = [axes]
    colors = plt.get_cmap("tab10")
    for ax, robot in zip(axes, robots):
        for i, m in enumerate(methods):
            r = rows.get((robot, m))
            if r is None:
                continue
            y, lo, hi = number(r["normalized_return"]), number(r["ci95_low"]), number(r["ci95_high"])
            ax.bar(i, y, color=colors(i % 10), alpha=0.75)
            ax.errorbar(i, y, yerr=[[y - lo], [hi - y]], color="black", capsize=3, linewidth=1)
            paper = number(r["paper_normalized_return"])
            if not math.isnan(paper):
                ax.plot([i - 0.38, i + 0.38], [paper, paper], color="black", linewidth=2.5)
        ax.set_ylabel(robot, rotation=0, ha="right", va="center")
        ax.axhline(0, color="grey", linewidth=0.5)
        ax.grid(axis="y", alpha=0.3)
    axes[-1].set_xticks(range(len(methods)))
    axes[-1].set_xticklabels(methods, rotation=30, ha="right")
    axes[0].set_title("Normalized return at 300k (bars: mean over 5 seeds, 95% bootstrap interval;\n"
                      "black line: the paper's Table 1, normalized by the paper's expert)", fontsize=10)
    fig.tight_layout()
    fig.savefig(argv[2], dpi=110)
    print("plot_summary: wrote %s" % argv[2])


if __name__ == "__main__":
    main(sys.argv)
