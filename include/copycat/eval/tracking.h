// Closed-loop evaluation without a reward (issue 40): a policy for a robot file's robot, run in
// the sim from each demonstration's initial state, against the demonstration itself. The
// score is the joint-position RMSE over time between the rollout's observation and the
// demonstration's, tick by tick. For scale, the same for a zero command and for the
// demonstration's own commands replayed open loop (what a perfect copy of the actions alone
// would give, the sim's mismatch with the recording included).
//
// The initial state is the demonstration's full state at its first tick (data/recording.h:
// the joints the recording names; the others at the model's qpos0). A rollout stops at the
// demonstration's end, at the robot file's episode_steps, or where the robot's termination
// range ends it; the RMSE is over the ticks it ran.
#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

#include "copycat/data/demonstrations.h"

namespace copycat::il {
class Policy;
}  // namespace copycat::il

namespace copycat::eval {

struct TrackingEpisode {
  int demo = 0;   // its index in the demonstration set
  int ticks = 0;  // the ticks compared (the policy's rollout)
  double policy_rmse = 0, zero_rmse = 0, replay_rmse = 0;
  double policy_return = 0;        // the robot file's task reward summed (0 without a task)
  bool policy_terminated = false;  // the robot's termination range ended the policy's rollout
  // With `record`: the policy rollout's observation before each tick and its command.
  Eigen::MatrixXd observations, actions;
};

struct TrackingResult {
  std::vector<TrackingEpisode> episodes;
  double policy_rmse = 0, zero_rmse = 0, replay_rmse = 0;  // the means over episodes
  double policy_return = 0;
  bool has_task = false;  // whether the robot file defines a reward
  int max_ticks = 0;      // the bound on a rollout (the robot file's episode_steps)
};

// `demos` must be of a robot file's robot (env.robot_file) with a full state per tick, and
// `policy` for that robot (InvalidArgument naming what does not fit). `which`: the
// demonstrations to run from (indices).
TrackingResult EvaluateTracking(const data::DemoSet& demos, const std::vector<int>& which, il::Policy& policy,
                                bool record = false);

// The recorded rollouts as CSV, one row per tick: demo, tick, then the rollout's observation
// (obs_0..), the demonstration's (demo_obs_0..), the policy's command (act_0..) and the
// demonstration's (demo_act_0..).
std::string TrackingTraceCsv(const data::DemoSet& demos, const TrackingResult& result);

}  // namespace copycat::eval
