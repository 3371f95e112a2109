// TRPO (Schulman et al. 2015) on the full state of a robot: Gaussian MLP policy, value
// network, GAE, conjugate gradient on the analytic Fisher-vector product, and a
// backtracking line search that enforces the KL limit and a surrogate improvement.
// Rollouts run on the vectorised runner. Seeded; a checkpoint holds everything needed to
// continue bit for bit (networks, optimiser, simulator states, random streams).
#pragma once

#include <cstdint>
#include <memory>
#include <string>

#include "copycat/data/demonstrations.h"
#include "copycat/nn/adam.h"
#include "copycat/rl/trpo_math.h"
#include "copycat/sim/vec_env.h"

namespace copycat::rl {

struct TrpoOptions {
  sim::EnvOptions env;
  PolicyNetOptions policy;
  std::vector<int> value_hidden = {64, 64};
  int num_envs = 16;
  int threads = 2;
  int steps_per_iteration = 2048;  // summed over the copies
  int64_t total_env_steps = 1000000;
  double gamma = 0.99;
  double lambda = 0.98;
  double max_kl = 0.01;
  double cg_damping = 0.1;
  int cg_iterations = 10;
  int line_search_steps = 10;
  double value_lr = 1e-3;
  int value_epochs = 5;
  int value_batch = 64;
  int checkpoint_every = 10;  // iterations
  uint64_t seed = 0;

  TrpoOptions() {
    env.protocol = sim::Protocol::kGym;
    env.clip_actions = true;
  }
  template <typename Self, typename V>
  static void Fields(Self& self, V& v) {
    v("env", self.env);
    v("policy", self.policy);
    v("value_hidden", self.value_hidden);
    v("num_envs", self.num_envs);
    v("threads", self.threads);
    v("steps_per_iteration", self.steps_per_iteration);
    v("total_env_steps", self.total_env_steps);
    v("gamma", self.gamma);
    v("lambda", self.lambda);
    v("max_kl", self.max_kl);
    v("cg_damping", self.cg_damping);
    v("cg_iterations", self.cg_iterations);
    v("line_search_steps", self.line_search_steps);
    v("value_lr", self.value_lr);
    v("value_epochs", self.value_epochs);
    v("value_batch", self.value_batch);
    v("checkpoint_every", self.checkpoint_every);
    v("seed", self.seed);
  }
  void Validate() const;
};

struct TrpoStepStats {
  double kl = 0;
  double improvement = 0;  // surrogate gain of the accepted step (0 if rejected)
  double expected_improvement = 0;
  bool accepted = false;
  int backtracks = 0;
};

// One TRPO policy update on a batch (normalised observations); modifies pi in place.
TrpoStepStats TrpoStep(GaussianPolicy& pi, const SurrogateBatch& batch, double max_kl, double damping,
                       int cg_iterations, int line_search_steps);

struct IterationStats {
  int64_t iteration = 0;
  int64_t env_steps = 0;
  int episodes = 0;        // episodes that ended in this iteration
  double mean_return = 0;  // their mean return (NaN if none)
  double mean_length = 0;
  double kl = 0;
  double entropy = 0;
  double value_loss = 0;
  bool step_accepted = false;
  double steps_per_s = 0;
};

class Trpo {
 public:
  explicit Trpo(const TrpoOptions& options);

  IterationStats Iterate();
  bool Done() const { return env_steps_ >= options_.total_env_steps; }

  // Starts from a trained expert's policy (weights, log std, observation statistics), e.g.
  // to fine-tune under another protocol. The value network starts fresh.
  void InitPolicyFrom(const std::string& expert_path);

  void SaveCheckpoint(const std::string& path);
  static std::unique_ptr<Trpo> Resume(const std::string& path);
  // The deployable expert: kind "expert/trpo".
  void SaveExpert(const std::string& path);

  GaussianPolicy& policy() { return *policy_; }
  const TrpoOptions& options() const { return options_; }
  int64_t iteration() const { return iteration_; }
  int64_t env_steps() const { return env_steps_; }

 private:
  void UpdateValue(const nn::Mat& obs, const std::vector<double>& returns);

  TrpoOptions options_;
  Rng rng_;
  std::unique_ptr<sim::VecEnv> vec_;
  std::unique_ptr<GaussianPolicy> policy_;
  std::unique_ptr<nn::Mlp> value_;
  std::unique_ptr<nn::Adam> value_adam_;
  int64_t iteration_ = 0;
  int64_t env_steps_ = 0;
  std::vector<double> episode_return_, episode_length_;  // running, per copy
};

// A trained expert loaded for acting (deterministic mean action on the full observation):
// what records demonstrations and labels DAgger's states.
class Expert : public data::FullStatePolicy {
 public:
  static std::unique_ptr<Expert> Load(const std::string& path);
  void Act(const double* full_obs, double* action) override { policy_->ActDeterministic(full_obs, action); }
  const std::string& robot() const { return robot_; }
  GaussianPolicy& policy() { return *policy_; }
  const std::string& checksum() const { return checksum_; }  // of the file, for bag metadata

 private:
  std::string robot_, checksum_;
  Rng rng_{0};
  std::unique_ptr<GaussianPolicy> policy_;
};

// Writes `policy` as an "expert/trpo" checkpoint for `robot`; the entries of `extra` (a map,
// e.g. how it was trained) go into its metadata.
void SaveExpertCheckpoint(GaussianPolicy& policy, const std::string& robot, const YAML::Node& extra,
                          const std::string& path);

// The expert shipped for `robot`: experts/<robot>/expert.ckpt in the data root (throws if
// there is none).
std::string ShippedExpertPath(const std::string& robot);

}  // namespace copycat::rl
