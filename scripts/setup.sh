#!/usr/bin/env bash
# Installs every Debian package copycat_imitation needs and builds the package.
# Idempotent and non-interactive; run as root on Debian 12.
#   scripts/setup.sh            install packages + build (Release)
#   scripts/setup.sh --no-build install packages only
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
# shellcheck source=env.sh
source "$here/env.sh"

packages=(
  build-essential cmake git
  ros-base-dev ros-message-generation ros-message-runtime catkin catkin-lint
  libroscpp-dev libnodeletlib-dev libnodeletlib-tools libnodelet-dev pluginlib-dev librosbag-dev libtf2-ros-dev libtf2-msgs-dev liburdfdom-dev
  libsensor-msgs-dev libgeometry-msgs-dev libstd-srvs-dev libros-rosgraph-msgs-dev
  librostest-dev python3-rostest python3-rospy python3-rosbag python3-roslaunch
  python3-rosunit python3-std-srvs python3-rosgraph-msgs python3-genmsg python3-gencpp
  python3-genpy python3-catkin-pkg python3-yaml python3-numpy python3-matplotlib
  libmujoco-dev libqhull-dev libeigen3-dev libyaml-cpp-dev zlib1g-dev libgtest-dev libgmock-dev
  python3-torch libopenblas0-pthread
  slurm-wlm munge
)

missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q 'install ok installed' || missing+=("$p")
done
if ((${#missing[@]})); then
  if [[ $(id -u) -ne 0 ]]; then
    echo "setup: need root to install: ${missing[*]}" >&2
    exit 1
  fi
  echo "setup: installing ${#missing[@]} Debian packages" >&2
  export DEBIAN_FRONTEND=noninteractive
  apt-get update -qq
  apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
fi

[[ "${1:-}" == "--no-build" ]] && exit 0
exec "$here/build.sh"
