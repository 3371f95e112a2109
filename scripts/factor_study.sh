#!/usr/bin/env bash
# The factor study of docs/results.md: config/experiments/factor_study_hopper.yaml once per
# demonstration source, each into runs/factor_study/<source>/ (resumable: finished cells are
# kept), then the table of both claims per source and method (scripts/factor_table.py,
# also written to runs/factor_study/factor_table.md).
#   nice -n 19 bash scripts/factor_study.sh [more copycat experiment options]
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
# shellcheck source=env.sh
source "$here/env.sh"
copycat="$COPYCAT_BIN/copycat"
config="$COPYCAT_ROOT/config/experiments/factor_study_hopper.yaml"
out="$COPYCAT_ROOT/runs/factor_study"
"$copycat" experiment --config "$config" --out "$out/paper" --source paper --no-plot "$@" >/dev/null
for source in paper_gym_skip_expert paper_smooth_expert paper_trajectory_split paper_per_dimension_norm; do
  "$copycat" experiment --config "$config" --out "$out/$source" --source "$source" \
    --methods bc_oh,fca_no_ib,fca,fca_joint --no-plot "$@" >/dev/null
done
/usr/bin/python3 "$here/factor_table.py" "$out" | tee "$out/factor_table.md"
