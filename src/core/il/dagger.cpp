#include "copycat/il/dagger.h"

#include <cmath>
#include <memory>

#include "copycat/common/check.h"
#include "copycat/common/paths.h"
#include "copycat/common/rng.h"
#include "copycat/sim/env.h"

namespace copycat::il {

void DaggerOptions::Validate() const {
  il::FcaOptions probe;
  ApplyMethod(learner, &probe);  // throws for an unknown method
  COPYCAT_CHECK_ARG(queries >= 0, "dagger.queries is ", queries, "; expected >= 0");
  COPYCAT_CHECK_ARG(rounds >= 1, "dagger.rounds is ", rounds, "; expected >= 1");
  COPYCAT_CHECK_ARG(initial_iterations >= 0, "dagger.initial_iterations is ", initial_iterations,
                    "; expected >= 0");
  COPYCAT_CHECK_ARG(round_iterations >= 1, "dagger.round_iterations is ", round_iterations,
                    "; expected >= 1");
  COPYCAT_CHECK_ARG(beta0 >= 0 && beta0 <= 1, "dagger.beta0 is ", beta0, "; expected in [0, 1]");
  COPYCAT_CHECK_ARG(beta_decay >= 0 && beta_decay <= 1, "dagger.beta_decay is ", beta_decay,
                    "; expected in [0, 1]");
}

double Beta(const DaggerOptions& o, int round) {
  COPYCAT_CHECK_ARG(round >= 1 && round <= o.rounds, "dagger: round ", round, " outside 1..", o.rounds);
  const int i = round - 1;
  switch (o.beta_schedule) {
    case BetaSchedule::kConstant:
      return o.beta0;
    case BetaSchedule::kLinear:
      return o.beta0 * (1.0 - static_cast<double>(i) / o.rounds);
    case BetaSchedule::kExponential:
      return o.beta0 * std::pow(o.beta_decay, i);
  }
  return o.beta0;
}

int64_t QueriesOfRound(const DaggerOptions& o, int round) {
  COPYCAT_CHECK_ARG(round >= 1 && round <= o.rounds, "dagger: round ", round, " outside 1..", o.rounds);
  return o.queries / o.rounds + (round <= o.queries % o.rounds ? 1 : 0);
}

data::DemoSet CollectLabelled(const sim::EnvOptions& options, Policy& policy, Labeller& expert, double beta,
                              int64_t queries, uint64_t seed, int64_t* expert_steps) {
  const PolicyInfo& info = policy.info();
  sim::Env env(options);
  COPYCAT_CHECK_ARG(env.obs_dim(info.obs_mode) == info.obs_dim && env.action_dim() == info.act_dim,
                    "dagger: the policy (", info.obs_dim, " obs, ", info.act_dim, " act) does not fit ",
                    options.robot);
  data::DemoSet set;
  set.env = options;
  set.seed = seed;
  const int np = info.obs_dim, nf = env.obs_dim(sim::ObsMode::kFull), nu = env.action_dim();
  const int limit = env.timing().max_episode_steps;
  HistoryWindow window(info.history, info.obs_dim);
  Rng rng(MixSeed(seed, 77));
  std::vector<double> obs(np), label(nu), act(nu);
  int64_t collected = 0, by_expert = 0;
  for (uint64_t e = 0; collected < queries; ++e) {
    env.Reset(MixSeed(seed, e));
    const int cap = static_cast<int>(std::min<int64_t>(limit, queries - collected));
    data::Episode ep;
    ep.positions.resize(np, cap);
    ep.full.resize(nf, cap);
    ep.actions.resize(nu, cap);
    ep.rewards.resize(cap);
    int t = 0;
    for (; t < cap; ++t) {
      env.Observe(info.obs_mode, obs.data());
      if (t == 0) {
        window.Reset(obs.data());
      } else {
        window.Push(obs.data());
      }
      ep.positions.col(t) = Eigen::Map<const Eigen::VectorXd>(obs.data(), np);
      env.Observe(sim::ObsMode::kFull, ep.full.col(t).data());
      expert.Label(ep.full.col(t).data(), label.data());
      for (int i = 0; i < nu; ++i) {
        COPYCAT_CHECK_ARG(std::isfinite(label[i]), "dagger: the expert labelled episode ", e, " step ", t,
                          " with a non-finite action[", i, "]");
      }
      ep.actions.col(t) = Eigen::Map<const Eigen::VectorXd>(label.data(), nu);
      ++collected;
      const bool expert_acts = beta >= 1 || (beta > 0 && rng.Uniform01() < beta);
      if (expert_acts) {
        act = label;
        ++by_expert;
      } else {
        const nn::Mat& a = policy.Act(window.window());
        for (int i = 0; i < nu; ++i) act[i] = a(i, 0);
      }
      const sim::StepResult r = env.Step(act);
      ep.rewards[t] = r.reward;
      if (r.done()) {
        ep.terminated = r.terminated;
        ++t;
        break;
      }
    }
    ep.positions.conservativeResize(np, t);
    ep.full.conservativeResize(nf, t);
    ep.actions.conservativeResize(nu, t);
    ep.rewards.conservativeResize(t);
    set.episodes.push_back(std::move(ep));
  }
  if (expert_steps != nullptr) *expert_steps = by_expert;
  return set;
}

void Aggregate(data::DemoSet* into, const data::DemoSet& more) {
  COPYCAT_CHECK_ARG(into->env.robot == more.env.robot, "dagger: cannot aggregate ", more.env.robot,
                    " data into a ", into->env.robot, " dataset");
  for (const auto& ep : more.episodes) into->episodes.push_back(ep);
}

std::vector<DaggerRound> RunDagger(
    const data::DemoSet& demos, Labeller& expert, const DaggerOptions& o, const std::string& dir,
    const std::function<void(const DaggerRound&, const data::DemoSet&)>& on_round) {
  o.Validate();
  COPYCAT_CHECK_ARG(!demos.episodes.empty(), "dagger: no offline demonstrations");
  MakeDirs(dir);
  const std::string robot = demos.env.robot;
  std::vector<DaggerRound> rounds;

  // Round 0: the learner on the offline demonstrations.
  TrainOptions t0 = ResolveTrainOptions(o.learner, "", robot, o.initial_iterations);
  t0.seed = o.seed;
  DaggerRound r0;
  r0.checkpoint = dir + "/round0.ckpt";
  Train(demos, t0, r0.checkpoint);
  r0.dataset_transitions = demos.transitions();
  rounds.push_back(r0);
  data::DemoSet aggregated = demos;
  if (on_round) on_round(r0, aggregated);
  std::unique_ptr<Policy> policy = Policy::Load(r0.checkpoint);

  sim::EnvOptions env = demos.env;
  env.clip_actions = true;
  int64_t total = 0;
  for (int i = 1; i <= o.rounds; ++i) {
    DaggerRound r;
    r.round = i;
    r.beta = Beta(o, i);
    r.queries = QueriesOfRound(o, i);
    if (r.queries > 0) {
      const data::DemoSet labelled = CollectLabelled(env, *policy, expert, r.beta, r.queries,
                                                     MixSeed(o.seed, 1000 + i), &r.expert_steps);
      Aggregate(&aggregated, labelled);
    }
    total += r.queries;
    r.total_queries = total;
    r.dataset_transitions = aggregated.transitions();
    TrainOptions t = ResolveTrainOptions(o.learner, "", robot, o.round_iterations);
    t.seed = MixSeed(o.seed, i);
    t.keep_from = t.iterations + 1;  // only the round's final checkpoint
    t.test_fraction = 0;             // every query is paid for: train on all of them
    r.checkpoint = StrCat(dir, "/round", i, ".ckpt");
    Train(aggregated, t, r.checkpoint, nullptr, policy.get());
    rounds.push_back(r);
    if (on_round) on_round(r, aggregated);
  }
  policy->Save(dir + "/policy.ckpt");
  return rounds;
}

}  // namespace copycat::il
