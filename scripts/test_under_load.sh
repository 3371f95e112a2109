# N consecutive runs of the README's test command on a loaded machine (issue 15's bar): a
# `copycat bench train` loop runs beside them the whole time. Stops at the first failure.
#   bash scripts/test_under_load.sh [N]     (default 10; logs in /tmp/suite_<i>.log, summary /tmp/ten.log)
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
cd "$here/.." || exit 1
n="${1:-10}"
(while true; do copycat bench train >/dev/null 2>&1; done) &
load=$!
trap 'kill $load 2>/dev/null; pkill -f "copycat bench train"' EXIT
for i in $(seq 1 "$n"); do
  start=$(date +%s)
  bash scripts/test.sh >"/tmp/suite_$i.log" 2>&1
  rc=$?
  echo "run $i: rc $rc, $(tail -n 1 "/tmp/suite_$i.log"), $(($(date +%s) - start)) s, load $(cut -d' ' -f1-3 /proc/loadavg)" >>/tmp/ten.log
  [[ $rc -eq 0 ]] || exit 1
done
