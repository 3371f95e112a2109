# Sourced by every project script: ROS tooling needs Debian's python3, not a pyenv one.
export PATH="/usr/bin:/bin:/usr/sbin:/sbin:${PATH}"
unset PYTHONHOME PYTHONPATH PYENV_VERSION
export PYENV_VERSION=system
COPYCAT_ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
export COPYCAT_ROOT
export COPYCAT_BUILD="${COPYCAT_BUILD:-$COPYCAT_ROOT/build}"
# The catkin devel space: beside build/, not inside it, because rosrun skips everything under
# <package>/build/ (so `rosrun copycat_imitation copycat` finds nothing in build/devel/). Its
# layout is a catkin workspace's: `source devel/setup.bash`. A build elsewhere than ./build
# keeps its devel space inside it.
if [[ -z "${COPYCAT_DEVEL:-}" ]]; then
  if [[ "$COPYCAT_BUILD" == "$COPYCAT_ROOT/build" ]]; then
    COPYCAT_DEVEL="$COPYCAT_ROOT/devel"
  else
    COPYCAT_DEVEL="$COPYCAT_BUILD/devel"
  fi
fi
export COPYCAT_DEVEL
export COPYCAT_BIN="$COPYCAT_DEVEL/lib/copycat_imitation"
