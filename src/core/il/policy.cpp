#include "copycat/il/policy.h"

#include <memory>
#include <string>
#include <vector>

#include "copycat/common/check.h"
#include "copycat/common/yaml_text.h"

namespace copycat::il {

void PolicyInfo::Validate() const {
  COPYCAT_CHECK_ARG(history >= 1, "policy.history is ", history, "; expected >= 1");
  COPYCAT_CHECK_ARG(obs_dim >= 1, "policy.obs_dim is ", obs_dim, "; expected >= 1");
  COPYCAT_CHECK_ARG(act_dim >= 1, "policy.act_dim is ", act_dim, "; expected >= 1");
}

void HistoryWindow::Reset(const double* first_obs) {
  for (int h = 0; h < history_; ++h) {
    for (int i = 0; i < obs_dim_; ++i) window_(h * obs_dim_ + i, 0) = static_cast<nn::Scalar>(first_obs[i]);
  }
}

void HistoryWindow::Push(const double* obs) {
  const int keep = (history_ - 1) * obs_dim_;
  for (int i = 0; i < keep; ++i) window_(i, 0) = window_(i + obs_dim_, 0);
  for (int i = 0; i < obs_dim_; ++i) window_(keep + i, 0) = static_cast<nn::Scalar>(obs[i]);
}

void Normalizer::Apply(const nn::Mat& x, nn::Mat* out) const {
  nn::EnsureShape(*out, x.rows(), x.cols());
  *out = x.colwise() - mean.col(0);
  out->array().colwise() /= std.col(0).array();
}

Policy::Policy(const PolicyInfo& info, const FcaOptions& options, uint64_t seed)
    : info_((info.Validate(), info)), model_(info.input_dim(), info.act_dim, options, seed, info.history) {
  normalizer_.mean.setZero(info.input_dim(), 1);
  normalizer_.std.setOnes(info.input_dim(), 1);
}

const nn::Mat& Policy::Act(const nn::Mat& window) {
  COPYCAT_CHECK_ARG(window.rows() == info_.input_dim(), "policy (", info_.method,
                    "): observation window has ", window.rows(), " values; expected ", info_.input_dim(),
                    " (", info_.history, " x ", info_.obs_dim, ")");
  normalizer_.Apply(window, &scratch_);
  return model_.Act(scratch_);
}

void Policy::Save(const std::string& path, const std::string& extra_metadata) {
  ToCheckpoint(extra_metadata).Save(path);
}

nn::Checkpoint Policy::ToCheckpoint(const std::string& extra_metadata) {
  nn::Checkpoint c;
  c.kind = "policy/" + info_.method;
  YAML::Node meta;
  meta["policy"] = SaveOptions(info_);
  meta["model"] = SaveOptions(model_.options());
  if (!extra_metadata.empty()) meta["extra"] = YAML::Load(extra_metadata);
  c.metadata = EmitYaml(meta);
  model_.SaveTensors(&c);
  c.Add("norm.mean", normalizer_.mean);
  c.Add("norm.std", normalizer_.std);
  return c;
}

std::unique_ptr<Policy> Policy::FromCheckpoint(const nn::Checkpoint& c) {
  COPYCAT_CHECK_ARG(c.kind.rfind("policy/", 0) == 0, "checkpoint '", c.source, "' holds '", c.kind,
                    "', not an imitation policy");
  YAML::Node meta;
  try {
    meta = YAML::Load(c.metadata);
  } catch (const YAML::Exception& e) {
    throw InvalidArgument(StrCat("checkpoint '", c.source, "': metadata is not valid YAML: ", e.what()));
  }
  const PolicyInfo info = LoadOptions<PolicyInfo>(meta["policy"], c.source + ": policy");
  const FcaOptions options = LoadOptions<FcaOptions>(meta["model"], c.source + ": model");
  options.Validate();
  // The sizes in the metadata must fit the tensors in the file before a model of those sizes
  // is allocated (a crafted `width: 12000` would otherwise take gigabytes first).
  const int64_t w = options.width,
                per_layer = options.encoder == EncoderType::kGru ? 3 : options.encoder_depth - 1;
  const int64_t least = per_layer * w * w + 2 * w * options.embedding;
  COPYCAT_CHECK_ARG(least <= c.TotalValues(), "checkpoint '", c.source, "': model.width ", options.width,
                    " and embedding ", options.embedding, " need at least ", least,
                    " parameter values, but the file holds ", c.TotalValues());
  COPYCAT_CHECK_ARG(static_cast<int64_t>(info.input_dim()) * w <= c.TotalValues(), "checkpoint '", c.source,
                    "': policy.obs_dim ", info.obs_dim, " x history ", info.history,
                    " does not fit the file's tensors");
  auto policy = std::make_unique<Policy>(info, options, 0);
  policy->model_.LoadTensors(c);
  policy->normalizer_.mean = c.Get("norm.mean", info.input_dim(), 1);
  policy->normalizer_.std = c.Get("norm.std", info.input_dim(), 1);
  COPYCAT_CHECK_ARG((policy->normalizer_.std.array() > 0).all(), "checkpoint '", c.source,
                    "': normaliser std has a non-positive entry");
  return policy;
}

PolicyRunner::PolicyRunner(Policy& policy)
    : policy_(&policy), window_(policy.info().history, policy.info().obs_dim) {}

void PolicyRunner::Observe(const double* obs, bool episode_start) {
  if (episode_start || !started_) {
    window_.Reset(obs);
    started_ = true;
  } else {
    window_.Push(obs);
  }
}

const nn::Mat& PolicyRunner::Act() { return policy_->Act(window_.window()); }

void PolicyRunner::Switch(Policy& policy) {
  const PolicyInfo& a = policy_->info();
  const PolicyInfo& b = policy.info();
  if (a.history != b.history || a.obs_dim != b.obs_dim) {
    window_ = HistoryWindow(b.history, b.obs_dim);
    started_ = false;
  }
  policy_ = &policy;
}

std::unique_ptr<Policy> Policy::Load(const std::string& path) {
  return FromCheckpoint(nn::Checkpoint::Load(path));
}

namespace {

// An imitation policy on its observation window; owns the policy it loaded, or uses one
// held elsewhere.
class HistoryActor : public sim::Actor {
 public:
  explicit HistoryActor(const std::string& path) : own_(Policy::Load(path)), policy_(own_.get()) {}
  explicit HistoryActor(Policy& policy) : policy_(&policy) {}
  void BeginEpisode(const sim::Env& env) override {
    const PolicyInfo& info = policy_->info();
    COPYCAT_CHECK_ARG(env.obs_dim(info.obs_mode) == info.obs_dim, "policy expects ", info.obs_dim,
                      " observation values; ", env.spec().name, " gives ", env.obs_dim(info.obs_mode));
    obs_.resize(info.obs_dim);
    if (!runner_) runner_ = std::make_unique<PolicyRunner>(*policy_);
    env.Observe(info.obs_mode, obs_.data());
    runner_->Observe(obs_.data(), /*episode_start=*/true);
    first_ = true;
  }
  void Act(const sim::Env& env, double* action) override {
    if (!first_) {
      env.Observe(policy_->info().obs_mode, obs_.data());
      runner_->Observe(obs_.data(), false);
    }
    first_ = false;
    const nn::Mat& a = runner_->Act();
    for (Eigen::Index i = 0; i < a.rows(); ++i) action[i] = a(i, 0);
  }

 private:
  std::unique_ptr<Policy> own_;
  Policy* policy_;
  std::unique_ptr<PolicyRunner> runner_;
  std::vector<double> obs_;
  bool first_ = true;
};

}  // namespace

void SetRobotFileNames(const sim::RobotFile& robot, PolicyInfo* info) {
  info->joints = robot.observe;
  for (const auto& j : robot.observe_velocities) info->joints.push_back(j + "/velocity");
  info->commands.clear();
  for (const auto& c : robot.command) info->commands.push_back(c.actuator);
}

std::string RobotFileMismatch(const PolicyInfo& p, const sim::RobotFile& robot) {
  PolicyInfo want;
  SetRobotFileNames(robot, &want);
  if (p.robot != robot.name) return StrCat("it was trained for robot '", p.robot, "', not '", robot.name, "'");
  if (p.obs_dim != static_cast<int>(want.joints.size()) || p.act_dim != static_cast<int>(want.commands.size())) {
    return StrCat("it sees ", p.obs_dim, " values and sends ", p.act_dim, " commands; the robot file observes ",
                  want.joints.size(), " and commands ", want.commands.size());
  }
  // Policies from before the names were kept are checked by robot and sizes only.
  for (size_t i = 0; i < p.joints.size() && i < want.joints.size(); ++i) {
    if (p.joints[i] != want.joints[i]) {
      return StrCat("its observed joint ", i, " is '", p.joints[i], "', the robot file's is '", want.joints[i],
                    "' (it observes ", Join(p.joints), "; the robot file: ", Join(want.joints), ")");
    }
  }
  for (size_t i = 0; i < p.commands.size() && i < want.commands.size(); ++i) {
    if (p.commands[i] != want.commands[i]) {
      return StrCat("its command ", i, " is actuator '", p.commands[i], "', the robot file's is '",
                    want.commands[i], "' (it commands ", Join(p.commands), "; the robot file: ",
                    Join(want.commands), ")");
    }
  }
  return "";
}

std::unique_ptr<sim::Actor> MakePolicyActor(Policy& policy) { return std::make_unique<HistoryActor>(policy); }
std::unique_ptr<sim::Actor> MakePolicyActor(const std::string& path) { return std::make_unique<HistoryActor>(path); }

}  // namespace copycat::il
