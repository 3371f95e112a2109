#!/usr/bin/env bash
# Trains (or resumes) the shipped TRPO experts into experts/<robot>/ with
# config/experts/<robot>.yaml, evaluates each under both protocols (50 episodes, seed 0) into
# experts/<robot>/eval_*.json and regenerates docs/experts.md.
#   scripts/train_experts.sh [robot ...]      (default: all six)
# Safe to interrupt: a rerun resumes every robot from its last checkpoint.
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
# shellcheck source=env.sh
source "$here/env.sh"
copycat="$COPYCAT_BIN/copycat"
robots=("$@")
((${#robots[@]})) || robots=(hopper walker2d half_cheetah reacher ant humanoid)
cd "$COPYCAT_ROOT"

for r in "${robots[@]}"; do
  echo "== $r (config/experts/$r.yaml)" >&2
  "$copycat" train-expert --env "$r" --out "experts/$r" --resume
  for p in paper gym; do
    "$copycat" evaluate --policy "experts/$r/expert.ckpt" --env "$r" --protocol "$p" \
      --episodes 50 --seed 0 --json > "experts/$r/eval_$p.json"
    cat "experts/$r/eval_$p.json" >&2
  done
done
/usr/bin/python3 "$here/expert_cards.py" "$COPYCAT_ROOT" > /dev/null
