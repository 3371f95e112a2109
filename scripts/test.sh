#!/usr/bin/env bash
# The whole test suite on a fresh Debian 12 machine: installs what is missing, builds, runs
# every gtest and rostest through catkin, and ends with one line `N passed, N failed`.
# Exits non-zero on any failure (catkin's `make run_tests` alone does not).
set -uo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
# shellcheck source=env.sh
source "$here/env.sh"

bash "$here/setup.sh" || { echo "0 passed, 1 failed"; exit 1; }

cd "$COPYCAT_BUILD" || exit 1
rm -rf test_results
echo "test: building tests" >&2
make -j"${COPYCAT_JOBS:-$(nproc)}" tests >build_tests.log 2>&1 || {
  tail -n 60 build_tests.log >&2
  echo "0 passed, 1 failed"
  exit 1
}
# shellcheck disable=SC1091
set +u
source "$COPYCAT_DEVEL/setup.bash"
set -u
echo "test: running tests" >&2
make -j1 run_tests 2>&1 | tee run_tests.log | grep -E '^\[  (PASSED|FAILED) *\]|^\[ROSTEST\]|FAILURE|error:' >&2

catkin_test_results test_results >catkin_test_results.log 2>&1
catkin_rc=$?
tail -n 1 catkin_test_results.log >&2
/usr/bin/python3 "$here/summarize_tests.py" test_results
summary_rc=$?
if [[ $catkin_rc -ne 0 || $summary_rc -ne 0 ]]; then exit 1; fi
exit 0
