#include "copycat/rl/gaussian_policy.h"

#include "copycat/common/check.h"
#include "copycat/common/yaml_text.h"

namespace copycat::rl {

void PolicyNetOptions::Validate() const {
  COPYCAT_CHECK_ARG(!hidden.empty(), "policy.hidden is empty; expected layer widths");
  for (int h : hidden) COPYCAT_CHECK_ARG(h >= 1, "policy.hidden has width ", h, "; expected >= 1");
  COPYCAT_CHECK_ARG(obs_clip > 0, "policy.obs_clip is ", obs_clip, "; expected > 0");
}

GaussianPolicy::GaussianPolicy(int obs_dim, int act_dim, const PolicyNetOptions& options, Rng& rng)
    : obs_dim_(obs_dim),
      act_dim_(act_dim),
      options_((options.Validate(), options)),
      mean_net_(nn::PlainSpecs(options.hidden, act_dim, options.activation), obs_dim, rng),
      obs_rms_(obs_dim) {
  log_std_.setConstant(act_dim, 1, static_cast<nn::Scalar>(options.init_log_std));
  log_std_grad_.setZero(act_dim, 1);
  // Small last layer: initial actions close to 0 (a common choice for TRPO/PPO).
  auto params = mean_net_.Params();
  *params[params.size() - 2].value *= nn::Scalar(0.01);
}

void GaussianPolicy::Normalize(const double* obs, int n, nn::Mat* normalized) const {
  if (options_.obs_norm == ObsNorm::kCs294) {
    obs_rms_.NormalizeStdPlusEps(obs, n, normalized);
  } else {
    obs_rms_.Normalize(obs, n, options_.obs_clip, normalized);
  }
}

const nn::Mat& GaussianPolicy::Mean(const nn::Mat& normalized) {
  return mean_net_.Forward(normalized, nn::Mode::kEval);
}

void GaussianPolicy::ActDeterministic(const double* obs, double* action) {
  Normalize(obs, 1, &scratch_);
  const nn::Mat& mu = Mean(scratch_);
  for (int i = 0; i < act_dim_; ++i) action[i] = mu(i, 0);
}

std::vector<nn::Param> GaussianPolicy::Params() {
  std::vector<nn::Param> p = mean_net_.Params("pi.");
  p.push_back({"pi.log_std", &log_std_, &log_std_grad_});
  return p;
}

void GaussianPolicy::SaveTo(nn::Checkpoint* c, const std::string& prefix, YAML::Node* meta) {
  for (auto& p : mean_net_.Params(prefix)) c->Add(p.name, *p.value);
  c->Add(prefix + "log_std", log_std_);
  (*meta)["obs_mean"] = HexDoubles(obs_rms_.mean().data(), obs_dim_);
  (*meta)["obs_var"] = HexDoubles(obs_rms_.var().data(), obs_dim_);
  (*meta)["obs_count"] = HexDouble(obs_rms_.count());
}

void GaussianPolicy::LoadFrom(const nn::Checkpoint& c, const std::string& prefix, const YAML::Node& meta) {
  c.LoadInto(mean_net_.Params(prefix));
  log_std_ = c.Get(prefix + "log_std", act_dim_, 1);
  auto text = [&](const char* key) {
    COPYCAT_CHECK_ARG(meta[key].IsScalar(), "checkpoint '", c.source, "': metadata lacks ", key);
    return meta[key].as<std::string>();
  };
  const std::string what = "checkpoint '" + c.source + "'";
  const std::vector<double> mean = ParseDoubles(text("obs_mean"), obs_dim_, what + " obs_mean");
  const std::vector<double> var = ParseDoubles(text("obs_var"), obs_dim_, what + " obs_var");
  obs_rms_.mean() = Eigen::Map<const Eigen::VectorXd>(mean.data(), obs_dim_);
  obs_rms_.var() = Eigen::Map<const Eigen::VectorXd>(var.data(), obs_dim_);
  obs_rms_.set_count(ParseDoubles(text("obs_count"), 1, what + " obs_count")[0]);
}

}  // namespace copycat::rl
