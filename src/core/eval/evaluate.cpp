#include "copycat/eval/evaluate.h"

#include <algorithm>
#include <cmath>
#include <filesystem>

#include "copycat/common/check.h"
#include "copycat/common/table.h"
#include "copycat/eval/predictability.h"
#include "copycat/il/policy.h"
#include "copycat/il/trainer.h"
#include "copycat/rl/trpo.h"

namespace copycat::eval {
namespace {

class ExpertActor : public sim::Actor {
 public:
  explicit ExpertActor(const std::string& path) : expert_(rl::Expert::Load(path)) {}
  void BeginEpisode(const sim::Env& env) override { obs_.resize(env.obs_dim(sim::ObsMode::kFull)); }
  void Act(const sim::Env& env, double* action) override {
    env.Observe(sim::ObsMode::kFull, obs_.data());
    expert_->Act(obs_.data(), action);
  }

 private:
  std::unique_ptr<rl::Expert> expert_;
  std::vector<double> obs_;
};

// Acts with a policy owned elsewhere.
class PolicyRefActor : public sim::Actor {
 public:
  explicit PolicyRefActor(rl::GaussianPolicy& pi) : pi_(pi) {}
  void BeginEpisode(const sim::Env& env) override { obs_.resize(env.obs_dim(sim::ObsMode::kFull)); }
  void Act(const sim::Env& env, double* action) override {
    env.Observe(sim::ObsMode::kFull, obs_.data());
    pi_.ActDeterministic(obs_.data(), action);
  }

 private:
  rl::GaussianPolicy& pi_;
  std::vector<double> obs_;
};

// Appends the recorded actions of every episode of `ev`.
void AppendActions(const Evaluation& ev, std::vector<Eigen::MatrixXd>* actions) {
  for (const auto& e : ev.episodes) {
    COPYCAT_CHECK_ARG(e.actions.cols() == e.length,
                      "action predictability: the evaluation did not record actions");
    actions->push_back(e.actions);
  }
}

}  // namespace

sim::ReturnStats EvaluatePolicy(rl::GaussianPolicy& policy, const std::string& robot, sim::Protocol protocol,
                           int episodes, uint64_t seed) {
  sim::EnvOptions env;
  env.robot = robot;
  env.protocol = protocol;
  env.clip_actions = true;
  return EvaluatePolicy(policy, env, episodes, seed);
}

sim::ReturnStats EvaluatePolicy(rl::GaussianPolicy& policy, const sim::EnvOptions& env, int episodes,
                                uint64_t seed) {
  return sim::Summarize(
      sim::RunEpisodes(env, episodes, seed, 1, [&] { return std::make_unique<PolicyRefActor>(policy); }));
}

sim::EnvOptions SelectionEnv(const sim::EnvOptions& trained) {
  sim::EnvOptions env;
  env.robot = trained.robot;
  env.robot_file = trained.robot_file;
  env.protocol = sim::Protocol::kPaper;
  env.clip_actions = true;
  return env;
}

double SelectionReturn(rl::GaussianPolicy& policy, const sim::EnvOptions& trained) {
  return EvaluatePolicy(policy, SelectionEnv(trained), 5, 999).mean;
}

double FinalSelectionReturn(rl::GaussianPolicy& policy, const sim::EnvOptions& trained) {
  return EvaluatePolicy(policy, SelectionEnv(trained), 20, 998).mean;
}

std::unique_ptr<sim::Actor> MakeActor(const std::string& path) {
  const nn::Checkpoint c = nn::Checkpoint::Load(path);
  if (c.kind == "expert/trpo") return std::make_unique<ExpertActor>(path);
  if (c.kind.rfind("policy/", 0) == 0) return il::MakePolicyActor(path);
  throw InvalidArgument(StrCat("checkpoint '", path, "' holds '", c.kind,
                               "'; expected an expert (expert/trpo) or an imitation policy (policy/*)"));
}

std::string CheckpointRobot(const std::string& path, std::string* kind) {
  const nn::Checkpoint c = nn::Checkpoint::Load(path);
  if (kind != nullptr) *kind = c.kind;
  if (c.kind == "expert/trpo") return rl::Expert::Load(path)->robot();
  COPYCAT_CHECK_ARG(c.kind.rfind("policy/", 0) == 0, "checkpoint '", path, "' holds '", c.kind,
                    "'; expected an expert (expert/trpo) or an imitation policy (policy/*)");
  return il::Policy::FromCheckpoint(c)->info().robot;
}

Evaluation EvaluateCheckpoint(const std::string& path, sim::Protocol protocol, int episodes, uint64_t seed,
                              int threads, bool record_actions, Progress* progress) {
  COPYCAT_CHECK_ARG(episodes >= 1, "evaluate: episodes is ", episodes, "; expected >= 1");
  Evaluation ev;
  ev.robot = CheckpointRobot(path, &ev.kind);
  sim::EnvOptions env;
  env.robot = ev.robot;
  env.protocol = protocol;
  env.clip_actions = true;
  ev.episodes = sim::RunEpisodes(
      env, episodes, seed, threads, [&] { return MakeActor(path); }, record_actions, progress);
  ev.stats = sim::Summarize(ev.episodes);
  return ev;
}

double ActionPredictability(const Evaluation& ev, int epochs, uint64_t seed) {
  if (ev.episodes.size() < 2) return std::nan("");
  std::vector<Eigen::MatrixXd> actions;
  AppendActions(ev, &actions);
  PredictabilityOptions po;
  po.epochs = epochs;
  po.seed = seed;
  return ActionPredictabilityMse(actions, po);
}

double EqualSamplePredictability(const std::vector<const Evaluation*>& evaluations,
                                 const std::string& pad_with, uint64_t pad_seed, int epochs, uint64_t seed,
                                 const EqualSampleBudget& budget, int* episodes_used) {
  std::vector<Eigen::MatrixXd> actions;
  for (const Evaluation* ev : evaluations) AppendActions(*ev, &actions);
  PredictabilityOptions po;
  po.epochs = epochs;
  po.seed = seed;
  int train_missing = 0, test_missing = 0;
  EqualSampleShortfall(actions, po, budget, &train_missing, &test_missing);
  for (uint64_t round = 0; (train_missing > 0 || test_missing > 0) && actions.size() < 2000; ++round) {
    const Evaluation more =
        EvaluateCheckpoint(pad_with, sim::Protocol::kPaper, 20, MixSeed(pad_seed, round), 1, true);
    AppendActions(more, &actions);
    EqualSampleShortfall(actions, po, budget, &train_missing, &test_missing);
  }
  if (episodes_used != nullptr) *episodes_used = static_cast<int>(actions.size());
  return ActionPredictabilityEqualSample(actions, po, budget);
}

double EqualSamplePredictability(const AveragedEvaluation& averaged, uint64_t eval_seed, int epochs,
                                 uint64_t seed, int* episodes_used) {
  std::vector<const Evaluation*> evaluations;
  for (const auto& e : averaged.per_checkpoint) evaluations.push_back(&e);
  return EqualSamplePredictability(evaluations, averaged.paths.back(), MixSeed(eval_seed, 77), epochs, seed,
                                   {}, episodes_used);
}

double EqualSamplePredictability(const Evaluation& evaluation, const std::string& path, uint64_t eval_seed,
                                 int epochs, uint64_t seed) {
  return EqualSamplePredictability({&evaluation}, path, MixSeed(eval_seed, 77), epochs, seed);
}

AveragedEvaluation EvaluateAveraged(const std::vector<std::string>& paths, sim::Protocol protocol,
                                    int episodes, uint64_t seed, int threads, bool record_actions,
                                    Progress* progress) {
  COPYCAT_CHECK_ARG(!paths.empty(), "evaluate: no checkpoint to average");
  AveragedEvaluation out;
  out.paths = paths;
  double sum = 0, sum_sq = 0;
  for (const auto& p : paths) {
    out.per_checkpoint.push_back(
        EvaluateCheckpoint(p, protocol, episodes, seed, threads, record_actions, progress));
    const double m = out.per_checkpoint.back().stats.mean;
    sum += m;
    sum_sq += m * m;
  }
  const double n = static_cast<double>(paths.size());
  out.mean_return = sum / n;
  out.std_over_checkpoints = std::sqrt(std::max(0.0, sum_sq / n - out.mean_return * out.mean_return));
  return out;
}

std::vector<std::string> KeptCheckpoints(const std::string& final_path) {
  COPYCAT_CHECK_ARG(std::filesystem::exists(final_path), "checkpoint '", final_path, "' does not exist");
  // Only the run that wrote `final_path`: a sibling left by an earlier run on the same name
  // has another run id (checkpoints without one, from older builds, are all taken).
  const std::string run = il::CheckpointRunId(final_path);
  std::vector<std::string> out;
  for (const auto& p : il::NumberedCheckpoints(final_path)) {
    if (run.empty() || il::CheckpointRunId(p) == run) out.push_back(p);
  }
  out.push_back(final_path);
  return out;
}

std::string TraceCsv(const Evaluation& ev) {
  COPYCAT_CHECK_ARG(!ev.episodes.empty() && ev.episodes[0].observations.cols() == ev.episodes[0].length,
                    "trace: the evaluation recorded no steps (run it with record_actions)");
  const Eigen::Index obs_dim = ev.episodes[0].observations.rows(), act_dim = ev.episodes[0].actions.rows();
  std::string out = "episode,step";
  for (Eigen::Index i = 0; i < obs_dim; ++i) out += Format(",obs_%lld", static_cast<long long>(i));
  for (Eigen::Index i = 0; i < act_dim; ++i) out += Format(",act_%lld", static_cast<long long>(i));
  out += ",reward,done\n";
  for (size_t e = 0; e < ev.episodes.size(); ++e) {
    const sim::EpisodeResult& r = ev.episodes[e];
    for (int t = 0; t < r.length; ++t) {
      out += Format("%zu,%d", e, t);
      for (Eigen::Index i = 0; i < obs_dim; ++i) out += Format(",%.9g", r.observations(i, t));
      for (Eigen::Index i = 0; i < act_dim; ++i) out += Format(",%.9g", r.actions(i, t));
      out += Format(",%.9g,%d\n", r.rewards(t), t + 1 == r.length ? 1 : 0);
    }
  }
  return out;
}

}  // namespace copycat::eval
