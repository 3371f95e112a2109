#!/usr/bin/env bash
# Configures and builds the catkin package in $COPYCAT_BUILD (default: ./build), with its devel
# space in $COPYCAT_DEVEL (default: ./devel; scripts/env.sh says why).
#   scripts/build.sh [--force] [extra cmake args]   e.g. -DCOPYCAT_SANITIZE=ON
# --force (or COPYCAT_FORCE_LINK=1): point /usr/local/bin/copycat at this checkout even if it
# points at another one.
# Environment: COPYCAT_BUILD_TYPE (Release), COPYCAT_JOBS (nproc).
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
# shellcheck source=env.sh
source "$here/env.sh"
if [[ "${1:-}" == "--force" ]]; then
  COPYCAT_FORCE_LINK=1
  shift
fi

mkdir -p "$COPYCAT_BUILD"
cmake -S "$COPYCAT_ROOT" -B "$COPYCAT_BUILD" \
  -DCMAKE_BUILD_TYPE="${COPYCAT_BUILD_TYPE:-Release}" \
  -DCATKIN_DEVEL_PREFIX="$COPYCAT_DEVEL" \
  -DPYTHON_EXECUTABLE=/usr/bin/python3 -DPython3_EXECUTABLE=/usr/bin/python3 \
  -DCATKIN_ENABLE_TESTING=ON "$@" >"$COPYCAT_BUILD/configure.log" 2>&1 || {
  cat "$COPYCAT_BUILD/configure.log" >&2
  echo "build: cmake configure failed (log: $COPYCAT_BUILD/configure.log)" >&2
  exit 1
}
cmake --build "$COPYCAT_BUILD" -- -j"${COPYCAT_JOBS:-$(nproc)}"
# The devel space sits inside the package: tools that crawl it for packages (catkin_lint,
# catkin build) skip it, as they skip build/.
touch "$COPYCAT_DEVEL/CATKIN_IGNORE"

# Put `copycat` on PATH (it stays rosrun-able from the devel space too), but never take the
# command over from another checkout without being told to.
bin="$COPYCAT_BIN/copycat"
link=/usr/local/bin/copycat
if [[ -x "$bin" && -w /usr/local/bin ]]; then
  current="$(readlink "$link" 2>/dev/null || true)"
  if [[ -e "$link" && ! -L "$link" ]]; then
    echo "build: $link is a file, not a link; left alone (this checkout's command: $bin)" >&2
  elif [[ -n "$current" && "$current" != "$bin" && -e "$current" && "${COPYCAT_FORCE_LINK:-0}" != 1 ]]; then
    echo "build: $link points at another checkout ($current); left alone." >&2
    echo "build:   this checkout's command: $bin (bash scripts/setup.sh --force to take the link over)" >&2
  elif [[ "$current" != "$bin" ]]; then
    ln -sfn "$bin" "$link"
    echo "build: linked $link -> $bin" >&2
  fi
fi
