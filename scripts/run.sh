#!/usr/bin/env bash
# The main job on a fresh Debian 12 machine: installs what is missing, builds, checks the
# robots, then runs the default Hopper pipeline in-process on the `paper` demonstration
# source (record 50k transitions with the authors' CS294 expert, draw 20k training windows
# -> train BC-OH and FCA at once for the paper's 300k iterations each -> evaluate) and prints
# its schedule, result table and the paper's claims. Pass options through to `copycat
# pipeline`, e.g.
#   bash scripts/run.sh --iterations 20000 --episodes 50
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
# shellcheck source=env.sh
source "$here/env.sh"

bash "$here/setup.sh" >&2
copycat="$COPYCAT_BIN/copycat"
"$copycat" envs --check >&2
"$copycat" pipeline --env hopper --source paper --out "$COPYCAT_ROOT/runs/pipeline_hopper" "$@"
