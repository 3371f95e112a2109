#!/usr/bin/env python3
"""Plots a learning curve: `copycat train-expert`'s mean episode return vs env steps, or
`copycat train`'s losses (train BC, test BC, the adversary's and the KL term) vs iteration.
    scripts/plot_curve.py CURVE.csv OUT.png"""
import csv
import math
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def plot_train(csv_path: str, png_path: str) -> int:
    rows = list(csv.DictReader(open(csv_path)))
    its = [int(r["iteration"]) for r in rows]
    fig, ax = plt.subplots(figsize=(7, 4))
    for key, label in (("bc", "train BC (batch)"), ("test_bc", "test BC"), ("adversary", "adversary (seen by E/F)"),
                       ("kl", "KL term"), ("d", "D / residual head (RAP)"), ("penalty", "HSCIC penalty (PALR)")):
        # A term that is off (0: the KL term before stage 2, the adversary after it) is not drawn.
        if key not in rows[0]:  # a curve from an older build
            continue
        values = [float(r[key]) if r[key] not in ("", "nan") and float(r[key]) > 0 else math.nan for r in rows]
        if any(v > 0 for v in values if not math.isnan(v)):
            ax.plot(its, values, lw=1, label=label)
    ax.set_yscale("log")
    ax.set_xlabel("iteration")
    ax.set_ylabel("loss")
    ax.set_title(csv_path)
    ax.grid(alpha=0.3)
    ax.legend()
    fig.tight_layout()
    fig.savefig(png_path, dpi=100)
    return 0


def main(csv_path: str, png_path: str) -> int:
    with open(csv_path) as f:
        header = f.readline()
    if header.startswith("iteration,"):
        return plot_train(csv_path, png_path)
    steps, returns = [], []
    with open(csv_path) as f:
        for row in csv.DictReader(f):
            r = float(row["mean_return"])
            if not math.isnan(r):
                steps.append(int(row["env_steps"]))
                returns.append(r)
    fig, ax = plt.subplots(figsize=(7, 4))
    ax.plot(steps, returns, lw=1)
    ax.set_xlabel("env steps")
    ax.set_ylabel("mean episode return (training batch, stochastic)")
    ax.set_title(csv_path)
    ax.grid(alpha=0.3)
    fig.tight_layout()
    fig.savefig(png_path, dpi=100)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1], sys.argv[2]))
