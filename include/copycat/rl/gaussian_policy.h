// The expert: a diagonal Gaussian policy with a state-independent log std, whose mean is an
// MLP of the normalised full observation.
#pragma once

#include <yaml-cpp/yaml.h>

#include <memory>
#include <string>

#include "copycat/common/options.h"
#include "copycat/common/rng.h"
#include "copycat/nn/checkpoint.h"
#include "copycat/nn/mlp.h"
#include "copycat/rl/running_stat.h"

namespace copycat::rl {

// How the raw observation is standardised before the mean net.
//   running: (x - mean) / sqrt(var + 1e-8), clipped to +-obs_clip (this project's TRPO);
//   cs294:   (x - mean) / (sqrt(var) + 1e-6), unclipped (openai/imitation's Standardizer,
//            which the Berkeley CS294 experts of the paper's authors use).
enum class ObsNorm { kRunning, kCs294 };

}  // namespace copycat::rl

namespace copycat {
template <>
struct EnumNames<rl::ObsNorm> {
  static constexpr std::pair<rl::ObsNorm, const char*> kValues[] = {{rl::ObsNorm::kRunning, "running"},
                                                                    {rl::ObsNorm::kCs294, "cs294"}};
};
}  // namespace copycat

namespace copycat::rl {

struct PolicyNetOptions {
  std::vector<int> hidden = {64, 64};
  nn::LayerType activation = nn::LayerType::kTanh;
  double init_log_std = -0.5;
  double obs_clip = 10.0;
  ObsNorm obs_norm = ObsNorm::kRunning;

  template <typename Self, typename V>
  static void Fields(Self& self, V& v) {
    v("hidden", self.hidden);
    v("activation", self.activation);
    v("init_log_std", self.init_log_std);
    v("obs_clip", self.obs_clip);
    v("obs_norm", self.obs_norm);
  }
  void Validate() const;
};

class GaussianPolicy {
 public:
  GaussianPolicy(int obs_dim, int act_dim, const PolicyNetOptions& options, Rng& rng);

  // Normalises raw observations (obs_dim x n, column-major doubles) into `normalized`.
  void Normalize(const double* obs, int n, nn::Mat* normalized) const;
  // Mean actions for normalised observations.
  const nn::Mat& Mean(const nn::Mat& normalized);
  // Deterministic action of one raw observation (the expert at demonstration time).
  void ActDeterministic(const double* obs, double* action);

  int obs_dim() const { return obs_dim_; }
  int act_dim() const { return act_dim_; }
  nn::Mlp& mean_net() { return mean_net_; }
  nn::Mat& log_std() { return log_std_; }
  nn::Mat& log_std_grad() { return log_std_grad_; }
  RunningMeanStd& obs_rms() { return obs_rms_; }
  const PolicyNetOptions& options() const { return options_; }
  // Trainable parameters: mean net then log std ("pi.*").
  std::vector<nn::Param> Params();

  // Weights go into tensors; the observation statistics go into `meta` as exact hex floats
  // (a resumed run must continue bit for bit).
  void SaveTo(nn::Checkpoint* c, const std::string& prefix, YAML::Node* meta);
  void LoadFrom(const nn::Checkpoint& c, const std::string& prefix, const YAML::Node& meta);

 private:
  int obs_dim_, act_dim_;
  PolicyNetOptions options_;
  nn::Mlp mean_net_;
  nn::Mat log_std_, log_std_grad_;
  RunningMeanStd obs_rms_;
  nn::Mat scratch_;
};

}  // namespace copycat::rl
