#include "copycat/il/dagger.h"

#include <cerrno>
#include <cmath>
#include <cstring>
#include <fstream>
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

namespace {

Eigen::VectorXd LabelOf(Labeller& expert, const Eigen::VectorXd& full, int nu) {
  Eigen::VectorXd a(nu);
  expert.Act(full.data(), a.data());
  for (int i = 0; i < nu; ++i) {
    COPYCAT_CHECK_ARG(std::isfinite(a[i]), "dagger: the expert labelled a state with a non-finite action[", i,
                      "]");
  }
  return a;
}

// The labelled sample of step k: a short episode of the window's steps (edge-padded at the
// episode start, as the policy sees it), actions = what was executed before, the label last.
data::Episode Sample(const std::vector<VisitedStep>& steps, size_t k, int history) {
  const int len = data::SampleLength(history);
  data::Episode ep;
  const VisitedStep& v = steps[k];
  ep.positions.resize(v.positions.size(), len);
  ep.full.resize(v.full.size(), len);
  ep.actions.resize(v.label.size(), len);
  ep.rewards.setZero(len);
  for (int j = 0; j < len; ++j) {
    const int back = len - 1 - j;                                     // steps before k
    const size_t src = k - static_cast<size_t>(std::min(back, v.t));  // clamp at the episode start
    ep.positions.col(j) = steps[src].positions;
    ep.full.col(j) = steps[src].full;
    ep.actions.col(j) = j + 1 == len ? v.label : steps[src].executed;
  }
  return ep;
}

}  // namespace

data::DemoSet CollectLabelled(const sim::EnvOptions& options, Policy& policy, Labeller& expert, double beta,
                              int64_t queries, uint64_t seed, int64_t* expert_steps) {
  const PolicyInfo& info = policy.info();
  sim::Env env(options);
  COPYCAT_CHECK_ARG(env.obs_dim(info.obs_mode) == info.obs_dim && env.action_dim() == info.act_dim,
                    "dagger: the policy (", info.obs_dim, " obs, ", info.act_dim, " act) does not fit ",
                    options.robot);
  const int np = info.obs_dim, nf = env.obs_dim(sim::ObsMode::kFull), nu = env.action_dim();
  PolicyRunner runner(policy);
  Rng rng(MixSeed(seed, 77));
  auto label_of = [&](const Eigen::VectorXd& full) { return LabelOf(expert, full, nu); };

  // Whole episodes of the mixture until there are at least `queries` visited states. A step
  // the expert acts on is a query (labelled on the spot) while the budget lasts.
  std::vector<VisitedStep> steps;
  int64_t used = 0, by_expert = 0;
  std::vector<double> obs(np), act(nu);
  for (int e = 0; static_cast<int64_t>(steps.size()) < queries; ++e) {
    env.Reset(MixSeed(seed, static_cast<uint64_t>(e)));
    for (int t = 0;; ++t) {
      VisitedStep v;
      v.episode = e;
      v.t = t;
      env.Observe(info.obs_mode, obs.data());
      v.positions = Eigen::Map<const Eigen::VectorXd>(obs.data(), np);
      v.full.resize(nf);
      env.Observe(sim::ObsMode::kFull, v.full.data());
      runner.Observe(obs.data(), t == 0);
      const bool expert_acts = used < queries && (beta >= 1 || (beta > 0 && rng.Uniform01() < beta));
      if (expert_acts) {
        v.label = label_of(v.full);
        ++used;
        ++by_expert;
        v.executed = v.label;
      } else {
        const nn::Mat& a = runner.Act();
        v.executed.resize(nu);
        for (int i = 0; i < nu; ++i) v.executed[i] = a(i, 0);
      }
      for (int i = 0; i < nu; ++i) act[i] = v.executed[i];
      steps.push_back(std::move(v));
      if (env.Step(act).done()) break;
    }
  }
  data::DemoSet set = LabelVisited(&steps, queries, expert, info.history, options, seed);
  if (expert_steps != nullptr) *expert_steps = by_expert;
  return set;
}

data::DemoSet LabelVisited(std::vector<VisitedStep>* steps_in, int64_t queries, Labeller& expert, int history,
                           const sim::EnvOptions& env, uint64_t seed) {
  std::vector<VisitedStep>& steps = *steps_in;
  COPYCAT_CHECK_ARG(static_cast<int64_t>(steps.size()) >= queries, "dagger: ", steps.size(),
                    " visited states cannot give ", queries, " queries");
  Rng rng(MixSeed(seed, 78));
  int64_t used = 0;
  std::vector<size_t> free;
  for (size_t k = 0; k < steps.size(); ++k) {
    if (steps[k].label.size() > 0) {
      ++used;
    } else {
      free.push_back(k);
    }
  }
  COPYCAT_CHECK_ARG(used <= queries, "dagger: ", used, " states are labelled already, over the budget of ",
                    queries);
  for (size_t n = 0; used < queries; ++n, ++used) {
    const size_t j = n + rng.Below(free.size() - n);
    std::swap(free[n], free[j]);
    VisitedStep& v = steps[free[n]];
    v.label = LabelOf(expert, v.full, static_cast<int>(v.executed.size()));
  }
  data::DemoSet set;
  set.env = env;
  set.seed = seed;
  for (size_t k = 0; k < steps.size(); ++k) {
    if (steps[k].label.size() > 0) set.episodes.push_back(Sample(steps, k, history));
  }
  return set;
}

int64_t CountWindows(const data::DemoSet& set, int history) {
  int64_t n = 0;
  for (const auto& ep : set.episodes) n += std::max(0, ep.length() - std::max(history - 1, 1));
  return n;
}

void Aggregate(data::DemoSet* into, const data::DemoSet& more) {
  COPYCAT_CHECK_ARG(into->env.robot == more.env.robot, "dagger: cannot aggregate ", more.env.robot,
                    " data into a ", into->env.robot, " dataset");
  for (const auto& ep : more.episodes) into->episodes.push_back(ep);
}

void RetrainRound(const DaggerOptions& o, const data::DemoSet& aggregated, int round, Policy* policy,
                  const std::string& checkpoint) {
  TrainOptions t = ResolveTrainOptions(policy->info().method, "", aggregated.env.robot, o.round_iterations);
  t.seed = MixSeed(o.seed, static_cast<uint64_t>(round));
  t.keep_from = t.iterations + 1;  // only the round's final checkpoint
  t.test_fraction = 0;
  Train(aggregated, t, checkpoint, nullptr, policy);
}

TrainOptions InitialTrainOptions(const DaggerOptions& o, const std::string& robot) {
  TrainOptions t = ResolveTrainOptions(o.learner, "", robot, o.initial_iterations);
  t.seed = o.seed;
  t.normalization = o.learner_normalization;
  return t;
}

data::DemoSet InitialAggregate(const data::DemoSet& demos, const TrainOptions& initial) {
  if (initial.split == data::DataSplit::kTrajectory) return demos;
  data::Windows train, test;
  MakeTrainTestWindows(demos, initial, &train, &test);
  return data::WindowSamples(demos, train, initial.history);
}

std::string DaggerCurvePath(const std::string& dir) { return dir + "/curve.csv"; }

namespace {
// Appends the curve of the round whose checkpoint is `checkpoint` to the run's curve, each line
// led by the round (the header from the round-0 curve, with "round" in front).
void AppendRoundCurve(const std::string& dir, int round, const std::string& checkpoint) {
  const std::string path = DaggerCurvePath(dir);
  std::ifstream in(TrainCurvePath(checkpoint));
  COPYCAT_CHECK_ARG(in.good(), "dagger: round ", round, " wrote no curve '", TrainCurvePath(checkpoint), "'");
  std::string line, text;
  std::getline(in, line);
  if (round == 0) text = "round," + line + "\n";
  while (std::getline(in, line)) {
    if (!line.empty()) text += std::to_string(round) + "," + line + "\n";
  }
  std::ofstream out(path, round == 0 ? std::ios::trunc : std::ios::app);
  out << text;
  COPYCAT_CHECK_ARG(out.good(), "dagger: cannot write the curve '", path, "' (", std::strerror(errno), ")");
}
}  // namespace

std::vector<DaggerRound> RunDagger(const data::DemoSet& demos, Labeller& expert, const DaggerOptions& o,
                                   const std::string& dir, const RoundFn& on_round) {
  COPYCAT_CHECK_ARG(!demos.episodes.empty(), "dagger: no offline demonstrations");
  return RunDagger(demos, InitialTrainOptions(o, demos.env.robot), expert, o, dir, on_round);
}

std::vector<DaggerRound> RunDagger(const data::DemoSet& demos, const TrainOptions& t0, Labeller& expert,
                                   const DaggerOptions& o, const std::string& dir, const RoundFn& on_round) {
  o.Validate();
  COPYCAT_CHECK_ARG(!demos.episodes.empty(), "dagger: no offline demonstrations");
  COPYCAT_CHECK_ARG(t0.method == o.learner, "dagger: round 0 trains method '", t0.method,
                    "', the learner is '", o.learner, "'");
  MakeDirs(dir);
  std::vector<DaggerRound> rounds;

  // Round 0: the learner on the offline demonstrations (the bulk of the training: continued
  // from its state if an interrupted run left one; the rounds after it are redone).
  DaggerRound r0;
  r0.checkpoint = dir + "/round0.ckpt";
  TrainOrResume(demos, t0, r0.checkpoint);
  AppendRoundCurve(dir, 0, r0.checkpoint);
  data::DemoSet aggregated = InitialAggregate(demos, t0);
  r0.dataset_transitions = aggregated.transitions();
  r0.dataset_windows = CountWindows(aggregated, t0.history);
  rounds.push_back(r0);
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
    r.dataset_windows = CountWindows(aggregated, t0.history);
    r.checkpoint = StrCat(dir, "/round", i, ".ckpt");
    RetrainRound(o, aggregated, i, policy.get(), r.checkpoint);
    AppendRoundCurve(dir, i, r.checkpoint);
    rounds.push_back(r);
    if (on_round) on_round(r, aggregated);
  }
  policy->Save(dir + "/policy.ckpt");
  return rounds;
}

}  // namespace copycat::il
