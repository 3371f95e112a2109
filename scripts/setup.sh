#!/usr/bin/env bash
# Installs every Debian package copycat_imitation needs and builds the package.
# Idempotent and non-interactive; run as root on Debian 12.
#   scripts/setup.sh            install packages + build (Release)
#   scripts/setup.sh --no-build install packages only
#   scripts/setup.sh --print-packages   list the Debian packages (from package.xml) and stop
#   scripts/setup.sh --force    as the first: also take /usr/local/bin/copycat over from another checkout
set -euo pipefail
if [[ "${1:-}" == "--force" ]]; then
  export COPYCAT_FORCE_LINK=1
  shift
fi
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
# shellcheck source=env.sh
source "$here/env.sh"

# Exactly what package.xml declares, each rosdep key through config/dependencies.tsv.
root="$(cd "$here/.." && pwd)"
mapfile -t keys < <(sed -n 's|^ *<\([a-z_]*_\)\{0,1\}depend>\([^<]*\)</.*|\2|p' "$root/package.xml" | sort -u)
packages=()
for key in "${keys[@]}"; do
  line="$(awk -F'\t' -v k="$key" '$1 == k {print $2}' "$root/config/dependencies.tsv")"
  [[ -n "$line" ]] || { echo "setup: package.xml declares '$key', which config/dependencies.tsv does not map" >&2; exit 1; }
  read -r -a debs <<<"$line"
  packages+=("${debs[@]}")
done
mapfile -t packages < <(printf '%s\n' "${packages[@]}" | sort -u)
if [[ "${1:-}" == "--print-packages" ]]; then
  printf '%s\n' "${packages[@]}"
  exit 0
fi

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
