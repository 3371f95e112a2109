// Rolling a policy out for evaluation: independent episodes, episode e seeded
// MixSeed(seed, e), run in parallel; results do not depend on the thread count.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <functional>
#include <memory>
#include <vector>

#include "copycat/sim/env.h"

namespace copycat {
class Progress;
}

namespace copycat::sim {

// Acts on one environment step by step; one instance per worker thread.
class Actor {
 public:
  virtual ~Actor() = default;
  virtual void BeginEpisode(const sim::Env& env) = 0;
  virtual void Act(const sim::Env& env, double* action) = 0;
};

struct EpisodeResult {
  double episode_return = 0;
  int length = 0;
  bool terminated = false;
  double forward_speed = 0;  // m/s along the robot's forward axis over the episode (NaN: Reacher)
  Eigen::MatrixXd actions;   // act_dim x length: what the actor output, when recorded
  // Also when recorded: the joint-position observation before each step (obs_dim x length,
  // the paper's observation, whatever the actor sees) and each step's reward.
  Eigen::MatrixXd observations;
  Eigen::VectorXd rewards;
};

std::vector<EpisodeResult> RunEpisodes(const sim::EnvOptions& env, int episodes, uint64_t seed, int threads,
                                       const std::function<std::unique_ptr<Actor>()>& make_actor,
                                       bool record_actions = false, Progress* progress = nullptr);

struct ReturnStats {
  double mean = 0, std = 0, min = 0, max = 0, mean_length = 0;
  double mean_forward_speed = 0;  // over episodes; NaN for Reacher
};
ReturnStats Summarize(const std::vector<EpisodeResult>& results);

}  // namespace copycat::sim
