// DAgger: exact budget, beta schedules, labelled collection, aggregation, the whole loop.
#include "copycat/il/dagger.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>

#include "copycat/common/check.h"
#include "copycat/common/paths.h"

namespace copycat::il {
namespace {

// Labels a state with 0.1 x its first act_dim values (a made-up expert with a known answer).
class ScaledState : public data::FullStatePolicy {
 public:
  explicit ScaledState(int nu) : nu_(nu) {}
  void Act(const double* s, double* a) override {
    for (int i = 0; i < nu_; ++i) a[i] = 0.1 * s[i];
  }

 private:
  int nu_;
};

std::unique_ptr<Policy> SmallPolicy() {
  PolicyInfo info;
  info.method = "bc_oh";
  info.robot = "hopper";
  info.obs_dim = 5;
  info.act_dim = 3;
  FcaOptions o;
  ApplyMethod("bc_oh", &o);
  o.width = 16;
  o.embedding = 8;
  return std::make_unique<Policy>(info, o, 3);
}

sim::EnvOptions Hopper() {
  sim::EnvOptions e;
  e.robot = "hopper";
  e.clip_actions = true;
  return e;
}

TEST(Dagger, BudgetIsSplitExactly) {
  DaggerOptions o;
  for (int64_t q : {0, 1, 7, 100, 1000, 1003}) {
    for (int rounds : {1, 3, 5, 7}) {
      o.queries = q;
      o.rounds = rounds;
      int64_t sum = 0;
      for (int i = 1; i <= rounds; ++i) sum += QueriesOfRound(o, i);
      EXPECT_EQ(sum, q) << q << " / " << rounds;
    }
  }
}

TEST(Dagger, BetaSchedules) {
  DaggerOptions o;
  o.rounds = 4;
  o.beta0 = 0.7;
  o.beta_schedule = BetaSchedule::kConstant;
  for (int i = 1; i <= 4; ++i) EXPECT_DOUBLE_EQ(Beta(o, i), 0.7);
  o.beta0 = 1.0;
  o.beta_schedule = BetaSchedule::kLinear;
  EXPECT_DOUBLE_EQ(Beta(o, 1), 1.0);
  EXPECT_DOUBLE_EQ(Beta(o, 2), 0.75);
  EXPECT_DOUBLE_EQ(Beta(o, 4), 0.25);
  o.beta_schedule = BetaSchedule::kExponential;
  o.beta_decay = 0.5;
  EXPECT_DOUBLE_EQ(Beta(o, 1), 1.0);
  EXPECT_DOUBLE_EQ(Beta(o, 3), 0.25);
  EXPECT_THROW(Beta(o, 5), InvalidArgument);
}

TEST(Dagger, CollectsExactlyTheQueriesWithExpertLabelsAndTheMixture) {
  auto policy = SmallPolicy();
  ScaledState expert(3);
  for (double beta : {0.0, 0.3, 1.0}) {
    int64_t by_expert = -1;
    const data::DemoSet set = CollectLabelled(Hopper(), *policy, expert, beta, 2500, 9, &by_expert);
    // One sample per query, each exactly one training window ([o_{t-1}, o_t] -> label).
    EXPECT_EQ(set.episodes.size(), 2500u);
    EXPECT_EQ(CountWindows(set, 2), 2500);
    for (const auto& ep : set.episodes) {
      ASSERT_EQ(ep.length(), 2);
      EXPECT_TRUE(ep.actions.col(1).isApprox(0.1 * ep.full.col(1).head(3)));  // the expert's label
    }
    if (beta == 0.0) {
      EXPECT_EQ(by_expert, 0);
    }
    if (beta == 1.0) {
      EXPECT_EQ(by_expert, 2500);  // the expert drove until the budget ran out
    }
    if (beta == 0.3) {
      EXPECT_GT(by_expert / 2500.0, 0.27);
      EXPECT_LT(by_expert / 2500.0, 0.45);
    }
  }
}

TEST(Dagger, AggregationKeepsEverySample) {
  auto policy = SmallPolicy();
  ScaledState expert(3);
  data::DemoSet a = CollectLabelled(Hopper(), *policy, expert, 0.0, 300, 1);
  const data::DemoSet first = a;
  const data::DemoSet b = CollectLabelled(Hopper(), *policy, expert, 0.0, 200, 2);
  Aggregate(&a, b);
  EXPECT_EQ(CountWindows(a, 2), 500);
  for (size_t e = 0; e < first.episodes.size(); ++e)
    EXPECT_EQ(a.episodes[e].actions, first.episodes[e].actions);
  data::DemoSet other;
  other.env.robot = "walker2d";
  EXPECT_THROW(Aggregate(&a, other), InvalidArgument);
}

// A short DAgger run: `queries` over `rounds`, round 0 of `initial` iterations, 10 per round.
DaggerOptions SmallDagger(int64_t queries, int rounds, int64_t initial) {
  DaggerOptions o;
  o.queries = queries;
  o.rounds = rounds;
  o.initial_iterations = initial;
  o.round_iterations = 10;
  return o;
}

TEST(Dagger, RoundsSpendTheBudgetAndGrowTheDatasetByIt) {
  ScaledState expert(3);
  const data::DemoSet demos = data::Record(Hopper(), expert, 400, 5);
  DaggerOptions o = SmallDagger(31, 3, 30);
  o.beta0 = 1.0;
  const std::string dir = ::testing::TempDir() + "/copycat_dagger_" + std::to_string(::getpid());
  std::vector<int64_t> sizes;
  const auto rounds = RunDagger(demos, expert, o, dir, [&](const DaggerRound& r, const data::DemoSet& agg) {
    sizes.push_back(agg.transitions());
    EXPECT_EQ(CountWindows(agg, 2), CountWindows(demos, 2) + r.total_queries);
    EXPECT_EQ(r.dataset_windows, CountWindows(agg, 2));
  });
  ASSERT_EQ(rounds.size(), 4u);
  EXPECT_EQ(rounds.back().total_queries, 31);
  EXPECT_EQ(rounds[1].queries + rounds[2].queries + rounds[3].queries, 31);
  EXPECT_EQ(sizes.size(), 4u);
  EXPECT_DOUBLE_EQ(rounds[1].beta, 1.0);
  EXPECT_EQ(rounds[1].expert_steps, rounds[1].queries);  // beta 1: the expert drove round 1
  EXPECT_TRUE(FileExists(dir + "/policy.ckpt") && FileExists(dir + "/round3.ckpt"));
  auto final_policy = Policy::Load(dir + "/policy.ckpt");
  EXPECT_EQ(final_policy->info().method, "bc_oh");
}

// The learner normalises its input as told in round 0 and in every round after it (the
// experiment passes its source's: one scalar for the `paper` source).
TEST(Dagger, TheLearnerNormalisesItsInputAsToldInEveryRound) {
  ScaledState expert(3);
  const data::DemoSet demos = data::Record(Hopper(), expert, 400, 5);
  const std::string dir = ::testing::TempDir() + "/copycat_dagger_norm_" + std::to_string(::getpid());
  for (data::InputNorm norm : {data::InputNorm::kScalar, data::InputNorm::kPerDimension}) {
    DaggerOptions o = SmallDagger(6, 2, 20);
    o.learner_normalization = norm;
    RunDagger(demos, expert, o, dir);
    for (const char* ckpt : {"/round0.ckpt", "/round2.ckpt"}) {
      const auto policy = Policy::Load(dir + ckpt);
      const nn::Mat& std = policy->normalizer().std;
      const bool one_scalar = (std.array() == std(0, 0)).all();
      EXPECT_EQ(one_scalar, norm == data::InputNorm::kScalar) << ckpt << "\n" << std.transpose();
    }
    std::filesystem::remove_all(dir);
  }
}

// Round 0 (the offline training, the bulk of a DAgger cell) interrupted after a report
// continues from its state: the same run (its id), and the same final policy, bit for bit, as
// a DAgger run that was never stopped.
TEST(Dagger, AnInterruptedRoundZeroContinuesFromItsState) {
  ScaledState expert(3);
  const data::DemoSet demos = data::Record(Hopper(), expert, 400, 5);
  DaggerOptions o = SmallDagger(10, 2, 40);
  const std::string base = ::testing::TempDir() + "/copycat_dagger_resume_" + std::to_string(::getpid());
  RunDagger(demos, expert, o, base + "/whole");
  TrainOptions t0 = ResolveTrainOptions(o.learner, "", "hopper", o.initial_iterations);
  t0.seed = o.seed;
  t0.normalization = o.learner_normalization;
  MakeDirs(base + "/parts");
  struct Stop {};
  EXPECT_THROW(Train(demos, t0, base + "/parts/round0.ckpt",
                     [](const TrainProgress& p) {
                       if (p.iteration == 20) throw Stop{};
                     }),
               Stop);
  const std::string id = CheckpointRunId(TrainStatePath(base + "/parts/round0.ckpt"));
  RunDagger(demos, expert, o, base + "/parts");
  EXPECT_EQ(CheckpointRunId(base + "/parts/round0.ckpt"), id);  // continued, not started over
  auto a = Policy::Load(base + "/whole/policy.ckpt"), b = Policy::Load(base + "/parts/policy.ckpt");
  const auto pa = a->model().Params(), pb = b->model().Params();
  ASSERT_EQ(pa.size(), pb.size());
  for (size_t i = 0; i < pa.size(); ++i) EXPECT_TRUE(*pa[i].value == *pb[i].value) << pa[i].name;
  std::filesystem::remove_all(base);
}

}  // namespace
}  // namespace copycat::il
