// DAgger: exact budget, beta schedules, labelled collection, aggregation, the whole loop.
#include "copycat/il/dagger.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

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

bool SameParams(Policy& a, Policy& b) {
  const auto pa = a.model().Params(), pb = b.model().Params();
  if (pa.size() != pb.size()) return false;
  for (size_t i = 0; i < pa.size(); ++i) {
    if (!(*pa[i].value == *pb[i].value)) return false;
  }
  return true;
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
  const TrainOptions t0 = InitialTrainOptions(o, "hopper");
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
  EXPECT_TRUE(
      SameParams(*Policy::Load(base + "/whole/policy.ckpt"), *Policy::Load(base + "/parts/policy.ckpt")));
  std::filesystem::remove_all(base);
}

// Given an offline cell's options (the authors' window split), round 0 is that cell's training
// bit for bit, and the rounds after it aggregate onto exactly its training windows (the
// held-out ones stay out), one sample per window, then one per query.
TEST(Dagger, RoundZeroUnderTheWindowSplitIsTheOfflineTrainingAndKeepsItsWindows) {
  ScaledState expert(3);
  const data::DemoSet demos = data::Record(Hopper(), expert, 600, 5);
  DaggerOptions o = SmallDagger(12, 2, 30);
  TrainOptions t0 = InitialTrainOptions(o, "hopper");
  t0.split = data::DataSplit::kWindow;
  t0.train_windows = 150;
  t0.test_windows = 60;
  t0.normalization = data::InputNorm::kScalar;
  const std::string base = ::testing::TempDir() + "/copycat_dagger_windows_" + std::to_string(::getpid());
  MakeDirs(base);
  Train(demos, t0, base + "/offline.ckpt");
  data::Windows train, test;
  MakeTrainTestWindows(demos, t0, &train, &test);
  ASSERT_EQ(train.size(), 150);
  std::vector<int64_t> windows;
  RunDagger(demos, t0, expert, o, base + "/dagger", [&](const DaggerRound& r, const data::DemoSet& agg) {
    windows.push_back(r.dataset_windows);
    EXPECT_EQ(CountWindows(agg, t0.history), 150 + r.total_queries) << "round " << r.round;
    if (r.round == 0) {
      ASSERT_EQ(agg.episodes.size(), 150u);
      std::vector<int> every(150);
      for (int e = 0; e < 150; ++e) every[e] = e;
      EXPECT_EQ(data::MakeWindows(agg, every, t0.history).obs, train.obs);
    }
  });
  EXPECT_EQ(windows, (std::vector<int64_t>{150, 156, 162}));
  EXPECT_TRUE(SameParams(*Policy::Load(base + "/offline.ckpt"), *Policy::Load(base + "/dagger/round0.ckpt")));
  // Under the trajectory split every demonstration is kept, the held-out episodes too.
  EXPECT_EQ(CountWindows(InitialAggregate(demos, InitialTrainOptions(o, "hopper")), 2),
            CountWindows(demos, 2));
  // Round 0 must train the learner.
  TrainOptions other = t0;
  other.method = "fca";
  EXPECT_THROW(RunDagger(demos, other, expert, o, base + "/other"), InvalidArgument);
  std::filesystem::remove_all(base);
}

}  // namespace
}  // namespace copycat::il

namespace copycat::il {
namespace {

// Reads a CSV into rows of fields (the header is row 0).
std::vector<std::vector<std::string>> ReadCsv(const std::string& path) {
  std::ifstream in(path);
  std::vector<std::vector<std::string>> rows;
  std::string line;
  while (std::getline(in, line)) {
    std::vector<std::string> fields;
    std::stringstream ss(line);
    std::string f;
    while (std::getline(ss, f, ',')) fields.push_back(f);
    rows.push_back(fields);
  }
  return rows;
}

// Every round after round 0 runs its own schedule from its start: the curve's first line of
// each round (read back from the optimisers) has the base factor 1, and every round ends at
// 0.01 (the third decay falls on its last iteration). Before the fix rounds 2.. started at the
// previous round's final 0.01 and kept it until their first milestone.
TEST(Dagger, EveryRoundStartsItsOwnScheduleAtTheBaseRate) {
  ScaledState expert(3);
  const data::DemoSet demos = data::Record(Hopper(), expert, 400, 5);
  DaggerOptions o = SmallDagger(12, 3, 30);
  const std::string dir = ::testing::TempDir() + "/copycat_dagger_lr_" + std::to_string(::getpid());
  RunDagger(demos, expert, o, dir);
  const auto rows = ReadCsv(DaggerCurvePath(dir));
  ASSERT_GE(rows.size(), 2u);
  ASSERT_EQ(rows[0][0], "round");
  const auto col = std::find(rows[0].begin(), rows[0].end(), "lr_factor") - rows[0].begin();
  ASSERT_LT(col, static_cast<long>(rows[0].size()));
  std::map<int, std::vector<double>> factors;
  for (size_t i = 1; i < rows.size(); ++i) factors[std::stoi(rows[i][0])].push_back(std::stod(rows[i][col]));
  ASSERT_EQ(factors.size(), 4u);  // rounds 0..3
  for (const auto& [round, f] : factors) {
    EXPECT_DOUBLE_EQ(f.front(), 1.0) << "round " << round;
    EXPECT_NEAR(f.back(), 1e-2, 1e-12) << "round " << round;
  }
  std::filesystem::remove_all(dir);
}

// A warm start is a new training of the weights: the optimiser starts fresh (its step count
// is the run's iterations, not the previous run's plus them) and at the schedule's start.
TEST(Dagger, AWarmStartTrainsWithAFreshOptimiserAtItsSchedulesStart) {
  ScaledState expert(3);
  const data::DemoSet demos = data::Record(Hopper(), expert, 400, 5);
  TrainOptions t = ResolveTrainOptions("bc_oh", "", "hopper", 30);
  t.test_fraction = 0;
  t.model.width = 16;
  const std::string dir = ::testing::TempDir() + "/copycat_warm_" + std::to_string(::getpid());
  MakeDirs(dir);
  Train(demos, t, dir + "/a.ckpt");
  auto policy = Policy::Load(dir + "/a.ckpt");
  policy->model().SetLearningRateFactor(1e-2);  // as a finished run leaves it
  std::vector<double> first;
  t.report_every = 1;
  Train(demos, t, dir + "/b.ckpt", [&](const TrainProgress&) {
    if (first.empty()) first = {policy->model().LearningRateFactor(), static_cast<double>(policy->model().steps())};
  }, policy.get());
  ASSERT_EQ(first.size(), 2u);
  EXPECT_DOUBLE_EQ(first[0], 1.0);
  EXPECT_EQ(first[1], 1.0);  // one Adam step: the first iteration of a fresh optimiser
  EXPECT_EQ(policy->model().steps(), 30);
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace copycat::il
