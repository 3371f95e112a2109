# Sourced by every project script: ROS tooling needs Debian's python3, not a pyenv one.
export PATH="/usr/bin:/bin:/usr/sbin:/sbin:${PATH}"
unset PYTHONHOME PYTHONPATH PYENV_VERSION
export PYENV_VERSION=system
COPYCAT_ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
export COPYCAT_ROOT
export COPYCAT_BUILD="${COPYCAT_BUILD:-$COPYCAT_ROOT/build}"
