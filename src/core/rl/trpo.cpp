#include "copycat/rl/trpo.h"

#include <chrono>
#include <cmath>
#include <limits>
#include <numeric>

#include "copycat/common/check.h"
#include "copycat/common/paths.h"
#include "copycat/common/yaml_text.h"
#include "copycat/nn/loss.h"
#include "copycat/sim/task.h"
#include "copycat/nn/random.h"

namespace copycat::rl {
namespace {

double Now() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

double FromHex(const YAML::Node& n) { return std::strtod(n.as<std::string>().c_str(), nullptr); }

// The policy's weights into tensors and its observation statistics into meta["policy"].
void SavePolicy(GaussianPolicy& pi, nn::Checkpoint* c, YAML::Node* meta) {
  YAML::Node pol;
  pi.SaveTo(c, "pi.", &pol);
  (*meta)["policy"] = pol;
}

}  // namespace

void TrpoOptions::Validate() const {
  env.Validate();
  policy.Validate();
  COPYCAT_CHECK_ARG(num_envs >= 1, "trpo.num_envs is ", num_envs, "; expected >= 1");
  COPYCAT_CHECK_ARG(threads >= 1, "trpo.threads is ", threads, "; expected >= 1");
  COPYCAT_CHECK_ARG(steps_per_iteration >= num_envs && steps_per_iteration % num_envs == 0,
                    "trpo.steps_per_iteration is ", steps_per_iteration,
                    "; expected a positive multiple of num_envs (", num_envs, ")");
  COPYCAT_CHECK_ARG(total_env_steps >= 1, "trpo.total_env_steps is ", total_env_steps, "; expected >= 1");
  COPYCAT_CHECK_ARG(gamma > 0 && gamma <= 1, "trpo.gamma is ", gamma, "; expected in (0, 1]");
  COPYCAT_CHECK_ARG(lambda >= 0 && lambda <= 1, "trpo.lambda is ", lambda, "; expected in [0, 1]");
  COPYCAT_CHECK_ARG(max_kl > 0, "trpo.max_kl is ", max_kl, "; expected > 0");
  COPYCAT_CHECK_ARG(cg_iterations >= 1, "trpo.cg_iterations is ", cg_iterations, "; expected >= 1");
  COPYCAT_CHECK_ARG(value_batch >= 1 && value_epochs >= 0, "trpo.value_batch/value_epochs out of range");
  COPYCAT_CHECK_ARG(checkpoint_every >= 1, "trpo.checkpoint_every is ", checkpoint_every, "; expected >= 1");
}

TrpoStepStats TrpoStep(GaussianPolicy& pi, const SurrogateBatch& batch, double max_kl, double damping,
                       int cg_iterations, int line_search_steps) {
  TrpoStepStats stats;
  auto params = pi.Params();
  nn::Vec flat_old;
  nn::FlattenValues(params, &flat_old);
  const nn::Mat mean_old = pi.Mean(*batch.obs);
  const nn::Mat log_std_old = pi.log_std();
  Eigen::VectorXd g;
  const double surr_old = Surrogate(pi, batch, &g);
  if (g.norm() < 1e-12) return stats;
  const Eigen::VectorXd step_dir = ConjugateGradient(
      [&](const Eigen::VectorXd& v) { return FisherVectorProduct(pi, *batch.obs, v, damping); }, g,
      cg_iterations);
  const double shs = 0.5 * step_dir.dot(FisherVectorProduct(pi, *batch.obs, step_dir, damping));
  if (!(shs > 0)) return stats;
  const Eigen::VectorXd full_step = step_dir / std::sqrt(shs / max_kl);
  stats.expected_improvement = g.dot(full_step);
  double frac = 1.0;
  for (int k = 0; k < line_search_steps; ++k, frac *= 0.5) {
    nn::SetValues(params, (flat_old.cast<double>() + frac * full_step).cast<nn::Scalar>());
    const double surr = Surrogate(pi, batch, nullptr);
    const double kl = MeanKl(pi, *batch.obs, mean_old, log_std_old);
    if (std::isfinite(surr) && kl <= max_kl && surr - surr_old > 0) {
      stats.accepted = true;
      stats.kl = kl;
      stats.improvement = surr - surr_old;
      stats.backtracks = k;
      return stats;
    }
  }
  nn::SetValues(params, flat_old);
  stats.backtracks = line_search_steps;
  return stats;
}

Trpo::Trpo(const TrpoOptions& options) : options_((options.Validate(), options)), rng_(options.seed) {
  vec_ = std::make_unique<sim::VecEnv>(options_.env, options_.num_envs, options_.threads, true);
  vec_->Reset(MixSeed(options_.seed, 1));
  const int obs_dim = vec_->obs_dim(sim::ObsMode::kFull), act_dim = vec_->action_dim();
  policy_ = std::make_unique<GaussianPolicy>(obs_dim, act_dim, options_.policy, rng_);
  value_ = std::make_unique<nn::Mlp>(nn::PlainSpecs(options_.value_hidden, 1, nn::LayerType::kTanh), obs_dim,
                                     rng_);
  nn::AdamOptions adam;
  adam.lr = options_.value_lr;
  adam.beta1 = 0.9;
  value_adam_ = std::make_unique<nn::Adam>(value_->Params("vf."), adam);
  episode_return_.assign(options_.num_envs, 0.0);
  episode_length_.assign(options_.num_envs, 0.0);
}

void Trpo::UpdateValue(const nn::Mat& obs, const std::vector<double>& returns) {
  const int n = static_cast<int>(obs.cols());
  std::vector<int> order(n);
  std::iota(order.begin(), order.end(), 0);
  const int b = std::min(options_.value_batch, n);
  nn::Mat xb(obs.rows(), b), yb(1, b), grad;
  for (int epoch = 0; epoch < options_.value_epochs; ++epoch) {
    for (int i = n - 1; i > 0; --i) std::swap(order[i], order[rng_.Below(static_cast<uint64_t>(i) + 1)]);
    for (int start = 0; start + b <= n; start += b) {
      for (int j = 0; j < b; ++j) {
        xb.col(j) = obs.col(order[start + j]);
        yb(0, j) = static_cast<nn::Scalar>(returns[order[start + j]]);
      }
      const nn::Mat& pred = value_->Forward(xb, nn::Mode::kTrain);
      nn::SquaredErrorLoss(pred, yb, &grad);
      value_->Backward(grad, false, true);
      value_adam_->Step();
    }
  }
}

IterationStats Trpo::Iterate() {
  const double start = Now();
  const int n_env = options_.num_envs, t_max = options_.steps_per_iteration / n_env;
  const int obs_dim = policy_->obs_dim(), act_dim = policy_->act_dim();
  const int total = n_env * t_max;
  nn::Mat obs_batch(obs_dim, total), act_batch(act_dim, total), logp_batch(1, total);
  Eigen::MatrixXd raw_obs(obs_dim, total);
  std::vector<double> rewards(total), values(total), next_values(total, 0.0);
  std::vector<char> terminal(total, 0), episode_end(total, 0);
  std::vector<std::pair<int, int>> truncated_final;  // (batch index, copy) needing V(final obs)
  Eigen::MatrixXd final_obs(obs_dim, total);
  nn::Mat nobs, eps(act_dim, n_env), logp;
  std::vector<double> actions(static_cast<size_t>(n_env) * act_dim);
  IterationStats stats;
  double return_sum = 0, length_sum = 0;

  for (int t = 0; t < t_max; ++t) {
    const double* cur = vec_->obs(sim::ObsMode::kFull).data();
    policy_->Normalize(cur, n_env, &nobs);
    const nn::Mat mu = policy_->Mean(nobs);
    const nn::Mat& v = value_->Forward(nobs, nn::Mode::kEval);
    nn::FillNormal(rng_, &eps);
    nn::Mat a = mu;
    a.array() += eps.array().colwise() * policy_->log_std().col(0).array().exp();
    nn::GaussianLogLikelihood(mu, policy_->log_std(), a, &logp);
    for (int i = 0; i < n_env; ++i) {
      const int k = t * n_env + i;
      obs_batch.col(k) = nobs.col(i);
      raw_obs.col(k) = Eigen::Map<const Eigen::VectorXd>(cur + static_cast<size_t>(i) * obs_dim, obs_dim);
      act_batch.col(k) = a.col(i);
      logp_batch(0, k) = logp(0, i);
      values[k] = v(0, i);
      for (int j = 0; j < act_dim; ++j) actions[static_cast<size_t>(i) * act_dim + j] = a(j, i);
    }
    vec_->Step(actions.data(), static_cast<int>(actions.size()));
    for (int i = 0; i < n_env; ++i) {
      const int k = t * n_env + i;
      const sim::StepResult& r = vec_->results()[i];
      rewards[k] = r.reward;
      episode_return_[i] += r.reward;
      episode_length_[i] += 1;
      if (r.done()) {
        episode_end[k] = 1;
        terminal[k] = r.terminated ? 1 : 0;
        if (!r.terminated) {
          final_obs.col(k) = Eigen::Map<const Eigen::VectorXd>(
              vec_->final_obs(sim::ObsMode::kFull).data() + static_cast<size_t>(i) * obs_dim, obs_dim);
          truncated_final.push_back({k, i});
        }
        ++stats.episodes;
        return_sum += episode_return_[i];
        length_sum += episode_length_[i];
        episode_return_[i] = 0;
        episode_length_[i] = 0;
      }
    }
  }
  // Bootstrap values: V(s_{t+1}) inside episodes, V(final obs) on truncation, V(current)
  // at the end of the segment.
  for (int t = 0; t + 1 < t_max; ++t) {
    for (int i = 0; i < n_env; ++i) next_values[t * n_env + i] = values[(t + 1) * n_env + i];
  }
  {
    policy_->Normalize(vec_->obs(sim::ObsMode::kFull).data(), n_env, &nobs);
    const nn::Mat& v = value_->Forward(nobs, nn::Mode::kEval);
    for (int i = 0; i < n_env; ++i) next_values[(t_max - 1) * n_env + i] = v(0, i);
  }
  for (const auto& [k, i] : truncated_final) {
    policy_->Normalize(final_obs.col(k).data(), 1, &nobs);
    next_values[k] = value_->Forward(nobs, nn::Mode::kEval)(0, 0);
  }
  // GAE per copy.
  Eigen::VectorXd adv(total);
  std::vector<double> returns(total);
  for (int i = 0; i < n_env; ++i) {
    std::vector<double> r(t_max), v(t_max), nv(t_max), a, ret;
    std::vector<char> term(t_max), end(t_max);
    for (int t = 0; t < t_max; ++t) {
      const int k = t * n_env + i;
      r[t] = rewards[k];
      v[t] = values[k];
      nv[t] = next_values[k];
      term[t] = terminal[k];
      end[t] = episode_end[k];
    }
    ComputeGae(r, v, nv, term, end, options_.gamma, options_.lambda, &a, &ret);
    for (int t = 0; t < t_max; ++t) {
      adv[t * n_env + i] = a[t];
      returns[t * n_env + i] = ret[t];
    }
  }
  const double adv_mean = adv.mean();
  const double adv_std = std::sqrt((adv.array() - adv_mean).square().mean());
  adv = (adv.array() - adv_mean) / (adv_std + 1e-8);

  SurrogateBatch batch{&obs_batch, &act_batch, &logp_batch, &adv};
  const TrpoStepStats step = TrpoStep(*policy_, batch, options_.max_kl, options_.cg_damping,
                                      options_.cg_iterations, options_.line_search_steps);
  // Value loss before fitting, for the progress line.
  {
    nn::Mat targets(1, total);
    for (int k = 0; k < total; ++k) targets(0, k) = static_cast<nn::Scalar>(returns[k]);
    stats.value_loss = nn::SquaredErrorLoss(value_->Forward(obs_batch, nn::Mode::kEval), targets);
  }
  UpdateValue(obs_batch, returns);
  policy_->obs_rms().Update(raw_obs);

  ++iteration_;
  env_steps_ += total;
  stats.iteration = iteration_;
  stats.env_steps = env_steps_;
  stats.mean_return =
      stats.episodes > 0 ? return_sum / stats.episodes : std::numeric_limits<double>::quiet_NaN();
  stats.mean_length = stats.episodes > 0 ? length_sum / stats.episodes : 0;
  stats.kl = step.kl;
  stats.step_accepted = step.accepted;
  stats.entropy = nn::GaussianEntropy(policy_->log_std());
  stats.steps_per_s = total / (Now() - start);
  return stats;
}

void Trpo::InitPolicyFrom(const std::string& expert_path) {
  auto expert = Expert::Load(expert_path);
  GaussianPolicy& src = expert->policy();
  COPYCAT_CHECK_ARG(src.obs_dim() == policy_->obs_dim() && src.act_dim() == policy_->act_dim(), "expert '",
                    expert_path, "' is ", src.obs_dim(), " -> ", src.act_dim(), "; this run needs ",
                    policy_->obs_dim(), " -> ", policy_->act_dim());
  nn::Vec flat;
  nn::FlattenValues(src.Params(), &flat);
  nn::SetValues(policy_->Params(), flat);
  policy_->obs_rms() = src.obs_rms();
}

void Trpo::SaveCheckpoint(const std::string& path) {
  nn::Checkpoint c;
  c.kind = "trpo/state";
  YAML::Node meta;
  meta["options"] = SaveOptions(options_);
  meta["iteration"] = iteration_;
  meta["env_steps"] = env_steps_;
  meta["rng"] = rng_.SaveState();
  SavePolicy(*policy_, &c, &meta);
  YAML::Node ep;
  for (int i = 0; i < options_.num_envs; ++i) {
    ep["return"].push_back(HexDouble(episode_return_[i]));
    ep["length"].push_back(HexDouble(episode_length_[i]));
  }
  meta["episodes"] = ep;
  meta["value_adam_steps"] = value_adam_->steps();
  c.metadata = EmitYaml(meta);
  c.AddAll(value_->Params("vf."));
  c.AddAll(value_adam_->State(""));
  const std::vector<std::string> states = vec_->SaveStates();
  for (size_t i = 0; i < states.size(); ++i) c.blobs.emplace_back("env" + std::to_string(i), states[i]);
  c.Save(path);
}

std::unique_ptr<Trpo> Trpo::Resume(const std::string& path) {
  const nn::Checkpoint c = nn::Checkpoint::Load(path);
  COPYCAT_CHECK_ARG(c.kind == "trpo/state", "checkpoint '", path, "' holds '", c.kind,
                    "', not a TRPO training state");
  const YAML::Node meta = YAML::Load(c.metadata);
  const TrpoOptions options = LoadOptions<TrpoOptions>(meta["options"], path + ": options");
  auto t = std::make_unique<Trpo>(options);
  t->iteration_ = meta["iteration"].as<int64_t>();
  t->env_steps_ = meta["env_steps"].as<int64_t>();
  COPYCAT_CHECK_ARG(t->rng_.RestoreState(meta["rng"].as<std::string>()), "checkpoint '", path,
                    "': bad rng state");
  t->policy_->LoadFrom(c, "pi.", meta["policy"]);
  for (int i = 0; i < options.num_envs; ++i) {
    t->episode_return_[i] = FromHex(meta["episodes"]["return"][i]);
    t->episode_length_[i] = FromHex(meta["episodes"]["length"][i]);
  }
  c.LoadInto(t->value_->Params("vf."));
  c.LoadInto(t->value_adam_->State(""));
  t->value_adam_->set_steps(meta["value_adam_steps"].as<int64_t>());
  std::vector<std::string> states;
  for (int i = 0; i < options.num_envs; ++i) states.push_back(c.Blob("env" + std::to_string(i)));
  t->vec_->RestoreStates(states);
  return t;
}

void SaveExpertCheckpoint(GaussianPolicy& policy, const std::string& robot, const YAML::Node& extra,
                          const std::string& path) {
  nn::Checkpoint c;
  c.kind = "expert/trpo";
  YAML::Node meta;
  meta["robot"] = robot;
  meta["obs_dim"] = policy.obs_dim();
  meta["act_dim"] = policy.act_dim();
  meta["policy_options"] = SaveOptions(policy.options());
  for (const auto& kv : extra) meta[kv.first.as<std::string>()] = kv.second;
  SavePolicy(policy, &c, &meta);
  c.metadata = EmitYaml(meta);
  c.Save(path);
}

void Trpo::SaveExpert(const std::string& path) {
  YAML::Node extra;
  extra["trained_with"] = SaveOptions(options_);
  extra["iteration"] = iteration_;
  extra["env_steps"] = env_steps_;
  SaveExpertCheckpoint(*policy_, options_.env.robot, extra, path);
}

std::unique_ptr<Expert> Expert::Load(const std::string& path) {
  const nn::Checkpoint c = nn::Checkpoint::Load(path);
  COPYCAT_CHECK_ARG(c.kind == "expert/trpo", "checkpoint '", path, "' holds '", c.kind,
                    "', not a TRPO expert");
  const YAML::Node meta = YAML::Load(c.metadata);
  auto e = std::make_unique<Expert>();
  e->robot_ = meta["robot"].as<std::string>();
  const PolicyNetOptions po =
      LoadOptions<PolicyNetOptions>(meta["policy_options"], path + ": policy_options");
  po.Validate();
  {  // the sizes in the metadata must fit the tensors in the file before anything is allocated
    int64_t least = 0, prev = meta["obs_dim"].as<int64_t>();
    for (int h : po.hidden) {
      least += prev * h;
      prev = h;
    }
    least += prev * meta["act_dim"].as<int64_t>();
    COPYCAT_CHECK_ARG(meta["obs_dim"].as<int64_t>() >= 1 && meta["act_dim"].as<int64_t>() >= 1 && least <= c.TotalValues(),
                      "checkpoint '", path, "': obs_dim, act_dim and policy_options.hidden need ", least,
                      " weights, but the file holds ", c.TotalValues(), " values");
  }
  e->policy_ =
      std::make_unique<GaussianPolicy>(meta["obs_dim"].as<int>(), meta["act_dim"].as<int>(), po, e->rng_);
  e->policy_->LoadFrom(c, "pi.", meta["policy"]);
  const std::string bytes = c.Serialize();
  char buf[20];
  std::snprintf(buf, sizeof(buf), "%016llx",
                static_cast<unsigned long long>(nn::Fnv1a(bytes.data(), bytes.size())));
  e->checksum_ = buf;
  return e;
}

std::string ShippedExpertPath(const std::string& robot) {
  sim::MakeTask(robot);  // an unknown robot is named as such, with the known ones
  return FindDataFile("experts/" + robot + "/expert.ckpt");
}

}  // namespace copycat::rl
