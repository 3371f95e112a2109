#!/usr/bin/env bash
# Trains (or resumes) the shipped TRPO experts, stage by stage, into experts/<stage>/, copies
# the last stage's expert to experts/<robot>/expert.ckpt, evaluates it under both protocols
# (50 episodes, seed 0) into experts/<robot>/eval_*.json and regenerates docs/experts.md.
#   scripts/train_experts.sh [robot ...]      (default: all six)
# Safe to interrupt: a rerun resumes every stage from its last checkpoint.
# Stages: gym-protocol training (config/experts/<robot>.yaml); where that fell short under the
# paper protocol, fine-tuning there (config/experts/<robot>_paper_finetune*.yaml, --init from
# the previous stage). The stage lists mirror STAGES in scripts/expert_cards.py.
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
# shellcheck source=env.sh
source "$here/env.sh"
copycat="$COPYCAT_BUILD/devel/lib/copycat_imitation/copycat"
robots=("$@")
((${#robots[@]})) || robots=(hopper walker2d half_cheetah reacher ant humanoid)
cd "$COPYCAT_ROOT"

stages() {
  case "$1" in
    *) echo "$1:$1" ;;
  esac
}

for r in "${robots[@]}"; do
  prev=""
  for stage in $(stages "$r"); do
    dir="${stage%%:*}" config="config/experts/${stage##*:}.yaml"
    echo "== $r: $dir ($config)" >&2
    init=()
    if [[ -n "$prev" && ! -f "experts/$dir/state.ckpt" ]]; then init=(--init "experts/$prev/expert.ckpt"); fi
    "$copycat" train-expert --config "$config" --out "experts/$dir" --resume "${init[@]}"
    prev="$dir"
  done
  [[ "$prev" == "$r" ]] || cp "experts/$prev/expert.ckpt" "experts/$r/expert.ckpt"
  for p in paper gym; do
    "$copycat" evaluate --policy "experts/$r/expert.ckpt" --env "$r" --protocol "$p" \
      --episodes 50 --seed 0 --json > "experts/$r/eval_$p.json"
    cat "experts/$r/eval_$p.json" >&2
  done
done
/usr/bin/python3 "$here/expert_cards.py" "$COPYCAT_ROOT" > /dev/null
