#!/usr/bin/env bash
# The main job on a fresh Debian 12 machine: installs what is missing, builds, and runs
# the default job. Today that is the robot table and the robots' self-check; it becomes
# the default Hopper pipeline once the pipeline exists.
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
# shellcheck source=env.sh
source "$here/env.sh"

bash "$here/setup.sh" >&2
copycat="$COPYCAT_BUILD/devel/lib/copycat_imitation/copycat"
"$copycat" envs
echo
"$copycat" envs --check
