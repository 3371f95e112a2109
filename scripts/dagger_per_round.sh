#!/usr/bin/env bash
# Issue 42's reruns in the background, resumable: the DAgger rows of Table 1 at 300k with the
# per-round schedule (five robots, then Humanoid), then the Reacher 2x2 study's cells
# (training-set size x normalisation, 30k) into docs/results/reacher_dagger_size_per_round/.
# With COMMIT_EVERY=<minutes>, finished cells are committed that often (scripts/grid_commit.sh).
#   COMMIT_EVERY=20 setsid nohup nice -n 19 bash scripts/dagger_per_round.sh >> LOG 2>&1 < /dev/null &
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
# shellcheck source=env.sh
source "$here/env.sh"
copycat="${COPYCAT_CMD:-$COPYCAT_BIN/copycat}"  # COPYCAT_CMD: a frozen copy, so rebuilds do not change a running rerun
cd "$COPYCAT_ROOT"
# shellcheck source=commit_loop.sh
source "$here/commit_loop.sh"
grid() {
  commits_for "$1" "$2"
  "$copycat" experiment --config "$1" --out "$2" --no-plot --jobs 2 || echo "dagger_per_round: $1 ended with exit $?" >&2
  commits_for
}
out=docs/results/table1_paper_300k_dagger_per_round
grid config/experiments/table1_paper_300k_dagger_per_round.yaml "$out"
for size in 1000 1000_per_dimension 40000 40000_per_dimension; do
  grid "config/experiments/reacher_dagger_size_$size.yaml" "docs/results/reacher_dagger_size_per_round/t$size"
done
grid config/experiments/table1_paper_300k_dagger_per_round_humanoid.yaml "$out"
