#!/usr/bin/env bash
# The full Table 1 at 300k iterations (issue 13, docs/results.md §4) in the order it is run:
# the pair behind claim 2 (bc_oh, fca) on every robot first, then the other six methods of the
# issue's bar, then Hopper's unconditioned adversary alone (the paper's Table 4, not in the
# bar), then fca_joint (the one-stage FCA, not in the bar), then the DAgger rows
# (Humanoid's with its own budgets). Every stage is the resumable
# runner on docs/results/table1_paper_300k, so re-running this continues where the last run
# stopped. With COMMIT_EVERY=<minutes>, the finished cells are committed that often
# (scripts/grid_commit.sh: only the grid's paths) and once more at the end.
#   COMMIT_EVERY=30 nohup nice -n 19 bash scripts/table1_300k.sh [--jobs 2] >> LOG 2>&1 &
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
# shellcheck source=env.sh
source "$here/env.sh"
copycat="$COPYCAT_BUILD/devel/lib/copycat_imitation/copycat"
cd "$COPYCAT_ROOT"
grid=config/experiments/table1_paper_300k.yaml
out=docs/results/table1_paper_300k
files=("$grid" "$out" docs/results/table1_paper_300k.csv)
if [[ -n "${COMMIT_EVERY:-}" ]]; then
  bash "$here/grid_commit.sh" --every "$COMMIT_EVERY" "${files[@]}" &
  trap "kill $! 2>/dev/null && wait $! || true" EXIT  # its last commit
fi

# A stage with a failed cell goes on to the next (the failure is in the cell's directory and
# in --status); rerunning the script retries it.
run() { "$copycat" experiment --out "$out" --no-plot "$@" || echo "table1_300k: a stage ended with exit $?" >&2; }
run --config "$grid" --methods bc_oh,fca "$@"
run --config "$grid" --methods bc_so,bc_oh,bc_oh_rnn,dropout_bc,fca,fca_no_adversary,fca_no_tca,fca_no_ib "$@"
run --config config/experiments/table1_paper_300k_table4.yaml "$@"
run --config "$grid" "$@"
run --config config/experiments/table1_paper_300k_dagger.yaml "$@"
run --config config/experiments/table1_paper_300k_dagger_humanoid.yaml "$@"
