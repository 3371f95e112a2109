// The methods after FCA (docs/methods.md): each one's special part against a hand computation.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "copycat/il/fca.h"
#include "copycat/il/keyframe.h"
#include "copycat/nn/loss.h"

namespace copycat::il {
namespace {

// ---- keyframe -------------------------------------------------------------------------

TEST(Keyframe, ThresholdUpweightsWhatIsAboveTheTopFractionsValue) {
  // 20 samples, top 10%: tau is the 2nd largest APE (5.0); only what is above it (9.0) gets 5.
  std::vector<double> ape = {0.1, 5.0, 0.3, 2.0, 0.2, 0.05, 0.4, 0.6, 0.7, 0.8,
                             9.0, 0.9, 1.0, 1.1, 1.2, 1.3,  1.4, 1.5, 1.6, 1.7};
  const std::vector<double> w = ThresholdWeights(ape, 0.1, 5.0);
  ASSERT_EQ(w.size(), ape.size());
  for (size_t i = 0; i < w.size(); ++i) EXPECT_EQ(w[i], i == 10 ? 5.0 : 1.0) << i;
  // 30% of 10 samples: tau = the 3rd largest (8), so 9 and 10 are upweighted.
  const std::vector<double> w2 = ThresholdWeights({1, 2, 3, 4, 5, 6, 7, 8, 9, 10}, 0.3, 5.0);
  EXPECT_EQ(w2, (std::vector<double>{1, 1, 1, 1, 1, 1, 1, 1, 5, 5}));
  // Fewer samples than one tenth: nothing is upweighted.
  EXPECT_EQ(ThresholdWeights({3, 1, 2}, 0.1, 5.0), (std::vector<double>{1, 1, 1}));
}

TEST(Keyframe, SoftmaxWeightsAreNTimesTheBatchSoftmax) {
  nn::Mat w;
  SoftmaxBatchWeights({0.0, std::log(2.0), std::log(3.0)}, 1.0, &w);
  ASSERT_EQ(w.cols(), 3);
  EXPECT_NEAR(w(0, 0), 3.0 * 1 / 6, 1e-6);
  EXPECT_NEAR(w(0, 1), 3.0 * 2 / 6, 1e-6);
  EXPECT_NEAR(w(0, 2), 3.0 * 3 / 6, 1e-6);
  // A temperature of 2 halves the logits; large values do not overflow.
  SoftmaxBatchWeights({1000.0, 1000.0 + 2 * std::log(3.0)}, 2.0, &w);
  EXPECT_NEAR(w(0, 0), 2.0 * 1 / 4, 1e-6);
  EXPECT_NEAR(w(0, 1), 2.0 * 3 / 4, 1e-6);
}

TEST(Keyframe, LaggedActionsComeFromTheWindowsEpisodeEdgePadded) {
  data::DemoSet s;
  for (int e = 0; e < 2; ++e) {
    data::Episode ep;
    ep.positions.setZero(1, 6);
    ep.full.setZero(1, 6);
    ep.rewards.setZero(6);
    ep.actions.resize(1, 6);
    for (int t = 0; t < 6; ++t) ep.actions(0, t) = 10 * e + t;  // a_t = 10 e + t
    s.episodes.push_back(ep);
  }
  const data::Windows w = data::MakeWindows(s, {0, 1}, 2);
  nn::Mat x, y;
  LaggedActions(s, w, 4, &x, &y);
  for (int k = 0; k < w.size(); ++k) {
    const int e = w.episode[k], t = w.step[k];
    EXPECT_EQ(y(0, k), 10 * e + t);
    for (int l = 1; l <= 4; ++l)
      EXPECT_EQ(x(l - 1, k), 10 * e + std::max(t - l, 0)) << "t " << t << " lag " << l;
  }
}

TEST(Keyframe, ApeIsSmallForPredictableActionsAndLargeAtAChangepoint) {
  // a_t = sin(0.2 t) except one jump per episode: the APE model predicts the smooth part
  // from the lags, so the jump's sample has by far the largest error.
  data::DemoSet s;
  for (int e = 0; e < 8; ++e) {
    data::Episode ep;
    ep.positions.setZero(1, 60);
    ep.full.setZero(1, 60);
    ep.rewards.setZero(60);
    ep.actions.resize(1, 60);
    for (int t = 0; t < 60; ++t) ep.actions(0, t) = std::sin(0.2 * t + e) + (t == 30 ? 3.0 : 0.0);
    s.episodes.push_back(ep);
  }
  const data::Windows w = data::MakeWindows(s, {0, 1, 2, 3, 4, 5, 6, 7}, 2);
  KeyframeOptions o;
  o.epochs = 200;
  o.batch = 64;
  const std::vector<double> ape = ActionPredictionErrors(s, w, o);
  ASSERT_EQ(static_cast<int>(ape.size()), w.size());
  double at_jump = 0, elsewhere = 0;
  int n_else = 0;
  for (int k = 0; k < w.size(); ++k) {
    if (w.step[k] == 30) {
      at_jump += ape[k] / 8;
    } else if (w.step[k] > 40) {  // well after the jump left the 9 lags
      elsewhere += ape[k];
      ++n_else;
    }
  }
  elsewhere /= n_else;
  EXPECT_GT(at_jump, 1.0);
  EXPECT_LT(elsewhere, 0.1 * at_jump);
}

TEST(Keyframe, WeightedLossAndGradientByHand) {
  nn::Mat pred(2, 3), target(2, 3), w(1, 3), grad;
  pred << 1, 2, 3, 4, 5, 6;
  target << 0, 2, 1, 4, 5, 3;
  w << 5, 1, 0.5;
  // per-sample errors: 1, 0, 4 + 9 = 13; weighted mean (5 + 0 + 6.5) / 3
  EXPECT_NEAR(nn::WeightedSquaredErrorLoss(pred, target, w, &grad), 11.5 / 3, 1e-6);
  EXPECT_NEAR(grad(0, 0), 2 * 5 * 1 / 3.0, 1e-6);
  EXPECT_NEAR(grad(0, 2), 2 * 0.5 * 2 / 3.0, 1e-6);
  EXPECT_NEAR(grad(1, 2), 2 * 0.5 * 3 / 3.0, 1e-6);
  w.setOnes();
  EXPECT_NEAR(nn::WeightedSquaredErrorLoss(pred, target, w), nn::SquaredErrorLoss(pred, target), 1e-6);
  // In the model: weights of 1 are the unweighted BC loss; weights of 2 double it.
  FcaOptions fo;
  fo.bottleneck = fo.adversary = false;
  fo.width = 16;
  fo.embedding = 4;
  FcaModel m(4, 2, fo, 3, 2);
  nn::Mat obs = nn::Mat::Random(4, 3), act = nn::Mat::Random(2, 3), prev = nn::Mat::Random(2, 3);
  const double plain = m.Evaluate(obs, act, prev).bc;
  EXPECT_NEAR(m.Evaluate(obs, act, prev, &w).bc, plain, 1e-5);
  nn::Mat two = nn::Mat::Constant(1, 3, 2);
  EXPECT_NEAR(m.Evaluate(obs, act, prev, &two).bc, 2 * plain, 1e-5);
}

}  // namespace
}  // namespace copycat::il
