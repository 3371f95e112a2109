#!/usr/bin/python3
"""The bf16 equivalence study's tables (docs/performance.md) from two runs of `copycat
experiment --config config/experiments/bf16_study.yaml`, one per precision:

  scripts/bf16_study.py RUNS_DIR [BF16_DIR]
    reads RUNS_DIR/fp32 and RUNS_DIR/BF16_DIR (default bf16): results.csv, claims.csv;
    docs/results/bf16_study holds both recipes' records: bf16 (the shipped one) and
    bf16_all_products (the observation layer in bf16 too)

Per robot and method: the mean over seeds of each measure in fp32 and in bf16 and the
difference bf16 - fp32 with a 95% bootstrap interval (10000 resamples, the seeds of each
precision resampled apart, seed 0), and whether the interval contains 0. Then each claim's
verdict and interval in both precisions, as the experiment's report computed them. Exits 1 if
a cell is missing from either run."""
import csv
import pathlib
import random
import statistics
import sys

MEASURES = [("normalized_return", "normalized return", "%.3f"),
            ("action_predictability_equal_mse", "equal-sample predictability MSE", "%.2e"),
            ("test_bc", "test loss", "%.2e")]


def load(path):
    with open(path) as f:
        return list(csv.DictReader(f))


def bootstrap_diff(a, b, resamples=10000, seed=0):
    rng = random.Random(seed)
    diffs = []
    for _ in range(resamples):
        ra = [rng.choice(a) for _ in a]
        rb = [rng.choice(b) for _ in b]
        diffs.append(statistics.fmean(rb) - statistics.fmean(ra))
    diffs.sort()
    return diffs[int(0.025 * resamples)], diffs[int(0.975 * resamples) - 1]


def main(argv):
    if len(argv) not in (2, 3):
        print(__doc__, file=sys.stderr)
        return 2
    root = pathlib.Path(argv[1])
    dirs = {"fp32": root / "fp32", "bf16": root / (argv[2] if len(argv) == 3 else "bf16")}
    runs = {p: load(d / "results.csv") for p, d in dirs.items()}
    cells = {p: {(r["robot"], r["method"], r["seed"]): r for r in rows} for p, rows in runs.items()}
    missing = set(cells["fp32"]) ^ set(cells["bf16"])
    if missing:
        print(f"cells in only one run: {sorted(missing)}", file=sys.stderr)
        return 1
    for r in runs["bf16"]:
        if r.get("precision", "") != "bf16":
            print(f"{r['robot']} {r['method']} seed {r['seed']}: trained in '{r.get('precision')}', not bf16",
                  file=sys.stderr)
            return 1
    groups = []
    for r in runs["fp32"]:
        if (r["robot"], r["method"]) not in groups:
            groups.append((r["robot"], r["method"]))
    print("| robot | method | measure | fp32 (mean of seeds) | bf16 | bf16 - fp32 [95% interval] | contains 0 |")
    print("| --- | --- | --- | --- | --- | --- | --- |")
    all_zero = True
    for robot, method in groups:
        seeds = sorted({s for (rb, m, s) in cells["fp32"] if rb == robot and m == method}, key=int)
        for key, name, fmt in MEASURES:
            a = [float(cells["fp32"][(robot, method, s)][key]) for s in seeds]
            b = [float(cells["bf16"][(robot, method, s)][key]) for s in seeds]
            lo, hi = bootstrap_diff(a, b)
            zero = lo <= 0 <= hi
            all_zero = all_zero and zero
            d = statistics.fmean(b) - statistics.fmean(a)
            print(f"| {robot} | {method} | {name} | {fmt % statistics.fmean(a)} | {fmt % statistics.fmean(b)} | "
                  f"{fmt % d} [{fmt % lo}, {fmt % hi}] | {'yes' if zero else '**no**'} |")
    print()
    rates = {p: statistics.fmean(float(r["train_iterations_per_s"]) for r in rows) for p, rows in runs.items()}
    print(f"Mean training rate over the cells (2 at once): fp32 {rates['fp32']:.0f} it/s, "
          f"bf16 {rates['bf16']:.0f} it/s.")
    print()
    claims = {p: load(d / "claims.csv") for p, d in dirs.items()}
    cols = list(claims["fp32"][0].keys())
    print("Claims (the experiments' own reports, claims.csv):")
    print()
    print("| precision | " + " | ".join(cols) + " |")
    print("| --- " * (len(cols) + 1) + "|")
    for p in ("fp32", "bf16"):
        for r in claims[p]:
            print(f"| {p} | " + " | ".join(r[c] for c in cols) + " |")
    print()
    print("Every interval contains 0." if all_zero else "Not every interval contains 0 (rows marked **no**).")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
