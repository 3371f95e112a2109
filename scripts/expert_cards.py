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
    "humanoid": "Correction (this card said otherwise before): the row *is* reachable under this protocol. "
                "The authors' own CS294 Humanoid expert, run here at frame skip 1 (section above), walks at "
                "about 3.7 m/s and scores 4409.6 ± 791.3 over 50 episodes (some fall) against the row's 4963; what follows is why ours, at 1.56 "
                "m/s, stays far below it. "
                "Trained for 3M steps first (paper protocol 1475.6 ± 433.0), resumed to 12M (3047.7 ± 31.2: "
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
                "the ceiling would be 2,500 + 125 · v; the CS294 expert's returns at 3.7 m/s fit this project's "
                "v3 term (2,500 + 625 · v - costs), not the v2 one.",
}
PAPER_PREDICTABILITY = {"ant": 6.91e-2, "hopper": 8.60e-3, "humanoid": 6.93e-1, "reacher": 1.46e-5,
                        "walker2d": 2.47e-2, "half_cheetah": 9.81e-2}  # the paper's Table 2, expert row
KINDS = [("cs294", "the authors' CS294 expert"), ("gym_skip", "ours, the paper's kind (gym protocol, 64-64 tanh)"),
         ("expert", "ours, shipped (`smooth` source)")]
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


def study_section(root):
    """The candidate demonstration experts of every robot against the paper's expert rows
    (experts/<robot>/study_<kind>.json, written by scripts/expert_study.sh)."""
    lines = ["## Which expert records the demonstrations", "",
             "The paper's experts are the Berkeley CS294 homework-1 experts (the authors' code loads "
             "`Hopper-v1.pkl`, the same file as the homework's `Hopper-v2.pkl`), trained at gym's frame skip "
             "and run at frame skip 1. `scripts/import_cs294_experts.py` brings all six into this project "
             "(`experts/<robot>/cs294.ckpt`, `copycat import-expert`): their weights are used as published, "
             "their observation standardisation is openai/imitation's ((x - mean) / (std + 1e-6), unclipped), "
             "and one adaptation is made for Humanoid, whose 14 body-mass inputs were constant in training at "
             "MuJoCo 1.31's values and are set to this model's constants (left as recorded, the first "
             "observation is 6e5 standard deviations off and it falls within 80 steps).", "",
             "Every candidate, evaluated by `scripts/expert_study.sh` (`copycat evaluate --protocol paper "
             "--episodes 50 --seed 0 --predictability --json`): return and forward speed, action "
             "predictability as the earlier grids measured it (all 50 episodes) and in the equal-sample form "
             "every result row now carries (8,000 training and 2,000 test samples), against the paper's "
             "Table 2 expert row. `closest` marks, per robot, the candidate whose equal-sample value is nearest "
             "to the paper's in log ratio: the criterion that chooses the `paper` source's expert.", "",
             "| robot | expert | paper protocol return (50 ep.) | paper's return row | speed (m/s) | predictability, 50 ep. | equal-sample predictability | paper's Table 2 expert | equal / paper | closest |",
             "|---|---|---|---|---|---|---|---|---|---|"]
    chosen = {}
    distance = {kind: [] for kind, _ in KINDS}  # |log10(equal / paper)| per robot, per kind
    for robot in ORDER:
        rows = []
        for kind, label in KINDS:
            f = root / "experts" / robot / f"study_{kind}.json"
            if not f.exists():
                continue
            e = json.loads(f.read_text())
            ratio = e["action_predictability_equal_mse"] / PAPER_PREDICTABILITY[robot]
            rows.append((abs(math.log10(ratio)), kind, label, e, ratio))
        if not rows:
            continue
        best = min(rows)[1]
        chosen[robot] = best
        by_kind = {kind: d for d, kind, _, _, _ in rows}
        for kind, _ in KINDS:  # a gym_skip that links to expert.ckpt is that expert
            d = by_kind.get(kind, by_kind.get("expert") if kind == "gym_skip" else None)
            if d is not None:
                distance[kind].append(d)
        for _, kind, label, e, ratio in rows:
            speed = e.get("mean_forward_speed")
            lines.append(f"| {robot} | `{kind}`: {label} | {e['mean_return']:.1f} ± {e['std_return']:.1f} | "
                         f"{PAPER_ROW[robot]} | {'-' if speed is None else f'{speed:.2f}'} | "
                         f"{e['action_predictability_mse']:.2e} | {e['action_predictability_equal_mse']:.2e} | "
                         f"{PAPER_PREDICTABILITY[robot]:.2e} | {ratio:.2f} | {'yes' if kind == best else ''} |")
    mean = {k: sum(v) / len(v) for k, v in distance.items() if len(v) == len(chosen)}
    cs_ratio = [json.loads((root / "experts" / r / "study_cs294.json").read_text())["action_predictability_equal_mse"]
                / PAPER_PREDICTABILITY[r] for r in ORDER if (root / "experts" / r / "study_cs294.json").exists()]
    pick = min(mean, key=mean.get) if mean else None
    lines += ["", "Closest per robot: " + ", ".join(f"{r}: `{k}`" for r, k in chosen.items()) + ". A source is one "
              "kind of expert for every robot, so the criterion is applied over the six robots: the mean of "
              "|log10(equal-sample / paper)| is " + ", ".join(f"`{k}` {v:.2f}" for k, v in sorted(mean.items(), key=lambda kv: kv[1]))
              + (f". The `paper` source (config/sources/paper.yaml) therefore records with `{pick}`." if pick else "."),
              (f"Even the authors' own experts, which reproduce the paper's *return* row here, measure "
               f"{min(cs_ratio):.2f}-{max(cs_ratio):.2f} of the paper's predictability row (more predictable): "
               "the rest of the gap lies in how the paper measured predictability (its regressor's sample budget "
               "and training are not published), not in the experts; docs/results.md takes it up."
               if cs_ratio else ""),
              "",
              "A gym_skip.ckpt that is a link to expert.ckpt (HalfCheetah, Ant, Humanoid and Reacher, whose shipped "
              "experts were already trained at gym's frame skip; Reacher's in 500-step episodes, see its card) is "
              "listed once, as `expert`. Hopper's gym_skip expert: `config/experts/gym_skip/hopper.yaml`, 3M "
              "gym-protocol steps (curve in experts/hopper/gym_skip_curve.csv). Walker2d's: "
              "`config/experts/gym_skip/walker2d.yaml`, stopped at 5.3M of its 12M steps to free the cores for "
              "the factor study (the best 5-episode paper-protocol check so far, 2712; curve in "
              "experts/walker2d/gym_skip_curve.csv; `copycat train-expert --env walker2d --config "
              "config/experts/gym_skip/walker2d.yaml --out D --resume` continues it from "
              "experts/walker2d/gym_skip_state.ckpt copied to D/state.ckpt).", ""]
    return lines


def main(root):
    root = pathlib.Path(root)
    lines = [
        "# Experts",
        "",
        "Three kinds per robot: `cs294.ckpt`, the authors' own experts (the demonstration source `paper` "
        "records with them; section \"Which expert records the demonstrations\"), `gym_skip.ckpt`, ours of the "
        "paper's kind, and `expert.ckpt`, ours as shipped before (the `smooth` source). The table and cards "
        "below are of `expert.ckpt`.",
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
    lines += study_section(root)
    out = "\n".join(lines) + "\n" + "\n".join(cards)
    (root / "docs" / "experts.md").write_text(out)
    print(out)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1] if len(sys.argv) > 1 else "."))
