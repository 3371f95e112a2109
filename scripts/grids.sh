#!/usr/bin/env bash
# Every long grid that has not finished, in order of importance, so that one background command
# keeps both cores busy across sessions: the full Table 1 at 300k (issue 13,
# scripts/table1_300k.sh), then PALR at its own batch of 1024 (issue 17,
# config/experiments/successors_30k_palr.yaml). Each is the resumable runner on its own
# directory, so rerunning this continues where the last run stopped. With
# COMMIT_EVERY=<minutes>, finished cells are committed that often (scripts/grid_commit.sh).
#   COMMIT_EVERY=30 nohup nice -n 19 bash scripts/grids.sh >> LOG 2>&1 &
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
# shellcheck source=env.sh
source "$here/env.sh"
copycat="$COPYCAT_BUILD/devel/lib/copycat_imitation/copycat"
cd "$COPYCAT_ROOT"

bash "$here/table1_300k.sh" "$@"

palr=config/experiments/successors_30k_palr.yaml
out=docs/results/successors_30k_palr
if [[ -n "${COMMIT_EVERY:-}" ]]; then
  bash "$here/grid_commit.sh" --every "$COMMIT_EVERY" "$palr" "$out" &
  trap "kill $! 2>/dev/null && wait $! || true" EXIT  # its last commit
fi
"$copycat" experiment --config "$palr" --out "$out" --no-plot --jobs 2 "$@" ||
  echo "grids: the palr grid ended with exit $?" >&2
