#!/usr/bin/env bash
# The full Table 1 at 300k iterations (issue 13, docs/results.md §4) in the order it is run:
# the pair behind claim 2 (bc_oh, fca) on every robot first, then the other six methods of the
# issue's bar, then Hopper's unconditioned adversary alone (the paper's Table 4, not in the
# bar), then fca_joint (the one-stage FCA, not in the bar), then the DAgger rows (round 0 =
# the BC-OH cell, the default start), Hopper's no-query control and Humanoid's rows (its own
# budgets), then the same DAgger rows with the whole-episode start in
# docs/results/table1_paper_300k_dagger_episodes. Every stage is the resumable runner on its
# directory, so re-running this continues where the last run stopped. With COMMIT_EVERY=<minutes>, the finished cells are committed that often
# (scripts/grid_commit.sh: only the grid's paths) and once more at the end.
#   COMMIT_EVERY=30 nohup nice -n 19 bash scripts/table1_300k.sh [--jobs 2] >> LOG 2>&1 &
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
# shellcheck source=env.sh
source "$here/env.sh"
copycat="$COPYCAT_BIN/copycat"
cd "$COPYCAT_ROOT"
grid=config/experiments/table1_paper_300k.yaml
out=docs/results/table1_paper_300k
# The DAgger rows with the whole-episode start (dagger_start: episodes) have their own directory.
episodes=docs/results/table1_paper_300k_dagger_episodes
episodes_config=config/experiments/table1_paper_300k_dagger_episodes.yaml

# shellcheck source=commit_loop.sh
source "$here/commit_loop.sh"
commits_for "$grid" "$out" docs/results/table1_paper_300k.csv

# A stage with a failed cell goes on to the next (the failure is in the cell's directory and
# in --status); rerunning the script retries it.
run_in() {
  local dir="$1"
  shift
  "$copycat" experiment --out "$dir" --no-plot "$@" || echo "table1_300k: a stage ended with exit $?" >&2
}
run() { run_in "$out" "$@"; }
run --config "$grid" --methods bc_oh,fca "$@"
run --config "$grid" --methods bc_so,bc_oh,bc_oh_rnn,dropout_bc,fca,fca_no_adversary,fca_no_tca,fca_no_ib "$@"
run --config config/experiments/table1_paper_300k_table4.yaml "$@"
run --config "$grid" "$@"
# DAgger, round 0 = the BC-OH cell (the default start), its no-query control, Humanoid's rows.
run --config config/experiments/table1_paper_300k_dagger.yaml "$@"
run --config config/experiments/table1_paper_300k_dagger_control.yaml "$@"
run --config config/experiments/table1_paper_300k_dagger_humanoid.yaml "$@"
# The same with the whole-episode start (the rows measured before 2026-12-20).
commits_for "$episodes_config" "$episodes"
run_in "$episodes" --config "$episodes_config" "$@"
run_in "$episodes" --config config/experiments/table1_paper_300k_dagger_control_episodes.yaml "$@"
run_in "$episodes" --config config/experiments/table1_paper_300k_dagger_humanoid_episodes.yaml "$@"
