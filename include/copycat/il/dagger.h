// DAgger (Ross et al. 2011) on the partially observed robot: the learner is any offline
// method of the trainer (histories included) acting on positions; the expert labels the
// full state. Round 0 trains on the offline demonstrations (InitialAggregate: what of them the
// later rounds keep); each later round rolls out the
// beta-mixture of expert and learner (per step: the expert acts with probability beta_i),
// labels every visited state with the expert's action (one query each), aggregates with all
// earlier data, and retrains the same policy further (warm start). The query budget is
// exact: the queries are split over the rounds and a round's last episode stops at its share.
#pragma once

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "copycat/data/demonstrations.h"
#include "copycat/il/trainer.h"

namespace copycat::il {

enum class BetaSchedule { kConstant, kLinear, kExponential };

}  // namespace copycat::il

namespace copycat {
template <>
struct EnumNames<il::BetaSchedule> {
  static constexpr std::pair<il::BetaSchedule, const char*> kValues[] = {
      {il::BetaSchedule::kConstant, "constant"},
      {il::BetaSchedule::kLinear, "linear"},
      {il::BetaSchedule::kExponential, "exponential"}};
};
}  // namespace copycat

namespace copycat::il {

struct DaggerOptions {
  std::string learner = "bc_oh";    // any offline method (config/methods/<learner>.yaml)
  int64_t queries = 1000;           // expert-labelled states, exactly
  int rounds = 5;                   // rounds after the offline round 0
  int64_t initial_iterations = 0;   // round 0 (0: the learner config's)
  int64_t round_iterations = 5000;  // each later round (warm start)
  BetaSchedule beta_schedule = BetaSchedule::kExponential;
  double beta0 = 1.0;       // beta of round 1 (Ross et al.: 1, i.e. the first round is expert-driven)
  double beta_decay = 0.5;  // exponential: beta_i = beta0 decay^(i-1); linear: beta0 (1 - (i-1)/rounds)
  // The learner's input normalisation, fitted in round 0 and kept by the warm-started rounds
  // after it: the experiment sets its demonstration source's (the `paper` source: one scalar,
  // as its offline cells).
  data::InputNorm learner_normalization = data::InputNorm::kPerDimension;
  uint64_t seed = 0;

  template <typename Self, typename V>
  static void Fields(Self& self, V& v) {
    v("learner", self.learner);
    v("queries", self.queries);
    v("rounds", self.rounds);
    v("initial_iterations", self.initial_iterations);
    v("round_iterations", self.round_iterations);
    v("beta_schedule", self.beta_schedule);
    v("beta0", self.beta0);
    v("beta_decay", self.beta_decay);
    v("learner_normalization", self.learner_normalization);
    v("seed", self.seed);
  }
  void Validate() const;
};

// beta of round i (1-based) of `rounds`.
double Beta(const DaggerOptions& o, int round);
// Queries of round i (1-based): the budget split evenly, the remainder to the first rounds.
int64_t QueriesOfRound(const DaggerOptions& o, int round);

// The expert that labels states: anything that maps a full state to an action
// (rl::Expert is one).
using Labeller = data::FullStatePolicy;

struct DaggerRound {
  int round = 0;
  double beta = 0;
  int64_t queries = 0;        // labelled this round
  int64_t total_queries = 0;  // so far
  int64_t dataset_transitions = 0;
  int64_t dataset_windows = 0;  // training samples (the offline windows + one per query)
  int64_t expert_steps = 0;     // of the mixture rollouts, steps the expert acted
  std::string checkpoint;       // the policy after this round's training
};

// Rolls out the beta-mixture of `expert` and `policy` (whole episodes, seeded MixSeed(seed,
// e), until at least `queries` states are visited) and labels exactly `queries` of the visited
// states with the expert: every step the expert acted on (while the budget lasts), the rest
// drawn uniformly from the other visited states. Each labelled state becomes one sample: a
// short episode holding its observation window (edge-padded at an episode start) whose last
// action is the label (earlier actions: what was executed), so it yields exactly one
// training window.
data::DemoSet CollectLabelled(const sim::EnvOptions& env, Policy& policy, Labeller& expert, double beta,
                              int64_t queries, uint64_t seed, int64_t* expert_steps = nullptr);

// One visited state of a rollout: what the policy saw and did; `label` is set once the
// expert has labelled it (a query).
struct VisitedStep {
  Eigen::VectorXd positions, full, executed, label;
  int episode = 0, t = 0;  // consecutive steps of an episode are consecutive entries
};

// Labels states of `steps` until exactly `queries` are labelled (those already labelled
// count), drawing the rest uniformly without replacement, and returns one sample per
// labelled state (see CollectLabelled). Throws if there are fewer states than queries.
data::DemoSet LabelVisited(std::vector<VisitedStep>* steps, int64_t queries, Labeller& expert, int history,
                           const sim::EnvOptions& env, uint64_t seed);

// Training windows of a set for a history (data::MakeWindows' rule).
int64_t CountWindows(const data::DemoSet& set, int history);

// Appends `more` to `into` (same robot): every earlier sample is kept.
void Aggregate(data::DemoSet* into, const data::DemoSet& more);

// One round's retraining: `policy` (the one in control) trained further on `aggregated`
// for options.round_iterations with its own method's config, all data (no held-out split:
// every query is paid for), seeded MixSeed(seed, round); writes only the final `checkpoint`.
void RetrainRound(const DaggerOptions& options, const data::DemoSet& aggregated, int round, Policy* policy,
                  const std::string& checkpoint);

// Round 0's training when the caller gives none: the learner's config at initial_iterations
// (0: its own), seeded and normalised as the options say, split as the learner's config says.
TrainOptions InitialTrainOptions(const DaggerOptions& options, const std::string& robot);

// The data the later rounds aggregate onto: round 0's training data. Under the window split
// (the authors' protocol) exactly its training windows, each a one-window sample
// (data::WindowSamples), so the held-out windows stay out as they do offline; under the
// trajectory split every demonstration (the held-out episodes too: DAgger keeps all it has).
data::DemoSet InitialAggregate(const data::DemoSet& demos, const TrainOptions& initial);

using RoundFn = std::function<void(const DaggerRound&, const data::DemoSet&)>;

// The whole run's training curve: every round's curve lines (il::Train's columns; lr_factor is
// the factor the optimisers applied) led by a `round` column, 0 = the offline round.
std::string DaggerCurvePath(const std::string& dir);

// The whole loop; writes `<dir>/round<i>.ckpt`, `<dir>/policy.ckpt` (the final one) and the
// curve DaggerCurvePath(dir). Each round after round 0 warm-starts the weights of the policy
// in control with a fresh optimiser and its own learning-rate schedule (il::Train).
// Round 0 is TrainOrResume(demos, initial, <dir>/round0.ckpt): with the options of an offline
// cell it is that cell's training, bit for bit. `on_round` (optional) sees each round and the
// aggregated data (e.g. to save it).
std::vector<DaggerRound> RunDagger(const data::DemoSet& demos, const TrainOptions& initial, Labeller& expert,
                                   const DaggerOptions& options, const std::string& dir,
                                   const RoundFn& on_round = nullptr);
// The same with InitialTrainOptions(options, the demonstrations' robot).
std::vector<DaggerRound> RunDagger(const data::DemoSet& demos, Labeller& expert, const DaggerOptions& options,
                                   const std::string& dir, const RoundFn& on_round = nullptr);

}  // namespace copycat::il
