// `copycat bench trpo`: TRPO on Hopper here: env steps/s, and wall time until the
// deterministic policy reaches the paper's RL-expert row under the paper protocol.
#pragma once

#include <cstdint>
#include <ostream>

namespace copycat::bench {

struct TrpoBenchOptions {
  double max_minutes = 15;            // wall-time budget (the goal), checks included
  int confirm_episodes = 50;          // a snapshot counts once its mean over this many episodes is at the row
  int64_t gym_curve_steps = 1000000;  // gym-protocol curves next to Baselines (0: skip them)
};

// Ends with `RESULT trpo_env_steps_per_s=<x> hopper_minutes_to_paper_row=<y>` (y = -1 if
// the budget ran out first).
int RunTrpoBench(const TrpoBenchOptions& options, std::ostream& out, std::ostream& log);

}  // namespace copycat::bench
