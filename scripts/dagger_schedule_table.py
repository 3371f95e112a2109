#!/usr/bin/env python3
"""The DAgger rows with each round's own schedule (dagger_schedule: per_round) next to the
carried ones and BC-OH: per robot and budget, the normalized return (mean +- population std over
seeds) and the 95% percentile-bootstrap intervals (10,000 resamples, seeded 0) of per_round minus
carried and of per_round minus BC-OH (BC-OH from the per_round file when it holds BC-OH cells, the
same machine's, else from the carried one).

usage: dagger_schedule_table.py PER_ROUND_results.csv TABLE1_results.csv
"""
import csv
import random
import statistics
import sys


def load(path):
    cells = {}
    with open(path) as f:
        for r in csv.DictReader(f):
            cells.setdefault((r["robot"], r["method"]), []).append(float(r["normalized_return"]))
    return cells


def interval(a, b, rng, n=10000):
    d = []
    for _ in range(n):
        sa = [a[rng.randrange(len(a))] for _ in a]
        sb = [b[rng.randrange(len(b))] for _ in b]
        d.append(sum(sa) / len(sa) - sum(sb) / len(sb))
    d.sort()
    return sum(a) / len(a) - sum(b) / len(b), d[int(0.025 * (n - 1))], d[int(-(-0.975 * (n - 1) // 1))]


def verdict(lo, hi):
    return "above" if lo > 0 else "below" if hi < 0 else "level"


def main(argv):
    if len(argv) != 3:
        sys.exit(__doc__)
    new, old = load(argv[1]), load(argv[2])
    rng = random.Random(0)
    print("| robot | method | seeds | per_round | carried | BC-OH | per_round − carried | per_round − BC-OH |")
    print("|---|---|---|---|---|---|---|---|")
    for robot in ["hopper", "walker2d", "half_cheetah", "ant", "humanoid", "reacher"]:
        for method in sorted({m for (r, m) in new if r == robot and m.startswith("dagger_")},
                             key=lambda m: int(m.split("_")[1])):
            # BC-OH from the same run as the per_round cells where it has them (the same machine).
            c = new.get((robot, "bc_oh")) or old.get((robot, "bc_oh"), [])
            a, b = new[(robot, method)], old.get((robot, method), [])
            row = ["%.3f ± %.3f" % (statistics.mean(v), statistics.pstdev(v)) if v else "-" for v in (a, b, c)]
            diffs = []
            for other in (b, c):
                if other:
                    e, lo, hi = interval(a, other, rng)
                    diffs.append("%+.3f [%+.3f, %+.3f] %s" % (e, lo, hi, verdict(lo, hi)))
                else:
                    diffs.append("-")
            print("| %s | %s | %d | %s | %s |" % (robot, method, len(a), " | ".join(row), " | ".join(diffs)))


if __name__ == "__main__":
    main(sys.argv)
