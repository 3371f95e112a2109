// The experiment runner and its metrics: probe regressor and adversary probe on synthetic
// data with known answers, checkpoint averaging, result records, tables, and resuming.
#include "copycat/experiment/experiment.h"

#include <gtest/gtest.h>
#include <sys/stat.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <memory>
#include <sstream>

#include "copycat/common/check.h"
#include "copycat/common/paths.h"
#include "copycat/common/rng.h"
#include "copycat/eval/evaluate.h"
#include "copycat/eval/probe.h"
#include "copycat/nn/regressor.h"
#include "copycat/experiment/source.h"
#include "copycat/il/trainer.h"
#include "copycat/nn/checkpoint.h"
#include "copycat/nn/gemm.h"
#include "copycat/nn/random.h"

namespace copycat::experiment {
namespace {

std::string TempDir(const std::string& name) {
  const std::string dir = ::testing::TempDir() + "/copycat_exp_" + name + "_" + std::to_string(::getpid());
  MakeDirs(dir);
  return dir;
}

void Touch(const std::string& path) { std::ofstream(path) << "x"; }

std::string ReadFile(const std::string& path) {
  std::ifstream in(path);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

TEST(Regressor, LearnsALinearMapAndCannotPredictNoise) {
  Rng rng(5);
  nn::Mat x(4, 2000), tx(4, 500);
  nn::FillNormal(rng, &x);
  nn::FillNormal(rng, &tx);
  nn::Mat w(2, 4);
  w << 0.5, -0.2, 0.1, 0.3, -0.4, 0.2, 0.0, 0.6;
  nn::RegressorOptions o;
  o.epochs = 60;
  o.batch = 64;
  EXPECT_LT(nn::FitRegressorTestMse(x, w * x, tx, w * tx, o), 5e-3);
  // Targets independent of the inputs, variance 0.25 in each of 2 dims: the best test MSE
  // is their total variance, 0.5; an over-fitting probe does worse, never better.
  nn::Mat y(2, 2000), ty(2, 500);
  nn::FillNormal(rng, &y);
  nn::FillNormal(rng, &ty);
  y *= 0.5f;
  ty *= 0.5f;
  const double mse = nn::FitRegressorTestMse(x, y, tx, ty, o);
  EXPECT_GT(mse, 0.45);
  EXPECT_LT(mse, 0.7);
  EXPECT_THROW(nn::FitRegressorTestMse(x, y.leftCols(10), tx, ty, o), InvalidArgument);
}

// Demonstrations whose a_{t-1} is a_t minus a known step: predictable from a_t alone.
data::DemoSet Demos(int episodes, int length) {
  data::DemoSet s;
  s.env.robot = "hopper";
  for (int e = 0; e < episodes; ++e) {
    data::Episode ep;
    ep.positions.resize(5, length);
    ep.full.setZero(11, length);
    ep.actions.resize(3, length);
    ep.rewards.setZero(length);
    for (int t = 0; t < length; ++t) {
      const double phase = 0.05 * t + e;
      ep.positions.col(t) << std::sin(phase), std::cos(phase), std::sin(2 * phase), 0.1 * e,
          std::cos(3 * phase);
      for (int i = 0; i < 3; ++i) ep.actions(i, t) = 0.5 * std::sin(phase + i);
    }
    s.episodes.push_back(ep);
  }
  return s;
}

// An untrained BC-OH policy of the Demos() shapes, small: E 32 wide, an 8-d embedding.
std::unique_ptr<il::Policy> SmallPolicy() {
  il::PolicyInfo info;
  info.method = "bc_oh";
  info.robot = "hopper";
  info.obs_dim = 5;
  info.act_dim = 3;
  il::FcaOptions fo;
  il::ApplyMethod("bc_oh", &fo);
  fo.width = 32;
  fo.embedding = 8;
  return std::make_unique<il::Policy>(info, fo, 1);
}

TEST(AdversaryProbe, PreviousActionFromTheCurrentOneOnSmoothData) {
  const data::DemoSet demos = Demos(6, 200);
  const std::unique_ptr<il::Policy> small = SmallPolicy();
  il::Policy& policy = *small;
  nn::RegressorOptions ro;
  ro.epochs = 200;
  ro.batch = 64;
  const eval::ProbeResult p = eval::ProbeAdversary(policy, demos, 0.34, 3, ro);
  // 2 of 6 episodes held out, windows from t = 1: 4 x 199 and 2 x 199.
  EXPECT_EQ(p.train_windows, 4 * 199);
  EXPECT_EQ(p.test_windows, 2 * 199);
  // a_{t-1} = 0.5 sin(phase - 0.05 + i) is a fixed linear map of a_t's phase: tiny error,
  // far below the variance of a_{t-1} (3 x 0.125).
  EXPECT_LT(p.prev_from_action, 0.01);
  EXPECT_LT(p.prev_from_embedding_and_action, 0.05);
  // The training-window error is the fitted probe's own loss: finite, below the variance
  // of a_{t-1}, and the same as refitting gives (the regressor is seeded).
  EXPECT_GE(p.prev_from_embedding_and_action_train, 0.0);
  EXPECT_LT(p.prev_from_embedding_and_action_train, 0.05);
  const eval::ProbeResult again = eval::ProbeAdversary(policy, demos, 0.34, 3, ro);
  EXPECT_EQ(again.prev_from_embedding_and_action_train, p.prev_from_embedding_and_action_train);
  EXPECT_EQ(again.prev_from_embedding_and_action, p.prev_from_embedding_and_action);
  EXPECT_GT(p.test_bc, 0.0);
  data::DemoSet one = Demos(1, 50);
  EXPECT_THROW(eval::ProbeAdversary(policy, one, 0.2, 3, ro), InvalidArgument);
}

TEST(AdversaryProbe, StandardisedEmbeddingIsBlindToItsScaleAndOffset) {
  const data::DemoSet demos = Demos(6, 200);
  nn::RegressorOptions ro;
  ro.epochs = 100;
  ro.batch = 64;
  const std::unique_ptr<il::Policy> plain_policy = SmallPolicy(), scaled_policy = SmallPolicy();
  il::Policy &plain = *plain_policy, &scaled = *scaled_policy;
  // E ends with a Linear layer: e' = 100 e + 50 in every dimension.
  std::vector<nn::Param> last = scaled.model().encoder().Params();
  ASSERT_GE(last.size(), 2u);
  nn::Param& weight = last[last.size() - 2];
  nn::Param& bias = last.back();
  ASSERT_NE(weight.name.find("weight"), std::string::npos) << weight.name;
  ASSERT_NE(bias.name.find("bias"), std::string::npos) << bias.name;
  *weight.value *= 100.0f;
  *bias.value = (*bias.value * 100.0f).array() + 50.0f;
  const eval::ProbeResult raw = eval::ProbeAdversary(plain, demos, 0.34, 3, ro);
  const eval::ProbeResult raw_scaled = eval::ProbeAdversary(scaled, demos, 0.34, 3, ro);
  const eval::ProbeResult st = eval::ProbeAdversary(plain, demos, 0.34, 3, ro, true);
  const eval::ProbeResult st_scaled = eval::ProbeAdversary(scaled, demos, 0.34, 3, ro, true);
  // The raw probe sees the scale: far from the unscaled fit.
  EXPECT_GT(raw_scaled.prev_from_embedding_and_action, 10.0 * raw.prev_from_embedding_and_action);
  // The standardised probe gets the same inputs up to rounding, so the same fit.
  EXPECT_NEAR(st_scaled.prev_from_embedding_and_action, st.prev_from_embedding_and_action,
              1e-3 * st.prev_from_embedding_and_action);
  EXPECT_NEAR(st_scaled.prev_from_embedding_and_action_train, st.prev_from_embedding_and_action_train,
              1e-3 * st.prev_from_embedding_and_action_train);
  // a_t is never standardised: the bound's probe is the raw one.
  EXPECT_EQ(st.prev_from_action, raw.prev_from_action);
  EXPECT_EQ(st_scaled.test_bc, raw_scaled.test_bc);
}

// The history ablation: the served loss is the probe's test BC loss; a policy blind to its
// older observations (their weights zeroed) loses nothing by any change to them; one that sees
// them does; the Monte-Carlo average of the dropout draws never does worse than a draw does
// on average (the squared error is convex).
TEST(HistoryAblation, MeasuresWhatTheOlderObservationsAreWorthToThePolicy) {
  const data::DemoSet demos = Demos(6, 200);
  auto make = [](double dropout) {
    il::PolicyInfo info;
    info.method = dropout > 0 ? "dropout_bc" : "bc_oh";
    info.robot = "hopper";
    info.obs_dim = 5;
    info.act_dim = 3;
    il::FcaOptions fo;
    il::ApplyMethod(info.method, &fo);
    fo.input_dropout = dropout;
    fo.width = 32;
    fo.embedding = 8;
    auto p = std::make_unique<il::Policy>(info, fo, 1);
    p->normalizer().mean.col(0) << 0.3f, -0.2f, 0.1f, 0.2f, 0.5f, 0.3f, -0.2f, 0.1f, 0.2f, 0.5f;
    return p;
  };
  // The first Linear's weight columns of o_{t-1} (the window's first 5 rows), zeroed.
  auto blind = [](il::Policy& p) {
    for (nn::Param& w : p.model().encoder().Params()) {
      if (w.name.find("weight") == std::string::npos) continue;
      ASSERT_EQ(w.value->cols(), 10);
      w.value->leftCols(5).setZero();
      return;
    }
    FAIL() << "no weight";
  };
  const std::unique_ptr<il::Policy> sees = make(0), dropout = make(0.5), dropout_blind = make(0.5);
  blind(*dropout_blind);
  nn::RegressorOptions ro;
  ro.epochs = 1;
  const eval::HistoryAblation a = eval::AblateHistory(*sees, demos, 0.34, 3, 4, 7);
  EXPECT_EQ(a.as_served, eval::ProbeAdversary(*sees, demos, 0.34, 3, ro).test_bc);
  EXPECT_EQ(a.test_windows, 2 * 199);
  EXPECT_NE(a.older_at_mean, a.as_served);
  EXPECT_TRUE(std::isnan(a.dropout_per_draw) && std::isnan(a.dropout_mc_average));
  EXPECT_EQ(a.draws, 0);
  const eval::HistoryAblation b = eval::AblateHistory(*dropout_blind, demos, 0.34, 3, 4, 7);
  EXPECT_EQ(b.older_at_mean, b.as_served);
  EXPECT_EQ(b.dropout_mc_average, b.as_served);
  EXPECT_FLOAT_EQ(b.dropout_per_draw, b.as_served);  // a sum of 4 equal terms / 4
  EXPECT_EQ(b.draws, 4);
  const eval::HistoryAblation c = eval::AblateHistory(*dropout, demos, 0.34, 3, 4, 7);
  EXPECT_NE(c.dropout_per_draw, c.as_served);
  EXPECT_LE(c.dropout_mc_average, c.dropout_per_draw);
  EXPECT_EQ(eval::AblateHistory(*dropout, demos, 0.34, 3, 4, 7).dropout_mc_average, c.dropout_mc_average);
  EXPECT_NE(eval::AblateHistory(*dropout, demos, 0.34, 3, 4, 8).dropout_mc_average, c.dropout_mc_average);
  EXPECT_THROW(eval::AblateHistory(*dropout, demos, 0.34, 3, 0, 7), InvalidArgument);
  EXPECT_THROW(eval::AblateHistory(*dropout, Demos(1, 50), 0.34, 3, 4, 7), InvalidArgument);
}

TEST(CheckpointAveraging, KeptCheckpointsInIterationOrderThenTheFinalOne) {
  const std::string dir = TempDir("kept");
  for (const char* f : {"p.ckpt", "p.100.ckpt", "p.20.ckpt", "p.x.ckpt", "pp.5.ckpt", "p.30.ckpt.tmp"}) {
    Touch(dir + "/" + f);
  }
  // The naming rule (which run wrote them is checked by eval::KeptCheckpoints, tested with
  // real runs in trainer_test's OneRunPerOutputAndTheOutputCheckedFirst).
  const std::vector<std::string> kept = il::NumberedCheckpoints(dir + "/p.ckpt");
  ASSERT_EQ(kept.size(), 2u);
  EXPECT_EQ(kept[0], dir + "/p.20.ckpt");
  EXPECT_EQ(kept[1], dir + "/p.100.ckpt");
  EXPECT_THROW(eval::KeptCheckpoints(dir + "/missing.ckpt"), InvalidArgument);
}

TEST(Results, NormalizedReturnIsOneForTheExpertAndLowerForWorse) {
  EXPECT_DOUBLE_EQ(NormalizedReturn(890, 1780), 0.5);
  EXPECT_DOUBLE_EQ(NormalizedReturn(-10, -10), 1.0);
  EXPECT_DOUBLE_EQ(NormalizedReturn(-40, -10), 0.25);
}

TEST(Results, JsonRoundTripKeepsNaNAndRejectsBadRecords) {
  CellResult r;
  r.robot = "hopper";
  r.method = "fca";
  r.seed = 3;
  r.return_mean = 1234.5;
  r.probe_prev_from_action = std::nan("");
  const CellResult back = CellFromJson(ToJson(r), "test");
  EXPECT_EQ(back.robot, "hopper");
  EXPECT_EQ(back.seed, 3);
  EXPECT_DOUBLE_EQ(back.return_mean, 1234.5);
  EXPECT_TRUE(std::isnan(back.probe_prev_from_action));
  EXPECT_THROW(CellFromJson("{\"robot\": \"hopper\"}", "x.json"), InvalidArgument);
  EXPECT_THROW(CellFromJson("{not json", "x.json"), InvalidArgument);
  // A record from before env_episodes existed (the committed grid cells) still loads, as 0;
  // any other missing key is refused, naming it.
  r.env_episodes = 100;
  std::string old = ToJson(r);
  const size_t at = old.find(", \"env_episodes\"");
  ASSERT_NE(at, std::string::npos) << old;
  old.erase(at, old.find_first_of(",}", at + 1) - at);
  EXPECT_EQ(CellFromJson(old, "old.json").env_episodes, 0);
  EXPECT_EQ(CellFromJson(ToJson(r), "new.json").env_episodes, 100);
  // Likewise gemm_kernel (unknown: empty).
  r.gemm_kernel = "avx2";
  old = ToJson(r);
  const size_t kernel = old.find(", \"gemm_kernel\"");
  ASSERT_NE(kernel, std::string::npos) << old;
  old.erase(kernel, old.find_first_of(",}", kernel + 1) - kernel);
  EXPECT_EQ(CellFromJson(old, "old.json").gemm_kernel, "");
  EXPECT_EQ(CellFromJson(ToJson(r), "new.json").gemm_kernel, "avx2");
  // Likewise dagger_start: empty for an offline cell, "episodes" for a DAgger cell (the only
  // start there was).
  const auto without_start = [](const CellResult& c) {
    std::string text = ToJson(c);
    const size_t at = text.find(", \"dagger_start\"");
    EXPECT_NE(at, std::string::npos) << text;
    if (at != std::string::npos) text.erase(at, text.find_first_of(",}", at + 1) - at);
    return text;
  };
  EXPECT_EQ(CellFromJson(without_start(r), "old.json").dagger_start, "");
  CellResult d = r;
  d.method = "dagger_100";
  EXPECT_EQ(CellFromJson(without_start(d), "old_dagger.json").dagger_start, "episodes");
  d.dagger_start = "windows";
  EXPECT_EQ(CellFromJson(ToJson(d), "new_dagger.json").dagger_start, "windows");
  std::string no_return = ToJson(r);
  const size_t ret = no_return.find("\"return\"");
  no_return.replace(ret, 8, "\"retrn\"");
  try {
    CellFromJson(no_return, "bad.json");
    FAIL() << "a record without 'return' loaded";
  } catch (const InvalidArgument& e) {
    EXPECT_NE(std::string(e.what()).find("missing key 'return'"), std::string::npos) << e.what();
  }
}

TEST(Results, TablesAndClaimsFromHandMadeCells) {
  ExperimentSummary s;
  ExpertReference expert;
  expert.robot = "hopper";
  expert.return_mean = 1000;
  expert.return_std = 10;
  expert.action_predictability_mse = 0.01;
  s.experts.push_back(expert);
  auto cell = [](const std::string& m, int64_t seed, double ret, double pred) {
    CellResult c;
    c.robot = "hopper";
    c.method = m;
    c.seed = seed;
    c.return_mean = ret;
    c.normalized_return = ret / 1000;
    c.action_predictability_mse = pred;
    c.test_bc = 0.005;
    c.probe_prev_from_embedding_and_action = c.probe_prev_from_action = std::nan("");
    c.iterations = 100;
    c.checkpoints = 5;
    return c;
  };
  s.cells = {cell("bc_oh", 0, 100, 0.001), cell("bc_oh", 1, 300, 0.003), cell("fca", 0, 600, 0.02),
             cell("fca", 1, 800, 0.02)};
  // A DAgger row trains longer, and on Humanoid the paper's DAgger rows are its 100k-query ones.
  CellResult dagger = cell("dagger_100000", 0, 700, 0.01);
  dagger.robot = "humanoid";
  dagger.iterations = 125;
  s.cells.push_back(dagger);
  const std::string md = ResultsMarkdown(s);
  EXPECT_NE(md.find("(100 to 125 iterations per run)"), std::string::npos) << md;
  EXPECT_NE(md.find("700 ± 0 (n=1) [688 ± 47]"), std::string::npos) << md;
  EXPECT_NE(md.find("200 ± 100 (n=2) [293 ± 83]"), std::string::npos) << md;
  EXPECT_NE(md.find("700 ± 100 (n=2) [1086 ± 262]"), std::string::npos) << md;
  EXPECT_NE(md.find("yes (2.00e-03 vs 1.00e-02)"), std::string::npos) << md;
  EXPECT_NE(md.find("yes (0.700 vs 0.200, n=2 vs 2)"), std::string::npos) << md;
  const std::string csv = ResultsCsv(s);
  EXPECT_EQ(csv.substr(0, csv.find('\n'))
                .rfind("robot,method,seed,return,normalized_return,action_predictability_mse", 0),
            0u)
      << csv;
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 6);
}

// The report of a directory is every finished cell in it: the grid's own in grid order, then
// those of other grids (other robots, methods or seeds), seeds in numeric order; directories
// that hold no result (demonstrations, a cell still running) are passed over.
TEST(Results, CollectKeepsTheCellsOtherGridsWroteIntoTheDirectory) {
  const std::string out = TempDir("collect");
  auto write_cell = [&](const std::string& robot, const std::string& method, int64_t seed) {
    CellResult c;
    c.robot = robot;
    c.method = method;
    c.seed = seed;
    c.return_mean = 100.0 * static_cast<double>(seed);
    const std::string dir = StrCat(out, "/", robot, "/", method, "/seed", seed);
    MakeDirs(dir);
    std::ofstream(dir + "/result.json") << ToJson(c);
  };
  auto write_expert = [&](const std::string& robot) {
    ExpertReference e;
    e.robot = robot;
    e.return_mean = 1000;
    MakeDirs(out + "/" + robot);
    std::ofstream(out + "/" + robot + "/expert.json") << ToJson(e);
  };
  write_expert("hopper");
  write_expert("humanoid");
  write_cell("hopper", "bc_oh", 1);
  write_cell("hopper", "bc_oh", 0);
  write_cell("hopper", "dagger_100", 10);
  write_cell("hopper", "dagger_100", 2);
  write_cell("humanoid", "dagger_100000", 0);
  MakeDirs(out + "/hopper/fca/seed0");  // running: no result yet
  MakeDirs(out + "/demos");
  Touch(out + "/demos/hopper.bag");

  ExperimentOptions o;
  o.robots = {"hopper"};
  o.methods = {"bc_oh"};
  o.seeds = {0, 1};
  const ExperimentSummary s = CollectExperiment(o, out);
  ASSERT_EQ(s.cells.size(), 5u);
  const std::vector<std::pair<std::string, int64_t>> order = {
      {"bc_oh", 0}, {"bc_oh", 1}, {"dagger_100", 2}, {"dagger_100", 10}, {"dagger_100000", 0}};
  for (size_t i = 0; i < order.size(); ++i) {
    EXPECT_EQ(s.cells[i].method, order[i].first) << i;
    EXPECT_EQ(s.cells[i].seed, order[i].second) << i;
  }
  ASSERT_EQ(s.experts.size(), 2u);
  EXPECT_EQ(s.experts[1].robot, "humanoid");
  const std::string csv = ReadFile(out + "/results.csv");
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 6) << csv;
}

TEST(Results, BootstrapIntervalOfAMeanDifference) {
  const Interval same = BootstrapMeanDifference({1, 1, 1}, {0, 0, 0}, 0);
  EXPECT_DOUBLE_EQ(same.estimate, 1);
  EXPECT_DOUBLE_EQ(same.low, 1);
  EXPECT_DOUBLE_EQ(same.high, 1);
  const Interval spread = BootstrapMeanDifference({0, 1}, {0}, 0);
  EXPECT_DOUBLE_EQ(spread.estimate, 0.5);
  EXPECT_DOUBLE_EQ(spread.low, 0);  // both resamples {0,0} and {1,1} occur in 10,000 draws
  EXPECT_DOUBLE_EQ(spread.high, 1);
  EXPECT_TRUE(std::isnan(BootstrapMeanDifference({}, {1}, 0).estimate));
  EXPECT_EQ(BootstrapMeanDifference({3, 1, 4, 1, 5}, {9, 2, 6}, 7).low,
            BootstrapMeanDifference({3, 1, 4, 1, 5}, {9, 2, 6}, 7).low);  // seeded
}

TEST(Results, ClaimsWithIntervalsAndVerdicts) {
  ExperimentSummary s;
  ExpertReference e;
  e.robot = "hopper";
  e.return_mean = 1000;
  e.action_predictability_equal_mse = 0.01;
  s.experts.push_back(e);
  auto cell = [](const std::string& m, int64_t seed, double norm, double pred) {
    CellResult c;
    c.robot = "hopper";
    c.method = m;
    c.seed = seed;
    c.source = "paper";
    c.normalized_return = norm;
    c.action_predictability_equal_mse = pred;
    return c;
  };
  for (int k = 0; k < 5; ++k) {
    s.cells.push_back(cell("bc_oh", k, 0.2 + 0.01 * k, 0.002 + 0.0001 * k));
    s.cells.push_back(cell("fca", k, 0.6 + 0.01 * k, 0.02));
    s.cells.push_back(cell("fca_no_ib", k, k % 2 ? 0.3 : 0.1, 0.02));
    s.cells.push_back(cell("bc_so", k, 0.1, 0.02));      // a baseline: no claim of its own
    s.cells.push_back(cell("palr_b64", k, 0.1, 0.002));  // a method after FCA: compared with BC-OH
  }
  s.cells.push_back(cell("rap", 0, 0.9, 0.002));  // one seed so far: no verdict yet
  const std::vector<Claim> c = Claims(s);
  ASSERT_EQ(c.size(), 6u);
  // The paper's Table 5: FCA's actions less predictable than BC-OH's (0.02 against 0.0022).
  EXPECT_EQ(c[5].claim, "fca less predictable than bc_oh");
  EXPECT_NEAR(c[5].difference.estimate, 0.02 - 0.0022, 1e-12);
  EXPECT_EQ(c[5].Verdict(), "yes");
  EXPECT_EQ(c[4].claim, "rap above bc_oh");
  EXPECT_NEAR(c[4].difference.estimate, 0.9 - 0.22, 1e-12);
  EXPECT_EQ(c[4].Verdict(), "too few seeds (1 vs 5)");
  EXPECT_EQ(c[3].claim, "palr_b64 above bc_oh");
  EXPECT_NEAR(c[3].difference.estimate, 0.1 - 0.22, 1e-12);
  EXPECT_EQ(c[3].Verdict(), "no (reversed)");
  EXPECT_EQ(c[0].claim, "bc_oh more predictable than the expert");
  EXPECT_NEAR(c[0].difference.estimate, 0.01 - 0.0022, 1e-12);
  EXPECT_EQ(c[0].Verdict(), "yes");
  EXPECT_EQ(c[1].claim, "fca above bc_oh");
  EXPECT_NEAR(c[1].difference.estimate, 0.4, 1e-12);
  EXPECT_EQ(c[1].Verdict(), "yes");
  EXPECT_EQ(c[2].claim, "fca_no_ib above bc_oh");
  EXPECT_NE(c[2].Verdict().find("spans 0"), std::string::npos) << c[2].Verdict();
  const std::string csv = ClaimsCsv(s);
  EXPECT_EQ(csv.rfind("source,robot,claim", 0), 0u);
  EXPECT_NE(csv.find("paper,hopper,fca above bc_oh"), std::string::npos) << csv;
  EXPECT_NE(csv.find("paper,hopper,fca less predictable than bc_oh,fca minus bc_oh equal-sample"),
            std::string::npos)
      << csv;
}

// The paper's §5 claim (FCA best or tied best among its offline methods) appears once all
// eight have cells, is tested against the runner-up by mean, and holds unless reversed.
TEST(Results, FcaBestOrTiedBestAgainstTheRunnerUp) {
  auto summary = [](double fca_offset, double spread) {
    ExperimentSummary s;
    const std::vector<std::string>& methods = PaperOfflineMethods();
    for (size_t i = 0; i < methods.size(); ++i) {
      // The others' means: 0.1, 0.2, ..., fca_no_ib's 0.7 the highest.
      const double base = methods[i] == "fca" ? 0.7 + fca_offset : 0.1 * static_cast<double>(i + 1);
      for (int k = 0; k < 5; ++k) {
        CellResult c;
        c.robot = "hopper";
        c.method = methods[i];
        c.seed = k;
        c.normalized_return = base + spread * (k - 2);
        s.cells.push_back(c);
      }
    }
    return s;
  };
  auto best = [](const ExperimentSummary& s) {
    for (const Claim& c : Claims(s)) {
      if (c.claim == "fca best or tied best among the paper's offline methods") return c;
    }
    return Claim();
  };
  const Claim above = best(summary(0.2, 0.01));
  EXPECT_EQ(above.b, "fca_no_ib");
  EXPECT_NEAR(above.difference.estimate, 0.2, 1e-12);
  EXPECT_EQ(above.Verdict(), "yes (best)");
  EXPECT_EQ(best(summary(0.0, 0.1)).Verdict(), "yes (tied)");
  EXPECT_EQ(best(summary(-0.2, 0.01)).Verdict(), "no (below fca_no_ib)");
  // Without one of the eight (here Dropout-BC) there is no such claim.
  ExperimentSummary partial = summary(0.2, 0.01);
  partial.cells.erase(std::remove_if(partial.cells.begin(), partial.cells.end(),
                                     [](const CellResult& c) { return c.method == "dropout_bc"; }),
                      partial.cells.end());
  EXPECT_EQ(best(partial).claim, "");
  // The report's table of fca minus each other method: constant seeds give exact intervals.
  const std::string md = ResultsMarkdown(summary(0.2, 0.0));
  EXPECT_NE(md.find("| fca_no_ib        | +0.200 [+0.200, +0.200] |"), std::string::npos) << md;
  EXPECT_NE(md.find("| bc_so            | +0.800 [+0.800, +0.800] |"), std::string::npos) << md;
}

// With repeated measurements of the expert's predictability, claim 1's interval resamples
// them as well (n_a = their number), and the table shows their spread.
TEST(Results, ClaimOneResamplesTheExpertsRepeatedMeasurements) {
  ExperimentSummary s;
  ExpertReference e;
  e.robot = "hopper";
  e.return_mean = 1000;
  e.action_predictability_equal_repeats = {0.004, 0.006, 0.008};
  e.action_predictability_equal_mse = 0.006;
  s.experts.push_back(e);
  std::vector<double> bp;
  for (int k = 0; k < 5; ++k) {
    CellResult c;
    c.robot = "hopper";
    c.method = "bc_oh";
    c.seed = k;
    c.normalized_return = 0.2;
    c.action_predictability_equal_mse = 0.003 + 0.0005 * k;
    bp.push_back(c.action_predictability_equal_mse);
    s.cells.push_back(c);
  }
  const std::vector<Claim> c = Claims(s);
  ASSERT_EQ(c.size(), 1u);
  EXPECT_EQ(c[0].n_a, 3);
  EXPECT_FALSE(c[0].a_fixed);
  const Interval want = BootstrapMeanDifference(e.action_predictability_equal_repeats, bp, 0);
  EXPECT_DOUBLE_EQ(c[0].difference.estimate, 0.006 - 0.004);
  EXPECT_DOUBLE_EQ(c[0].difference.low, want.low);
  EXPECT_DOUBLE_EQ(c[0].difference.high, want.high);
  // The expert's own noise widens the interval against treating 0.006 as exact.
  const Interval fixed = BootstrapMeanDifference({0.006}, bp, 0);
  EXPECT_GT(c[0].difference.high - c[0].difference.low, fixed.high - fixed.low);
  EXPECT_NE(ResultsMarkdown(s).find("6.00e-03 ± 1.63e-03 (n=3) [8.60e-03]"), std::string::npos)
      << ResultsMarkdown(s);
  // A reference from before the repeats loads with none; one with them keeps them.
  std::string json = ToJson(e);
  EXPECT_NE(json.find("\"action_predictability_equal_repeats\": [0.004, 0.006, 0.008]"), std::string::npos)
      << json;
  EXPECT_EQ(ExpertFromJson(json, "new.json").action_predictability_equal_repeats,
            e.action_predictability_equal_repeats);
  json.erase(json.find(", \"action_predictability_equal_repeats\""));
  json += "}";
  EXPECT_TRUE(ExpertFromJson(json, "old.json").action_predictability_equal_repeats.empty());
}

TEST(Sources, NamedConfigsAndWhatTheyImply) {
  const DemoSource paper = DemoSource::Load("paper");
  EXPECT_EQ(paper.options.expert, "cs294");
  EXPECT_EQ(paper.options.split, data::DataSplit::kWindow);
  EXPECT_EQ(paper.options.normalization, data::InputNorm::kScalar);
  EXPECT_EQ(paper.ExpertPath("hopper"), FindDataFile("experts/hopper/cs294.ckpt"));
  EXPECT_EQ(paper.RecordTransitions(20000), 50000);  // >= 50k recorded, the authors' gen_data
  EXPECT_EQ(paper.RecordTransitions(1000), 50000);
  EXPECT_EQ(paper.RecordTransitions(200000), 252000);  // 200k + 40k test windows, + 5%
  il::TrainOptions t;
  paper.Apply(20000, &t);
  EXPECT_EQ(t.split, data::DataSplit::kWindow);
  EXPECT_EQ(t.train_windows, 20000);
  EXPECT_EQ(t.normalization, data::InputNorm::kScalar);
  const DemoSource smooth = DemoSource::Load("smooth");
  EXPECT_EQ(smooth.RecordTransitions(20000), 20000);
  il::TrainOptions u;
  smooth.Apply(20000, &u);
  EXPECT_EQ(u.split, data::DataSplit::kTrajectory);
  EXPECT_EQ(u.train_windows, 0);
  try {
    DemoSource::Load("papr");
    FAIL();
  } catch (const InvalidArgument& e) {
    EXPECT_NE(std::string(e.what()).find("paper_trajectory_split"), std::string::npos) << e.what();
  }
  // Every shipped source loads and names an expert that exists for every robot.
  for (const auto& f : std::filesystem::directory_iterator(DataRoot() + "/config/sources")) {
    const DemoSource s = DemoSource::Load(f.path().stem().string());
    for (const char* robot : {"hopper", "walker2d", "half_cheetah", "ant", "humanoid", "reacher"}) {
      if (s.options.expert == "gym_skip" && std::string(robot) == "walker2d" &&
          !FileExists(DataRoot() + "/experts/walker2d/gym_skip.ckpt")) {
        continue;  // not trained yet (docs/experts.md)
      }
      EXPECT_TRUE(FileExists(s.ExpertPath(robot))) << s.name << " " << robot;
    }
  }
}

// A small Hopper grid on the `smooth` source (expert.ckpt, whole episodes split by trajectory:
// the synthetic demos are short), 300 iterations, evaluated on 2 episodes.
ExperimentOptions SmallGrid(const std::vector<std::string>& methods, const std::vector<int64_t>& seeds) {
  ExperimentOptions o;
  o.source = "smooth";
  o.robots = {"hopper"};
  o.methods = methods;
  o.seeds = seeds;
  o.iterations = 300;
  o.episodes = 2;
  o.expert_episodes = 2;
  o.probe_epochs = 2;
  o.predictability_epochs = 2;
  return o;
}

// A cell whose process died mid-training (a session's end) continues from the training state
// it left, and ends exactly where the uninterrupted cell ended; a state that does not fit is
// reported and the cell starts over, to the same result.
TEST(Runner, ContinuesAnInterruptedCellFromItsTrainingState) {
  const std::string out = TempDir("continue");
  ExperimentOptions o = SmallGrid({"bc_oh"}, {1});
  std::vector<std::string> lines;
  ExperimentHooks hooks;
  hooks.demos = [](const std::string&, const std::string&, int64_t, uint64_t) { return Demos(4, 60); };
  hooks.log = [&](const std::string& line) { lines.push_back(line); };
  auto logged = [&](const std::string& part) {
    return std::any_of(lines.begin(), lines.end(),
                       [&](const std::string& l) { return l.find(part) != std::string::npos; });
  };
  const ExperimentSummary whole = RunExperiment(o, out, hooks);
  ASSERT_EQ(whole.ran, 1);
  EXPECT_FALSE(logged("resumed")) << "a fresh cell has no state to resume";
  const std::string dir = out + "/hopper/bc_oh/seed1";

  // The same cell's training, stopped after its report at iteration 100 of 300.
  il::TrainOptions t = il::ResolveTrainOptions("bc_oh", "", "hopper", o.iterations);
  DemoSource::Load(o.source).Apply(o.TransitionsFor("hopper"), &t);
  t.seed = 1;
  struct Stop {};
  std::remove((dir + "/result.json").c_str());
  EXPECT_THROW(il::Train(Demos(4, 60), t, dir + "/policy.ckpt",
                         [](const il::TrainProgress& p) {
                           if (p.iteration == 100) throw Stop{};
                         }),
               Stop);
  // --list and --status say how far it got and that a run continues from there.
  const auto before = GridStatus(o, out);
  ASSERT_EQ(before.size(), 1u);
  EXPECT_EQ(before[0].state, CellState::kLeft);
  EXPECT_NE(before[0].detail.find("training state at iteration 100 (a run continues from it)"),
            std::string::npos)
      << before[0].detail;
  lines.clear();
  const ExperimentSummary continued = RunExperiment(o, out, hooks);
  ASSERT_EQ(continued.ran, 1);
  EXPECT_TRUE(logged("hopper bc_oh seed 1 [0]: resumed its training after iteration 100 of 300"))
      << lines.size();
  EXPECT_DOUBLE_EQ(continued.cells[0].return_mean, whole.cells[0].return_mean);
  EXPECT_DOUBLE_EQ(continued.cells[0].test_bc, whole.cells[0].test_bc);
  EXPECT_EQ(continued.cells[0].checkpoints, whole.cells[0].checkpoints);
  // Its times are those of the whole cell, the interrupted process's training included.
  EXPECT_TRUE(std::isfinite(continued.cells[0].train_seconds) && continued.cells[0].train_seconds > 0);
  EXPECT_GE(continued.cells[0].cell_seconds, continued.cells[0].train_seconds);
  EXPECT_NEAR(continued.cells[0].train_iterations_per_s * continued.cells[0].train_seconds, 300, 1e-6);

  // A state that is not one: said so, and the cell is trained from the start.
  std::remove((dir + "/result.json").c_str());
  std::ofstream(il::TrainStatePath(dir + "/policy.ckpt"), std::ios::trunc) << "not a checkpoint";
  lines.clear();
  const ExperimentSummary restarted = RunExperiment(o, out, hooks);
  ASSERT_EQ(restarted.ran, 1);
  EXPECT_TRUE(logged("hopper bc_oh seed 1 [0]: not resumed, started over:")) << lines.size();
  EXPECT_DOUBLE_EQ(restarted.cells[0].return_mean, whole.cells[0].return_mean);
  std::filesystem::remove_all(out);
}

TEST(Runner, ResumesWithoutRedoingFinishedCells) {
  const std::string out = TempDir("resume");
  ExperimentOptions o = SmallGrid({"bc_so", "bc_oh"}, {0, 1});
  int demo_calls = 0;
  ExperimentHooks hooks;
  hooks.demos = [&](const std::string& robot, const std::string& expert, int64_t transitions, uint64_t) {
    ++demo_calls;
    EXPECT_EQ(robot, "hopper");
    EXPECT_EQ(expert, FindDataFile("experts/hopper/expert.ckpt"));  // the source's expert
    EXPECT_EQ(transitions, 20000);  // DESIGN §5 size, recorded as it is under the trajectory split
    return Demos(4, 60);
  };
  const ExperimentSummary first = RunExperiment(o, out, hooks);
  EXPECT_EQ(first.ran, 4);
  EXPECT_EQ(first.skipped, 0);
  EXPECT_EQ(first.failed, 0);
  ASSERT_EQ(first.cells.size(), 4u);
  EXPECT_EQ(first.cells[2].method, "bc_oh");
  EXPECT_EQ(first.cells[2].seed, 0);
  EXPECT_EQ(first.cells[0].checkpoints, 5);  // the paper's 5 averaged checkpoints, scaled
  EXPECT_EQ(first.cells[0].source, "smooth");
  EXPECT_EQ(first.cells[0].gemm_kernel, nn::Name(nn::ActiveGemmKernel()));  // provenance of the bits
  EXPECT_TRUE(std::isfinite(first.cells[0].action_predictability_equal_mse));
  EXPECT_GE(first.cells[0].predictability_episodes, 10);  // 5 checkpoints x 2 episodes, padded if short
  EXPECT_TRUE(FileExists(out + "/results.csv") && FileExists(out + "/results.md"));

  // Everything finished: nothing runs again and the records are the same.
  const ExperimentSummary second = RunExperiment(o, out, hooks);
  EXPECT_EQ(second.ran, 0);
  EXPECT_EQ(second.skipped, 4);
  EXPECT_EQ(ToJson(second.cells[1]), ToJson(first.cells[1]));

  // One cell lost: only it is redone (and deterministically so).
  std::remove((out + "/hopper/bc_oh/seed1/result.json").c_str());
  const ExperimentSummary third = RunExperiment(o, out, hooks);
  EXPECT_EQ(third.ran, 1);
  EXPECT_EQ(third.skipped, 3);
  EXPECT_DOUBLE_EQ(third.cells[3].return_mean, first.cells[3].return_mean);
  EXPECT_DOUBLE_EQ(third.cells[3].test_bc, first.cells[3].test_bc);
  EXPECT_EQ(demo_calls, 2);  // read only by a run with a cell of the robot to do

  o.methods = {"bc_oh", "nope"};
  EXPECT_THROW(RunExperiment(o, out, hooks), InvalidArgument);
  // The same directory under another source: its expert reference is refused, not mixed in.
  o.methods = {"bc_oh"};
  o.source = "paper";
  EXPECT_THROW(RunExperiment(o, out, hooks), InvalidArgument);
  o.source = "smooth";

  // A DAgger cell: the expert labels exactly its queries on top of the offline windows.
  const std::string dagger_yaml = out + "/dagger.yaml";
  std::ofstream(dagger_yaml) << "dagger: {learner: bc_oh, rounds: 2, round_iterations: 20}\n";
  o.methods = {"dagger_7"};
  o.seeds = {0};
  o.dagger_config = dagger_yaml;
  const ExperimentSummary d = RunExperiment(o, out, hooks);
  EXPECT_EQ(d.ran, 1);
  // Its report keeps the offline cells the first grid left in the directory, after its own.
  ASSERT_EQ(d.cells.size(), 5u);
  EXPECT_EQ(d.cells[0].method, "dagger_7");
  EXPECT_EQ(d.cells[1].method, "bc_oh");
  EXPECT_EQ(d.cells[4].method, "bc_so");
  const std::string csv = ReadFile(out + "/results.csv");
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 6) << csv;
  EXPECT_TRUE(std::isfinite(d.cells[0].return_mean));
  EXPECT_TRUE(FileExists(out + "/hopper/dagger_7/seed0/round2.ckpt"));
}

// Two DAgger budgets of one seed train the same round 0: the second cell starts from the
// first one's state (the same run, by its run id) and ends exactly where it ends alone.
TEST(Runner, DaggerCellsOfOneSeedShareRoundZero) {
  ExperimentHooks hooks;
  hooks.demos = [](const std::string&, const std::string&, int64_t, uint64_t) { return Demos(4, 60); };
  std::vector<std::string> lines;
  hooks.log = [&](const std::string& line) { lines.push_back(line); };
  const std::string both = TempDir("dagger_share"), alone = TempDir("dagger_alone");
  const std::string yaml = both + "/dagger.yaml";
  std::ofstream(yaml) << "dagger: {learner: bc_oh, rounds: 1, round_iterations: 10}\n";
  ExperimentOptions o = SmallGrid({"dagger_5", "dagger_9"}, {0});
  o.dagger_config = yaml;
  o.jobs = 1;
  const ExperimentSummary s = RunExperiment(o, both, hooks);
  ASSERT_EQ(s.ran, 2);
  const auto run_id = [](const std::string& path) {
    return YAML::Load(nn::Checkpoint::Load(path).metadata)["extra"]["run_id"].as<std::string>();
  };
  const std::string first = both + "/hopper/dagger_5/seed0/round0.ckpt";
  const std::string second = both + "/hopper/dagger_9/seed0/round0.ckpt";
  EXPECT_EQ(run_id(second), run_id(first));
  EXPECT_EQ(std::count_if(lines.begin(), lines.end(),
                          [](const std::string& l) {
                            return l.find("round 0 starts from the state of dagger_5 seed0") !=
                                   std::string::npos;
                          }),
            1);
  // Alone, the second budget trains its round 0 itself: another run, the same numbers.
  o.methods = {"dagger_9"};
  const ExperimentSummary a = RunExperiment(o, alone, hooks);
  ASSERT_EQ(a.ran, 1);
  EXPECT_NE(run_id(alone + "/hopper/dagger_9/seed0/round0.ckpt"), run_id(second));
  EXPECT_DOUBLE_EQ(a.cells[0].return_mean, s.cells[1].return_mean);
  EXPECT_DOUBLE_EQ(a.cells[0].action_predictability_equal_mse, s.cells[1].action_predictability_equal_mse);
  EXPECT_DOUBLE_EQ(a.cells[0].probe_prev_from_embedding_and_action,
                   s.cells[1].probe_prev_from_embedding_and_action);
  // Another seed shares nothing.
  lines.clear();
  o.methods = {"dagger_5", "dagger_9"};
  o.seeds = {1};
  RunExperiment(o, both, hooks);
  EXPECT_NE(run_id(both + "/hopper/dagger_9/seed1/round0.ckpt"), run_id(first));
  EXPECT_EQ(run_id(both + "/hopper/dagger_9/seed1/round0.ckpt"),
            run_id(both + "/hopper/dagger_5/seed1/round0.ckpt"));
}

// Under a window-split source (`paper`), a DAgger cell's round 0 is by default its learner's
// offline cell: the same windows of the same recording, the same options and seed, hence the
// same policy bit for bit. dagger_start: episodes trains it on the first whole episodes instead.
TEST(Runner, DaggerRoundZeroIsTheOfflineCellOfItsLearner) {
  ExperimentHooks hooks;
  hooks.demos = [](const std::string&, const std::string&, int64_t, uint64_t) { return Demos(20, 60); };
  const std::string out = TempDir("dagger_windows");
  const std::string yaml = out + "/dagger.yaml";
  std::ofstream(yaml) << "dagger: {learner: bc_oh, rounds: 1, round_iterations: 10}\n";
  ExperimentOptions o = SmallGrid({"bc_oh", "dagger_5"}, {0});
  o.source = "paper";
  o.transitions = {200};  // training windows, of the 20 x 59 the hook's recording holds
  o.dagger_config = yaml;
  o.jobs = 1;
  const ExperimentSummary s = RunExperiment(o, out, hooks);
  ASSERT_EQ(s.ran, 2);
  const auto params = [](const std::string& path) {
    const auto policy = il::Policy::Load(path);
    std::vector<nn::Mat> p;
    for (const auto& param : policy->model().Params()) p.push_back(*param.value);
    return p;
  };
  const std::vector<nn::Mat> offline = params(out + "/hopper/bc_oh/seed0/policy.ckpt");
  EXPECT_EQ(params(out + "/hopper/dagger_5/seed0/round0.ckpt"), offline);
  const auto dagger_cell = [](const ExperimentSummary& summary) {
    for (const CellResult& c : summary.cells) {
      if (c.method == "dagger_5") return c;
    }
    return CellResult{};
  };
  EXPECT_EQ(dagger_cell(s).dagger_start, "windows");
  EXPECT_EQ(s.cells[0].method == "bc_oh" ? s.cells[0].dagger_start : s.cells[1].dagger_start, "");

  const std::string whole = TempDir("dagger_episodes");
  o.methods = {"dagger_5"};
  o.dagger_start = DaggerStart::kEpisodes;  // 4 of the 20 episodes hold the 200 transitions
  const ExperimentSummary e = RunExperiment(o, whole, hooks);
  ASSERT_EQ(e.ran, 1);
  EXPECT_EQ(dagger_cell(e).dagger_start, "episodes");
  EXPECT_NE(params(whole + "/hopper/dagger_5/seed0/round0.ckpt"), offline);
  std::filesystem::remove_all(out);
  std::filesystem::remove_all(whole);
}

// expert_repeats measures the expert's predictability that many times: a grid started with it
// writes them into the reference, and a reference made with one measurement gets the rest
// added (its own first) when the grid is prepared again, without touching finished cells.
TEST(Runner, AddsTheExpertsRepeatedMeasurementsToItsReference) {
  ExperimentHooks hooks;
  hooks.demos = [&](const std::string&, const std::string&, int64_t, uint64_t) { return Demos(4, 60); };
  ExperimentOptions o = SmallGrid({"bc_oh"}, {0});
  const std::string once = TempDir("repeats_once");
  RunExperiment(o, once, hooks);
  const ExpertReference one = ExpertFromJson(ReadFile(once + "/hopper/expert.json"), "one");
  EXPECT_TRUE(one.action_predictability_equal_repeats.empty());
  const std::string cell = ReadFile(once + "/hopper/bc_oh/seed0/result.json");

  o.expert_repeats = 3;
  CellSelection prepare;
  prepare.prepare_only = true;
  RunExperiment(o, once, hooks, prepare);
  const ExpertReference upgraded = ExpertFromJson(ReadFile(once + "/hopper/expert.json"), "upgraded");
  ASSERT_EQ(upgraded.action_predictability_equal_repeats.size(), 3u);
  const std::vector<double>& m = upgraded.action_predictability_equal_repeats;
  EXPECT_DOUBLE_EQ(m[0], one.action_predictability_equal_mse);
  EXPECT_NE(m[1], m[0]);  // other episodes, another regressor seed
  // Their mean, as the JSON record keeps it (10 significant digits).
  EXPECT_NEAR(upgraded.action_predictability_equal_mse, (m[0] + m[1] + m[2]) / 3,
              1e-9 * upgraded.action_predictability_equal_mse);
  EXPECT_DOUBLE_EQ(upgraded.return_mean, one.return_mean);
  EXPECT_EQ(ReadFile(once + "/hopper/bc_oh/seed0/result.json"), cell);

  // The same three from a grid that starts with them.
  const std::string fresh = TempDir("repeats_fresh");
  RunExperiment(o, fresh, hooks);
  EXPECT_EQ(
      ExpertFromJson(ReadFile(fresh + "/hopper/expert.json"), "fresh").action_predictability_equal_repeats,
      m);
  // Fewer asked for than there are: the reference stays as it is.
  o.expert_repeats = 2;
  RunExperiment(o, fresh, hooks, prepare);
  EXPECT_EQ(
      ExpertFromJson(ReadFile(fresh + "/hopper/expert.json"), "kept").action_predictability_equal_repeats, m);
  o.expert_repeats = 0;
  EXPECT_THROW(RunExperiment(o, fresh, hooks), InvalidArgument);
}

// The configurations are read once, when the grid starts: a config broken while the grid runs
// (here, while its demonstrations are read) does not reach its cells, and a grid started on
// the broken config fails before it reads any demonstrations.
TEST(Runner, ReadsItsConfigurationsOnceBeforeTheDemonstrations) {
  const std::string out = TempDir("configs");
  ExperimentOptions o = SmallGrid({"dagger_5"}, {0});
  const std::string yaml = out + "/dagger.yaml";
  std::ofstream(yaml) << "dagger: {learner: bc_oh, rounds: 1, round_iterations: 10}\n";
  o.dagger_config = yaml;
  int demo_calls = 0;
  ExperimentHooks hooks;
  hooks.demos = [&](const std::string&, const std::string&, int64_t, uint64_t) {
    ++demo_calls;
    std::ofstream(yaml) << "dagger: {learner: bc_oh, no_such_key: 1}\n";
    return Demos(4, 60);
  };
  const ExperimentSummary s = RunExperiment(o, out, hooks);
  EXPECT_EQ(s.ran, 1);
  EXPECT_EQ(s.failed, 0);
  EXPECT_EQ(demo_calls, 1);
  o.seeds = {1};
  try {
    RunExperiment(o, out, hooks);
    ADD_FAILURE() << "a grid on a broken config ran";
  } catch (const InvalidArgument& e) {
    EXPECT_NE(std::string(e.what()).find("no_such_key"), std::string::npos) << e.what();
  }
  EXPECT_EQ(demo_calls, 1);
}

// A cell the trainer would refuse as it starts fails the grid before any demonstrations
// are recorded: a batch larger than the window split's training set, CCIL on Ant.
TEST(Runner, RefusesAnUntrainableCellBeforeTheDemonstrations) {
  const std::string out = TempDir("untrainable");
  ExperimentOptions o = SmallGrid({"bc_oh"}, {0});
  o.source = "paper";    // the window split: the training set is experiment.transitions windows
  o.transitions = {32};  // fewer than bc_oh's batch of 64
  int demo_calls = 0;
  ExperimentHooks hooks;
  hooks.demos = [&](const std::string&, const std::string&, int64_t, uint64_t) {
    ++demo_calls;
    return Demos(4, 60);
  };
  auto refused = [&](const std::string& part) {
    try {
      RunExperiment(o, out, hooks);
      ADD_FAILURE() << "the grid ran; expected it to be refused with '" << part << "'";
    } catch (const InvalidArgument& e) {
      EXPECT_NE(std::string(e.what()).find(part), std::string::npos) << e.what();
    }
  };
  refused("bc_oh on hopper: only 32 training windows for a batch of 64");
  o.robots = {"ant"};
  o.methods = {"ccil"};
  o.transitions = {};
  refused("ccil: not run on ant");
  EXPECT_EQ(demo_calls, 0);
}

}  // namespace
}  // namespace copycat::experiment
