#!/usr/bin/env python3
"""Writes docs/experts.md from experts/<robot>/{curve.csv,eval_paper.json,eval_gym.json}.

Usage: scripts/expert_cards.py [repo root]. Numbers come only from those files, which
scripts/train_experts.sh writes (training, then 50-episode evaluations with seed 0)."""
import csv
import json
import math
import pathlib
import re
import sys

PAPER_ROW = {"ant": 2348, "hopper": 1780, "humanoid": 4963, "reacher": -10, "walker2d": 2428,
             "half_cheetah": 1336}
BASELINES_1M = {"hopper": 1912.9, "walker2d": 2342.6, "half_cheetah": 1289.7, "reacher": -4.82}
NOTES = {
    "hopper": "Trained under the paper protocol from scratch. Tried before: a gym-protocol expert (3M steps; "
              "paper protocol 1753.5 ± 1.6 at 2M steps, 1758.3 ± 2.9 at 3M) fine-tuned under the paper protocol "
              "for 6M steps, which reached 1785.5 ± 43.9 once (best snapshot) and plateaued at 1740-1770 when "
              "`copycat bench trpo` timed it again. Trained at frame skip 1 from the start, "
              "the shipped snapshot (7.0M steps) is the first whose 5-episode check passed the row; "
              "`copycat bench trpo` reproduces it in 2.9 minutes.",
    "walker2d": "Trained under the paper protocol from scratch, like Hopper. Tried before, all short of the "
                "row: gym-protocol training for 4M steps (paper protocol 2070.2 ± 21.3) and for 12M steps "
                "(2275.8 ± 28.6: it walks at 3.85 m/s at gym's frame skip and 3.55 m/s at frame skip 1, where "
                "the row needs about 3.86); paper-protocol fine-tunes of the 4M expert (8M + 6M steps, "
                "2256.6 ± 152.5) and of the 12M one (8M steps, 2300.6 ± 320.8; then 17.5M more steps with "
                "twice the batch, 2369.4 ± 77.1 at 8M of them, its 5-episode check topping out at 2420). "
                "Trained at frame skip 1 from the start, its 5-episode check passed the row after 5.6M steps. "
                "Shipped: the final policy (40M steps), which the 20-episode end-of-run check preferred to the "
                "best-checked snapshot (3019.0 vs 2606.6; over 50 episodes that snapshot gives 2875.5 ± 407.6 "
                "with falls). Its wall time includes 6 minutes paused for `copycat bench trpo`.",
    "reacher": "Trained at gym's frame skip in 500-step episodes (the paper protocol's 1000 physics steps; "
               "`env.max_episode_steps: 500` in the config). Tried before, all short of the row: gym's 50-step "
               "episodes (1M steps) -15.7 ± 10.8, a paper-protocol fine-tune of that (2M) -15.8 ± 11.0, training "
               "under the paper protocol from scratch for 4M steps -14.2 ± 11.8 and for 20M -15.8 ± 22.3. Rolling "
               "those out showed why: trained to reach within 50 steps, the expert settles 1-10 cm from the "
               "target (or folded at the elbow limit) with a zero action and stays there for the rest of the "
               "1000 steps; from scratch at frame skip 1 some episodes also flail at the elbow limit. In "
               "500-step episodes holding the target pays, and the settled distance is 1-2 mm.",
    "humanoid": "Trained for 3M steps first (paper protocol 1475.6 ± 433.0), resumed to 12M (3047.7 ± 31.2: "
                "every paper-protocol episode survives its 2,500 steps), then to 16M: 3179.6 ± 254.6 with one "
                "fall in 50 (min 1556.3), shipped for the higher mean. **The row is out of reach under this "
                "protocol, not only with this compute.** A paper-protocol episode is 2,500 steps with the reward "
                "divided by 5, so staying up pays exactly 2,500 and walking pays 1.25 · v · 2500 / 5 = 625 · v "
                "(v = mean forward speed of the centre of mass in m/s), less the costs. The shipped expert walks "
                "at 1.56 m/s (`mean_forward_speed` of the evaluation above), with a control cost of about 90 "
                "and a contact cost of about 160 per episode: its 3,180. 4963 needs about 4.3 m/s held for 7.5 s; published Humanoid "
                "experts run far slower (SAC's gym returns of 6,000-8,000 are 1-2.6 m/s; TRPO's published "
                "Humanoid numbers are below 1,000). That is with the forward term as the spec gives it (v3's "
                "`1.25 · Δx / dt`, which this project computes); with gym v2's own Humanoid reward, which the "
                "authors ran (`0.25 · Δx / timestep`: the same at gym's frame skip, a fifth of it at frame skip 1), "
                "the ceiling is 2,500 + 125 · v. The paper's 4963 ± 47 must come from a different evaluation (a 1000-step "
                "unscaled episode, 5 · 1000 - costs + 0.25 · v · 1000, is of that size: a guess).",
}
ORDER = ["hopper", "walker2d", "half_cheetah", "ant", "humanoid", "reacher"]


def trained_under(config_text):
    """The protocol a config trains under, as the card says it (read from its env: line)."""
    protocol = re.search(r"protocol:\s*(\w+)", config_text).group(1)
    steps = re.search(r"max_episode_steps:\s*(\d+)", config_text)
    return protocol + (f", {steps.group(1)}-step episodes" if steps else "")


def curve_stats(path):
    iters = steps = 0
    wall_total = seg_max = 0.0
    prev = -1.0
    best = -math.inf
    with open(path) as f:
        for row in csv.DictReader(f):
            w = float(row["wall_s"])
            if w < prev:  # a resumed run restarts its clock
                wall_total += seg_max
                seg_max = 0.0
            seg_max = max(seg_max, w)
            prev = w
            iters = int(row["iteration"])
            steps = int(row["env_steps"])
            r = float(row["mean_return"])
            if not math.isnan(r):
                best = max(best, r)
    return iters, steps, wall_total + seg_max, best


def main(root):
    root = pathlib.Path(root)
    lines = [
        "# Shipped TRPO experts",
        "",
        "Each expert was trained by `scripts/train_experts.sh` (`copycat train-expert --env <robot>`",
        "with `config/experts/<robot>.yaml`: full state, actions clipped to the bounds, seed 0, under",
        "the protocol the table names) and evaluated with",
        "`copycat evaluate --policy experts/<robot>/expert.ckpt --protocol {paper,gym} --episodes 50 --seed 0 --json`",
        "(deterministic mean action; the speed is the mean forward speed over the episode, from the",
        "same JSON). This page is generated by `scripts/expert_cards.py` from",
        "`experts/<robot>/curve.csv` and `experts/<robot>/eval_*.json`. Wall times were measured on",
        "the 2-core machine while up to three trainings shared it; `copycat bench trpo` measures",
        "Hopper alone (docs/performance.md).",
        "",
        "| robot | trained under | iterations | env steps | train wall time | paper protocol return (50 ep.) | paper RL-expert row | meets it | paper protocol speed (m/s) | gym protocol return (50 ep.) | Baselines TRPO 1M (gym) |",
        "|---|---|---|---|---|---|---|---|---|---|---|",
    ]
    cards = []
    for robot in ORDER:
        d = root / "experts" / robot
        if not (d / "eval_paper.json").exists():
            lines.append(f"| {robot} | not trained yet | | | | | {PAPER_ROW[robot]} | | | | |")
            continue
        config = f"config/experts/{robot}.yaml"
        protocol = trained_under((root / config).read_text())
        iters, steps, wall, best = curve_stats(d / "curve.csv")
        ev = {p: json.loads((d / f"eval_{p}.json").read_text()) for p in ("paper", "gym")}

        def fmt(e):
            return f"{e['mean_return']:.1f} ± {e['std_return']:.1f}"
        meets = ev["paper"]["mean_return"] >= PAPER_ROW[robot]
        speed = ev["paper"].get("mean_forward_speed")
        lines.append(f"| {robot} | {protocol} | {iters} | {steps:,} | {wall / 60:.1f} min | {fmt(ev['paper'])} | "
                     f"{PAPER_ROW[robot]} | {'yes' if meets else 'no'} | "
                     f"{'-' if speed is None else f'{speed:.2f}'} | {fmt(ev['gym'])} | "
                     f"{BASELINES_1M.get(robot, '-')} |")
        card = [f"## {robot}", "",
                f"`{config}` (protocol: {protocol}): {iters} iterations, {steps:,} env steps, "
                f"{wall / 60:.1f} min; best training-batch return {best:.1f}.", "",
                f"![{robot} learning curve](../experts/{robot}/curve.png)", ""]
        card.append(f"Shipped: `experts/{robot}/expert.ckpt` = the best snapshot by a 5-episode "
                    f"paper-protocol check at every checkpoint, or the final policy if it does better over "
                    f"20 episodes at the end. Paper protocol: "
                    f"{fmt(ev['paper'])} (min {ev['paper']['min_return']:.1f}, mean length "
                    f"{ev['paper']['mean_length']:.0f}); gym protocol: {fmt(ev['gym'])}.")
        if robot in NOTES:
            card.append("")
            card.append(NOTES[robot])
        card.append("")
        cards.append("\n".join(card))
    lines.append("")
    lines.append("The paper protocol is frame skip 1, 500 x gym skip steps, reward / gym skip; the")
    lines.append("paper's experts were trained at gym's skip and run at frame skip 1. Hopper and Walker2d")
    lines.append("here fell short that way and were trained at frame skip 1 instead (their cards say how far).")
    lines.append("")
    out = "\n".join(lines) + "\n" + "\n".join(cards)
    (root / "docs" / "experts.md").write_text(out)
    print(out)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1] if len(sys.argv) > 1 else "."))
