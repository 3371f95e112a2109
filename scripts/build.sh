#!/usr/bin/env bash
# Configures and builds the catkin package in $COPYCAT_BUILD (default: ./build).
#   scripts/build.sh [extra cmake args]   e.g. -DCOPYCAT_SANITIZE=ON
# Environment: COPYCAT_BUILD_TYPE (Release), COPYCAT_JOBS (nproc).
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
# shellcheck source=env.sh
source "$here/env.sh"

mkdir -p "$COPYCAT_BUILD"
cmake -S "$COPYCAT_ROOT" -B "$COPYCAT_BUILD" \
  -DCMAKE_BUILD_TYPE="${COPYCAT_BUILD_TYPE:-Release}" \
  -DPYTHON_EXECUTABLE=/usr/bin/python3 -DPython3_EXECUTABLE=/usr/bin/python3 \
  -DCATKIN_ENABLE_TESTING=ON "$@" >"$COPYCAT_BUILD/configure.log" 2>&1 || {
  cat "$COPYCAT_BUILD/configure.log" >&2
  echo "build: cmake configure failed (log: $COPYCAT_BUILD/configure.log)" >&2
  exit 1
}
cmake --build "$COPYCAT_BUILD" -- -j"${COPYCAT_JOBS:-$(nproc)}"

# Put `copycat` on PATH (it stays rosrun-able from the devel space too).
bin="$COPYCAT_BUILD/devel/lib/copycat_imitation/copycat"
if [[ -x "$bin" && -w /usr/local/bin ]]; then
  ln -sf "$bin" /usr/local/bin/copycat
fi
