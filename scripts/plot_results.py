#!/usr/bin/env python3
"""Plots `copycat experiment` results the way the paper's figures do: per robot, normalized
return (y) against action predictability (x, log scale; lower = more copycat), one point per
method (mean over seeds, with a bar of ± the std of the normalized return over seeds,
population form as in the tables, so that a gap inside the noise looks like one) with an arrow
from BC-OH to each other method, and the expert's predictability as a vertical line. The predictability is the equal-sample form, the one the
claims use (the older form for CSVs without it).

usage: plot_results.py results.csv out_dir   ->  out_dir/predictability_vs_reward.png
"""
import csv
import math
import os
import sys
from collections import defaultdict

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
from matplotlib.ticker import NullFormatter  # noqa: E402


def mean(values):
    values = [v for v in values if not math.isnan(v)]
    return sum(values) / len(values) if values else float("nan")


def std(values):
    values = [v for v in values if not math.isnan(v)]
    if not values:
        return float("nan")
    m = sum(values) / len(values)
    return math.sqrt(sum((v - m) ** 2 for v in values) / len(values))


def number(text):
    return float(text) if text not in ("", None) else float("nan")


def main(csv_path, out_dir):
    cells = defaultdict(lambda: defaultdict(list))
    expert_pred = {}
    robots, methods = [], []
    with open(csv_path) as f:
        for row in csv.DictReader(f):
            r, m = row["robot"], row["method"]
            if r not in robots:
                robots.append(r)
            if m not in methods:
                methods.append(m)
            equal = "action_predictability_equal_mse" in row and row["action_predictability_equal_mse"] != ""
            key = "action_predictability_equal_mse" if equal else "action_predictability_mse"
            cells[r][m].append((number(row[key]), number(row["normalized_return"])))
            expert_pred[r] = number(row["expert_" + key])
    if not robots:
        print("plot_results: no rows in", csv_path, file=sys.stderr)
        return 1
    fig, axes = plt.subplots(1, len(robots), figsize=(4.2 * len(robots), 4), squeeze=False)
    colors = plt.rcParams["axes.prop_cycle"].by_key()["color"]
    handles = {}
    for ax, robot in zip(axes[0], robots):
        points = {}
        for i, m in enumerate(methods):
            if m not in cells[robot]:
                continue
            x = mean([p for p, _ in cells[robot][m]])
            y = mean([n for _, n in cells[robot][m]])
            points[m] = (x, y)
            color = colors[i % len(colors)]
            ax.errorbar([x], [y], yerr=[std([n for _, n in cells[robot][m]])], color=color, lw=1, capsize=3,
                        zorder=2)
            handles[m] = ax.scatter([x], [y], color=color, label=m, zorder=3)
        if "bc_oh" in points:
            x0, y0 = points["bc_oh"]
            for m, (x, y) in points.items():
                if m != "bc_oh" and not any(math.isnan(v) for v in (x0, y0, x, y)):
                    ax.annotate("", xy=(x, y), xytext=(x0, y0),
                                arrowprops=dict(arrowstyle="->", color="gray", lw=0.8))
        if not math.isnan(expert_pred.get(robot, float("nan"))):
            handles["expert predictability"] = ax.axvline(expert_pred[robot], color="black", ls="--", lw=0.8)
        ax.set_xscale("log")
        ax.xaxis.set_minor_formatter(NullFormatter())  # the minor labels overlap
        ax.set_title(robot)
        ax.set_xlabel("action predictability MSE (lower = more copycat)")
        ax.set_ylabel("normalized return")
        ax.grid(True, alpha=0.3)
    # One legend for the figure: every method of the grid, in the grid's order.
    order = [m for m in methods if m in handles] + ["expert predictability"]
    order = [m for m in order if m in handles]
    ncol = max(1, min(len(order), 2 * len(robots) + 1))
    rows = math.ceil(len(order) / ncol)
    fig.legend([handles[m] for m in order], order, loc="lower center", ncol=ncol, fontsize=8, frameon=False)
    fig.tight_layout(rect=(0, 0.06 * rows, 1, 1))
    os.makedirs(out_dir, exist_ok=True)
    path = os.path.join(out_dir, "predictability_vs_reward.png")
    fig.savefig(path, dpi=110)
    print("plot_results: wrote", path, file=sys.stderr)
    return 0


if __name__ == "__main__":
    if len(sys.argv) != 3:
        print(__doc__, file=sys.stderr)
        sys.exit(2)
    sys.exit(main(sys.argv[1], sys.argv[2]))
