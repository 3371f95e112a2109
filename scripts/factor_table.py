#!/usr/bin/python3
"""The factor study's tables (docs/results.md) from runs of `copycat experiment` on one robot
under several demonstration sources (scripts/factor_study.sh): per source, the normalized
return and equal-sample predictability of each method (mean ± std over seeds), then both
claims with their 95% bootstrap intervals, read from each run's results.csv and claims.csv
(the intervals are computed by the experiment's report, not here).

  scripts/factor_table.py RUNS_DIR [SOURCE ...]   (default: every subdirectory with a claims.csv)"""
import csv
import pathlib
import statistics
import sys

FACTOR = {"paper": ("(the default)", "-"),
          "paper_gym_skip_expert": ("expert", "gym_skip (ours, the paper's kind)"),
          "paper_smooth_expert": ("expert", "expert (ours, smooth)"),
          "paper_trajectory_split": ("data protocol", "appendix size, split by trajectory"),
          "paper_per_dimension_norm": ("normalisation", "per dimension")}


def mean_std(values, fmt):
    if not values:
        return "-"
    m = statistics.fmean(values)
    s = statistics.pstdev(values) if len(values) > 1 else 0.0
    return f"{fmt % m} ± {fmt % s}" + ("" if len(values) >= 5 else f" (n={len(values)})")


def main(argv):
    root = pathlib.Path(argv[1])
    sources = argv[2:] or sorted(p.name for p in root.iterdir() if (p / "claims.csv").exists())
    sources.sort(key=lambda s: (s != "paper", s))
    methods = []
    rows = {}
    expert = {}
    for src in sources:
        with open(root / src / "results.csv") as f:
            for r in csv.DictReader(f):
                if r["method"] not in methods:
                    methods.append(r["method"])
                rows.setdefault((src, r["method"]), []).append(r)
                expert[src] = (float(r["expert_return"]), float(r["expert_action_predictability_equal_mse"]))
    out = ["| factor | value (source) | expert return | expert equal-sample pred. | "
           + " | ".join(f"{m}: normalized return / equal-sample pred." for m in methods) + " |",
           "|---|---|---|---|" + "---|" * len(methods)]
    for src in sources:
        factor, value = FACTOR.get(src, ("?", src))
        cells = []
        for m in methods:
            rs = rows.get((src, m), [])
            nr = [float(r["normalized_return"]) for r in rs]
            pe = [float(r["action_predictability_equal_mse"]) for r in rs if r["action_predictability_equal_mse"]]
            cells.append("-" if not rs else f"{mean_std(nr, '%.3f')} / {mean_std(pe, '%.2e')}")
        er, ep = expert[src]
        out.append(f"| {factor} | {value} (`{src}`) | {er:.0f} | {ep:.2e} | " + " | ".join(cells) + " |")
    out += ["", "| factor | value (source) | claim | difference | 95% interval | seeds | holds |",
            "|---|---|---|---|---|---|---|"]
    for src in sources:
        factor, value = FACTOR.get(src, ("?", src))
        with open(root / src / "claims.csv") as f:
            for c in csv.DictReader(f):
                pred = "predictability" in c["measure"]
                fmt = "%.2e" if pred else "%.3f"
                d, lo, hi = (float(c[k]) for k in ("difference", "ci95_low", "ci95_high"))
                out.append(f"| {factor} | {value} (`{src}`) | {c['claim']} | {fmt % d} | "
                           f"[{fmt % lo}, {fmt % hi}] | {c['n_a']} vs {c['n_b']} | {c['verdict']} |")
    print("\n".join(out))


if __name__ == "__main__":
    main(sys.argv)
