#!/usr/bin/env bash
# What publishing /clock costs a lock-step loop: sim_node (lock-step, Hopper) driven by
# expert_node over TCP, with clock:=true (/clock every step, /use_sim_time for the graph) and
# clock:=false, each for SECONDS, alternating REPEATS times; prints steps/s from sim/status.
# /clock three ways: at every step (clock_rate_hz:=0), bounded (clock_rate_hz:=100, the
# default) and off.
# Then the same with a passive rospy node in the graph (rostopic echo of a quiet topic): under
# /use_sim_time every rospy node subscribes to /clock and handles each message in Python.
#   bash bench/clock_cost.sh [SECONDS=10] [REPEATS=2]   (pause background jobs first)
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
# shellcheck source=../scripts/env.sh
source "$here/scripts/env.sh"
# shellcheck disable=SC1091
set +u; source "$COPYCAT_DEVEL/setup.bash"; set -u
seconds="${1:-10}" repeats="${2:-2}"
export ROS_MASTER_URI=http://127.0.0.1:11399
roscore -p 11399 >/dev/null 2>&1 & core=$!
trap 'kill $core 2>/dev/null; wait $core 2>/dev/null || true' EXIT
sleep 3
steps() { rostopic echo -n 1 /sim/status/steps_total 2>/dev/null | head -1; }
for observer in none rospy; do
  for ((r = 0; r < repeats; ++r)); do
    for clock in every100 true false; do
      rate=0; [[ $clock == every100 ]] && rate=100
      roslaunch copycat_imitation sim.launch mode:=lockstep clock:="${clock/every100/true}" clock_rate_hz:=$rate \
        >/dev/null 2>&1 & sim=$!
      rosrun copycat_imitation expert_node __name:=expert >/dev/null 2>&1 & expert=$!
      pids=($sim $expert)
      if [[ $observer == rospy ]]; then
        sleep 2
        rostopic echo /quiet >/dev/null 2>&1 & pids+=($!)
      fi
      sleep 4
      a=$(steps); sleep "$seconds"; b=$(steps)
      kill -INT "${pids[@]}"; wait "${pids[@]}" 2>/dev/null || true
      rosparam delete /use_sim_time 2>/dev/null || true
      label=$([[ $clock == every100 ]] && echo "at_100_hz" || { [[ $clock == true ]] && echo every_step || echo off; })
      echo "observer=$observer clock=$label steps_per_s=$(( (b - a) / seconds ))"
    done
  done
done
