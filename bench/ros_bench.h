// `copycat bench ros`: the node suite's speed. The Hopper control loop (sim_node +
// policy_node with a paper-size BC-OH policy) in four forms: lock-step and real time at
// 1 kHz, each as two processes over TCP and as nodelets in one manager. Reported from each
// loop's sim/status: steps/s, the reaction time observation -> action (p50/p99, measured
// by sim_node) and missed ticks; the lock-step rate against the same loop without ROS
// (sim::Env + il::Policy). Starts bench/ros_bench.launch with roslaunch (a master if none
// runs); the loops start paused and run one at a time.
#pragma once

#include <ostream>

namespace copycat::bench {

struct RosBenchOptions {
  double seconds = 5.0;       // per measurement
  int realtime_priority = 0;  // > 0: SCHED_FIFO for the sims and policies
};

// Ends with `RESULT lockstep_steps_per_s=<x> policy_p99_us=<y> policy_tcp_p99_us=<z>
// missed_ticks=<n>` on `out`: x over TCP; y and n in one process at 1 kHz; z over TCP.
int RunRosBench(const RosBenchOptions& options, std::ostream& out, std::ostream& log);

}  // namespace copycat::bench
