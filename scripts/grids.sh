#!/usr/bin/env bash
# Every long grid that has not finished, in order of importance, so that one background command
# keeps both cores busy across sessions: the full Table 1 at 300k (issue 13,
# scripts/table1_300k.sh), then the methods after FCA at the same 300k schedule in the same
# directory (issue 17, config/experiments/table1_paper_300k_successors.yaml), then PALR at its
# own batch of 1024, at 30k iterations beside the other methods' 30k cells
# (config/experiments/successors_30k.yaml, whose other cells have finished; HalfCheetah's and
# Reacher's first). Each is the resumable runner
# on its directory, so rerunning this continues where the last run stopped. With
# COMMIT_EVERY=<minutes>, finished cells are committed that often (scripts/grid_commit.sh).
#   COMMIT_EVERY=30 setsid nohup nice -n 19 bash scripts/grids.sh >> LOG 2>&1 < /dev/null &
# (setsid: its own session, so that closing the shell that started it, or killing that
# shell's process group, does not stop it; cells resume from their claims if it does stop).
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
# shellcheck source=env.sh
source "$here/env.sh"
copycat="$COPYCAT_BIN/copycat"
cd "$COPYCAT_ROOT"

bash "$here/table1_300k.sh" "$@"

# shellcheck source=commit_loop.sh
source "$here/commit_loop.sh"
# grid CONFIG OUT [COPY_CSV_TO]: one resumable grid with its own commit loop.
grid() {
  commits_for "$@"
  "$copycat" experiment --config "$1" --out "$2" --no-plot --jobs 2 "${extra[@]}" ||
    echo "grids: $1 ended with exit $?" >&2
  commits_for
}
extra=("$@")
grid config/experiments/table1_paper_300k_successors.yaml docs/results/table1_paper_300k \
  docs/results/table1_paper_300k.csv
# PALR's HalfCheetah and Reacher cells first, two at once: with the repeats of their batches
# merged (nn/hscic.h) a cell takes about a third of a Hopper one, so whole rows finish early.
palr30k=(config/experiments/successors_30k.yaml docs/results/successors_30k)
commits_for "${palr30k[@]}"
"$copycat" experiment --config "${palr30k[0]}" --out "${palr30k[1]}" --list |
  awk '$3 == "palr" && ($2 == "half_cheetah" || $2 == "reacher") {print $1}' |
  xargs -r -n 1 -P 2 "$copycat" experiment --config "${palr30k[0]}" --out "${palr30k[1]}" --no-plot \
    "${extra[@]}" --cell || echo "grids: the cheap palr cells ended with exit $?" >&2
grid "${palr30k[@]}"
