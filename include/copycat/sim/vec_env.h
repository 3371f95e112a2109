// N copies of one robot stepped together on a thread pool (one mjData each, one shared
// mjModel). Copy i draws its reset noise from its own stream seeded MixSeed(seed, i), and
// the pool splits work by a fixed rule, so results do not depend on the thread count.
#pragma once

#include <cstdint>
#include <vector>

#include "copycat/common/thread_pool.h"
#include "copycat/sim/env.h"

namespace copycat::sim {

class VecEnv {
 public:
  // With auto_reset, a copy whose episode ends is reset at once: obs() then holds the first
  // observation of its new episode and final_obs() the last one of the finished episode.
  VecEnv(const EnvOptions& options, int num_envs, int num_threads, bool auto_reset = true);

  void Reset(uint64_t seed);

  // actions: num_envs x action_dim, row-major. Throws like Env::Step (naming the copy).
  void Step(const double* actions, int size);

  int num_envs() const { return static_cast<int>(envs_.size()); }
  int num_threads() const { return pool_.num_threads(); }
  int obs_dim(ObsMode mode) const { return envs_[0].obs_dim(mode); }
  int action_dim() const { return envs_[0].action_dim(); }

  // num_envs x obs_dim(mode), row-major.
  const std::vector<double>& obs(ObsMode mode) const { return mode == ObsMode::kFull ? obs_full_ : obs_pos_; }
  const std::vector<double>& final_obs(ObsMode mode) const {
    return mode == ObsMode::kFull ? final_full_ : final_pos_;
  }
  const std::vector<StepResult>& results() const { return results_; }
  // Length of each copy's current episode (the finished one, right after it ended).
  const std::vector<int>& episode_steps() const { return episode_steps_; }

  // Every copy's Env::SaveState(); RestoreStates also refreshes obs().
  std::vector<std::string> SaveStates() const;
  void RestoreStates(const std::vector<std::string>& states);

  Env& env(int i) { return envs_[i]; }
  const Env& env(int i) const { return envs_[i]; }

 private:
  void ObserveInto(int i, std::vector<double>& full, std::vector<double>& pos) const;

  std::vector<Env> envs_;
  ThreadPool pool_;
  bool auto_reset_;
  std::vector<double> obs_full_, obs_pos_, final_full_, final_pos_;
  std::vector<StepResult> results_;
  std::vector<int> episode_steps_;
};

}  // namespace copycat::sim
