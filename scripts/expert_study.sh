#!/usr/bin/env bash
# The expert study of docs/experts.md: every candidate demonstration expert of every robot
# (cs294: the authors' own; gym_skip: ours of the paper's kind; expert: ours, the `smooth`
# source's) under the paper protocol, 50 episodes, seed 0, with both predictability forms:
#   copycat evaluate --policy experts/<robot>/<kind>.ckpt --protocol paper --episodes 50 \
#       --seed 0 --predictability --json  > experts/<robot>/study_<kind>.json
# A gym_skip.ckpt that links to expert.ckpt is the same file and is not evaluated twice.
# Then regenerates docs/experts.md (scripts/expert_cards.py).
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
# shellcheck source=env.sh
source "$here/env.sh"
copycat="$COPYCAT_BIN/copycat"
cd "$COPYCAT_ROOT"
for robot in hopper walker2d half_cheetah ant humanoid reacher; do
  for kind in cs294 gym_skip expert; do
    ckpt="experts/$robot/$kind.ckpt"
    [[ -e "$ckpt" && ! -L "$ckpt" ]] || continue
    out="experts/$robot/study_$kind.json"
    [[ -s "$out" && "$out" -nt "$ckpt" ]] && continue
    echo "expert_study: $robot $kind" >&2
    "$copycat" evaluate --policy "$ckpt" --protocol paper --episodes 50 --seed 0 --threads 1 \
      --predictability --json >"$out.tmp"
    mv "$out.tmp" "$out"
  done
done
/usr/bin/python3 "$here/expert_cards.py" >/dev/null
