// CCIL (de Haan, Jayaraman, Levine, NeurIPS 2019), the paper's missing Table-1 row: a
// graph-parameterised policy (FcaOptions::graph_mask: E sees [x o G; G], G drawn
// Bernoulli(0.5) per input dimension for every training sample), then intervention by policy
// execution, as the authors' code does it (docs/methods.md):
//   w = 0; for k = 1..episodes: draw G with G_j ~ Bernoulli(sigmoid(w_j / T)) (the same as
//   p(G) ~ exp(<w, G> / T)); run one environment episode with the policy acting under G and
//   record its return; refit a ridge regression (alpha, with an unpenalised intercept) of all
//   returns so far on all masks so far; its coefficients are the new w.
// The deployed mask is G_j = [w_j > 0]. The budget is exactly `episodes` environment episodes
// (the FCA paper's "100 environment interactions"). The expert-query variant is not built.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "copycat/common/options.h"
#include "copycat/common/rng.h"
#include "copycat/il/method_hooks.h"
#include "copycat/sim/env.h"

namespace copycat {
class Progress;
}

namespace copycat::il {

class Policy;

struct CcilOptions {
  int episodes = 100;         // environment episodes of the intervention (the budget)
  double temperature = 10.0;  // T of the mask distribution (the authors' code)
  double ridge_alpha = 1.0;   // the ridge penalty (the authors' code: scikit-learn's default)
  // The FCA paper ran CCIL on Hopper, Walker2d, HalfCheetah and Reacher only; Ant and Humanoid
  // ("high-dimensional observations": 26 and 44 mask dimensions at history 2) are refused
  // unless this is set.
  bool allow_any_robot = false;

  template <typename Self, typename V>
  static void Fields(Self& self, V& v) {
    v("episodes", self.episodes);
    v("temperature", self.temperature);
    v("ridge_alpha", self.ridge_alpha);
    v("allow_any_robot", self.allow_any_robot);
  }
  void Validate() const;
};

// Throws InvalidArgument, saying why, for a robot the paper did not run CCIL on.
void CheckCcilRobot(const std::string& robot, const CcilOptions& options);

// Ridge regression with an unpenalised intercept (scikit-learn's Ridge): the w, b that
// minimise |y - X w - b|^2 + alpha |w|^2. X: n x d, one sample per row.
void RidgeFit(const Eigen::MatrixXd& x, const Eigen::VectorXd& y, double alpha, Eigen::VectorXd* w,
              double* b);

// G_j ~ Bernoulli(sigmoid(w_j / temperature)), independently.
Eigen::VectorXd SampleMask(const Eigen::VectorXd& w, double temperature, Rng& rng);

struct CcilResult {
  Eigen::VectorXd w;  // the last fit's coefficients, one per input dimension
  double intercept = 0;
  Eigen::VectorXd mask;                // the deployed mask: w_j > 0
  std::vector<Eigen::VectorXd> masks;  // the mask of every episode, in order
  std::vector<double> returns;         // and its return
  int episodes = 0;                    // environment episodes run (== options.episodes)
};

// The intervention on `policy` (method ccil) in `env` (the paper protocol): episode k is
// seeded MixSeed(seed, k), masks are drawn from MixSeed(seed, 1 << 20). Sets the final mask on
// the policy. `progress` (optional) counts episodes.
CcilResult RunCcilIntervention(Policy& policy, const sim::EnvOptions& env, const CcilOptions& options,
                               uint64_t seed, Progress* progress = nullptr);

// What `copycat train` and the experiment grid run after training a ccil policy: the
// intervention on the final checkpoint (kept.back()) in `env`, seeded from `seed`, then its
// mask written into every kept checkpoint.
CcilResult InterveneOnTrainedPolicy(const std::vector<std::string>& kept, const sim::EnvOptions& env,
                                    const CcilOptions& options, uint64_t seed, Progress* progress = nullptr);

// Writes `mask` into each checkpoint of `paths` (ccil policies), so every kept checkpoint acts
// with the mask the intervention found on the final one.
void ApplyCcilMask(const std::vector<std::string>& paths, const Eigen::VectorXd& mask);

// Method ccil's part of il::Train: the robot checked before training (CheckCcilRobot), and after
// it the intervention on the final checkpoint (InterveneOnTrainedPolicy in the demonstrations'
// environment, seeded from `seed`), its mask set on the trained policy too; TrainResult's
// `ccil` and `env_episodes` report it.
std::unique_ptr<MethodHooks> MakeCcilHooks(const CcilOptions& options, uint64_t seed);

}  // namespace copycat::il
