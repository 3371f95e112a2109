#!/usr/bin/env bash
# Rebuilds a grid's tables and plots from its finished cells and commits the small result files
# (result.json, expert.json, results.*, claims.csv, curves; checkpoints and bags are ignored
# by git), so that the next machine resumes from the repository.
#   scripts/grid_commit.sh [--every MINUTES | --carry] CONFIG OUT [COPY_CSV_TO]
# --carry (once, at a session's end) also commits the training state (*.state.ckpt, a few MB)
# of every cell that has not finished, so that a cell of hours resumes on the next machine
# instead of starting over (il::TrainOrResume accepts a state whose options, demonstration
# seed and expert match). Those states are otherwise left out: the commits of a running grid
# never take a newer one, and a carried state leaves git when its cell finishes.
# With --every it commits that often, and once more when it gets SIGTERM (the grid scripts
# start it in the background beside their runner and stop it, and wait for it, when they end).
# e.g. scripts/grid_commit.sh config/experiments/table1_paper_300k.yaml \
#        docs/results/table1_paper_300k docs/results/table1_paper_300k.csv
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
# shellcheck source=env.sh
source "$here/env.sh"
every="" carry=""
if [[ "${1:-}" == "--carry" ]]; then
  carry=1
  shift
elif [[ "${1:-}" == "--every" ]]; then
  [[ "${2:-}" =~ ^[1-9][0-9]*$ ]] || { echo "grid_commit: --every needs whole minutes >= 1, got '${2:-}'" >&2; exit 2; }
  every="$2"
  shift 2
fi
[[ $# -ge 2 ]] || { echo "usage: $0 [--every MINUTES] CONFIG OUT [COPY_CSV_TO]" >&2; exit 2; }
config="$1" out="$2" copy="${3:-}"
copycat="${COPYCAT_CMD:-$COPYCAT_BIN/copycat}"  # COPYCAT_CMD: the runner's own copy (scripts/dagger_per_round.sh)

commit_once() {
  nice -n 5 "$copycat" experiment --config "$config" --out "$out" --report >/dev/null  # tables and plots
  [[ -z "$copy" ]] || cp "$out/results.csv" "$copy"
  cd "$COPYCAT_ROOT"
  git add -- "$out" ":(exclude,glob)$out/**/*.state.ckpt" ${copy:+"$copy"}
  local state states=()  # the training states whose change this commit takes
  while IFS= read -r state; do  # a carried state whose cell finished (or that is gone): out of git
    if [[ ! -f "$state" || -f "$(dirname "$state")/result.json" ]]; then
      rm -f -- "$state"
      git rm -q --cached -f --ignore-unmatch -- "$state"
      states+=("$state")
    fi
  done < <(git ls-files -- "$out" | grep '\.state\.ckpt$' || true)
  if [[ -n "$carry" ]]; then
    while IFS= read -r state; do
      [[ -f "$(dirname "$state")/result.json" ]] || { git add -f -- "$state" && states+=("$state"); }
    done < <(find "$out" -name '*.state.ckpt' | sort)
  fi
  # Data lines of results.csv (an empty file before the first cell: 0, not -1).
  local finished paths
  finished=$(awk 'NR > 1' "$out/results.csv" 2>/dev/null | wc -l)
  # Exactly these paths (a commit with paths takes their working-tree files): the grid's staged
  # files but no other state, so that a running cell's newer state never goes in.
  mapfile -t paths < <(git diff --cached --name-only -- "$out" ${copy:+"$copy"} | grep -v '\.state\.ckpt$' || true)
  paths+=("${states[@]}")
  if ((${#paths[@]} == 0)); then
    echo "grid_commit: nothing new in $out ($finished cells finished)"
  else
    # Only the grid's paths: whatever else is staged stays staged.
    git commit -q -m "$(basename "$out"): $finished cells finished" -- "${paths[@]}"
    echo "grid_commit: committed $out ($finished cells finished)"
  fi
}

if [[ -z "$every" ]]; then
  commit_once
  exit
fi
# A failed commit (a lock held by a manual commit, say) is retried at the next tick. SIGTERM
# (the grid script's exit) ends the loop with one last commit, made after the signal, so the
# grid's final cells are in it; a commit in progress when the signal comes finishes first.
stop=""
trap 'stop=1' TERM
while [[ -z "$stop" ]]; do
  sleep "$((every * 60))" &
  wait $! || true
  kill $! 2>/dev/null || true
  [[ -n "$stop" ]] || (commit_once) || true
done
commit_once
