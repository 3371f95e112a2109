#!/usr/bin/env python3
"""Plots a `copycat train-expert` learning curve: mean episode return vs env steps."""
import csv
import math
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def main(csv_path: str, png_path: str) -> int:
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
