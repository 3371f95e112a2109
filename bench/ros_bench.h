// `copycat bench ros`: the node suite's speed. (1) A lock-step sim_node + policy_node loop
// over topics (steps/s, from the observation stream) against the same loop in-process
// (sim::Env + il::Policy). (2) policy_node's latency from observation to action with
// observations published at 1 kHz (p50/p99 over the round trip, measured by this process).
// Starts the graph with roslaunch (bench/ros_bench.launch; a master if none runs).
#pragma once

#include <ostream>

namespace copycat::bench {

struct RosBenchOptions {
  double seconds = 5.0;       // per measurement
  int realtime_priority = 0;  // > 0: SCHED_FIFO for the latency policy_node and this process
};

// Ends with `RESULT lockstep_steps_per_s=<x> policy_p99_us=<y>` on `out`.
int RunRosBench(const RosBenchOptions& options, std::ostream& out, std::ostream& log);

}  // namespace copycat::bench
