# Sourced by the grid scripts (scripts/table1_300k.sh, scripts/grids.sh). With
# COMMIT_EVERY=<minutes>, one background commit loop (scripts/grid_commit.sh) at a time: the
# one of the directory the current stage writes into. On exit the loop makes its last commit.
#   commits_for CONFIG OUT [COPY_CSV_TO]   stop the current loop, start one for OUT
#   commits_for                            stop the current loop
# shellcheck shell=bash
commit_loop_script="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)/grid_commit.sh"
commit_loop=""
commits_for() {
  if [[ -n "$commit_loop" ]]; then kill "$commit_loop" 2>/dev/null && wait "$commit_loop" || true; fi
  commit_loop=""
  if [[ -n "${COMMIT_EVERY:-}" && $# -gt 0 ]]; then
    bash "$commit_loop_script" --every "$COMMIT_EVERY" "$@" &
    commit_loop=$!
  fi
}
trap commits_for EXIT
