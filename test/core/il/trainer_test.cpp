#include "copycat/il/trainer.h"

#include <gtest/gtest.h>

#include <cstdio>
#include <set>

#include "copycat/data/windows.h"
#include "copycat/eval/predictability.h"

namespace copycat::il {
namespace {

// A synthetic demonstration set: obs_t encodes (t, episode), a_t is a smooth function of them.
data::DemoSet Synthetic(int episodes, int length) {
  data::DemoSet s;
  s.env.robot = "hopper";
  for (int e = 0; e < episodes; ++e) {
    data::Episode ep;
    ep.positions.resize(5, length);
    ep.full.resize(11, length);
    ep.actions.resize(3, length);
    ep.rewards.setZero(length);
    for (int t = 0; t < length; ++t) {
      ep.positions.col(t) << 0.1 * t, e, std::sin(t), std::cos(0.7 * t), 0.05 * t * e;
      ep.full.col(t).setConstant(t);
      for (int i = 0; i < 3; ++i) ep.actions(i, t) = std::sin(0.3 * t + i + e);
    }
    s.episodes.push_back(ep);
  }
  return s;
}

TEST(Windows, NeverCrossEpisodeBoundaries) {
  const data::DemoSet s = Synthetic(3, 10);
  const data::Windows w = data::MakeWindows(s, {0, 1, 2}, 3);
  EXPECT_EQ(w.size(), 3 * (10 - 2));
  for (int k = 0; k < w.size(); ++k) {
    const auto& ep = s.episodes[w.episode[k]];
    const int t = w.step[k];
    ASSERT_GE(t, 2);
    for (int h = 0; h < 3; ++h) {
      EXPECT_EQ(w.obs.block(h * 5, k, 5, 1), ep.positions.col(t - 2 + h).cast<float>()) << k;
    }
    EXPECT_EQ(w.act.col(k), ep.actions.col(t).cast<float>());
    EXPECT_EQ(w.prev_act.col(k), ep.actions.col(t - 1).cast<float>());
  }
  // History 1 still needs a previous action: windows start at t = 1.
  EXPECT_EQ(data::MakeWindows(s, {0}, 1).size(), 9);
}

TEST(Split, NoTrajectoryIsInBothSplits) {
  for (int n : {2, 5, 11, 50}) {
    const data::Split sp = data::SplitByTrajectory(n, 0.2, 7);
    std::set<int> train(sp.train.begin(), sp.train.end());
    for (int e : sp.test) EXPECT_EQ(train.count(e), 0u);
    EXPECT_EQ(sp.train.size() + sp.test.size(), static_cast<size_t>(n));
    EXPECT_GE(sp.test.size(), 1u);
    EXPECT_GE(sp.train.size(), 1u);
  }
  EXPECT_EQ(data::SplitByTrajectory(10, 0.2, 1).test, data::SplitByTrajectory(10, 0.2, 1).test);
}

TEST(HistoryWindow, EdgePadsAtTheStartAndShifts) {
  HistoryWindow w(3, 2);
  const double a[2] = {1, 2}, b[2] = {3, 4};
  w.Reset(a);
  EXPECT_EQ(w.window()(0, 0), 1);
  EXPECT_EQ(w.window()(4, 0), 1);
  w.Push(b);
  EXPECT_EQ(w.window()(0, 0), 1);  // oldest
  EXPECT_EQ(w.window()(4, 0), 3);  // newest
  EXPECT_EQ(w.window()(5, 0), 4);
}

class EveryMethod : public ::testing::TestWithParam<std::string> {};

TEST_P(EveryMethod, OverfitsATinyDataset) {
  const data::DemoSet s = Synthetic(4, 12);
  TrainOptions o;
  o.method = GetParam();
  o.model.width = 32;
  o.model.embedding = 8;
  o.model.adam_ef.lr = 2e-3;
  o.model.adam_d.lr = 2e-3;
  o.model.alpha = 0.1;
  o.iterations = 2000;
  o.batch = 16;
  o.test_fraction = 0;
  o.report_every = 500;
  o.keep_from = 1500;
  o.lr_milestones = {1800};
  const std::string out = ::testing::TempDir() + "/tiny_" + GetParam() + ".ckpt";
  const TrainResult r = Train(s, o, out);
  EXPECT_EQ(r.kept.size(), 2u);  // 1500 and the final one
  // Evaluation-mode squared error on every window vs predicting the mean action.
  auto policy = Policy::Load(out);
  EXPECT_EQ(policy->info().method, GetParam());
  const data::Windows w = data::MakeWindows(s, {0, 1, 2, 3}, 2);
  const nn::Mat pred = policy->Act(w.obs);
  const double fit = (pred - w.act).squaredNorm() / w.size();
  const double baseline = (w.act.colwise() - w.act.rowwise().mean()).squaredNorm() / w.size();
  EXPECT_LT(fit, 0.1 * baseline) << GetParam() << ": " << fit << " vs constant " << baseline;
  for (const auto& p : r.kept) std::remove(p.c_str());
}

INSTANTIATE_TEST_SUITE_P(AllMethods, EveryMethod, ::testing::ValuesIn(MethodNames()));

TEST(Methods, UnknownMethodListsTheKnownOnes) {
  FcaOptions o;
  try {
    ApplyMethod("gail", &o);
    FAIL();
  } catch (const InvalidArgument& e) {
    EXPECT_NE(std::string(e.what()).find("fca_no_tca"), std::string::npos);
  }
}

TEST(ActionPredictability, CopiedActionsArePredictableRandomOnesAreNot) {
  Rng rng(5);
  std::vector<Eigen::MatrixXd> copy, noise;
  for (int e = 0; e < 10; ++e) {
    // Slowly varying actions: a_t = a_{t-1} + small steps (almost a copy of the past).
    Eigen::MatrixXd smooth(2, 200), iid(2, 200);
    smooth.col(0) << rng.Uniform(-1, 1), rng.Uniform(-1, 1);
    for (int t = 1; t < 200; ++t) {
      smooth.col(t) = smooth.col(t - 1) + 0.01 * Eigen::Vector2d(rng.Uniform(-1, 1), rng.Uniform(-1, 1));
    }
    for (int i = 0; i < iid.size(); ++i) iid.data()[i] = rng.Uniform(-1, 1);
    copy.push_back(smooth);
    noise.push_back(iid);
  }
  eval::PredictabilityOptions o;
  o.epochs = 300;  // the authors train 300 epochs
  o.batch = 256;
  const double smooth_mse = eval::ActionPredictabilityMse(copy, o);
  const double iid_mse = eval::ActionPredictabilityMse(noise, o);
  // i.i.d. uniform(-1, 1) in 2 dims cannot be predicted: the best is the mean, MSE = 2/3.
  EXPECT_NEAR(iid_mse, 2.0 / 3.0, 0.12);
  EXPECT_LT(smooth_mse, 0.05 * iid_mse) << smooth_mse << " vs " << iid_mse;
  EXPECT_THROW(eval::ActionPredictabilityMse({copy[0]}, o), InvalidArgument);
}

}  // namespace
}  // namespace copycat::il
