#!/usr/bin/env bash
# Fuzzes the inputs users and attackers control (test/fuzz/fuzz_targets.h) with libFuzzer:
# builds build-fuzz/ with clang (-DCOPYCAT_FUZZ=ON: coverage + AddressSanitizer everywhere),
# then runs each target for SECONDS (default 60) on its corpus, test/fuzz/corpus/<target>/,
# where new interesting inputs are kept. A crash leaves crash-* in build-fuzz/ and stops
# with a non-zero exit; fix it, add the input to the corpus (the replay test then keeps it).
#   scripts/fuzz.sh [SECONDS] [TARGET ...]     (targets: checkpoint options bag recording hdf5)
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
# shellcheck source=env.sh
source "$here/env.sh"
seconds="${1:-60}"
shift || true
targets=("$@")
((${#targets[@]})) || targets=(checkpoint options bag recording hdf5)
build="$COPYCAT_ROOT/build-fuzz"
mkdir -p "$build"
CC=clang CXX=clang++ cmake -S "$COPYCAT_ROOT" -B "$build" -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCOPYCAT_FUZZ=ON \
  -DCOPYCAT_NATIVE=OFF -DCATKIN_ENABLE_TESTING=OFF \
  -DPYTHON_EXECUTABLE=/usr/bin/python3 -DPython3_EXECUTABLE=/usr/bin/python3 >"$build/configure.log" 2>&1 || {
  cat "$build/configure.log" >&2
  exit 1
}
for t in "${targets[@]}"; do cmake --build "$build" --target "${t}_fuzz" -- -j"$(nproc)" >&2; done
bin="$build/devel/lib/copycat_imitation"
cd "$build"
for t in "${targets[@]}"; do
  corpus="$COPYCAT_ROOT/test/fuzz/corpus/$t"
  echo "fuzz: $t for $seconds s (corpus $corpus)" >&2
  "$bin/${t}_fuzz" -max_total_time="$seconds" -rss_limit_mb=1024 -max_len=262144 -print_final_stats=1 "$corpus" \
    2>"$build/${t}_fuzz.log" || { tail -n 40 "$build/${t}_fuzz.log" >&2; exit 1; }
  grep -E "stat::number_of_executed_units|stat::peak_rss_mb" "$build/${t}_fuzz.log" | sed "s/^/fuzz: $t: /" >&2
done
