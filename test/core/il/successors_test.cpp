// The methods after FCA (docs/methods.md): each one's special part against a hand computation.
#include <gtest/gtest.h>

#include <Eigen/LU>
#include <algorithm>
#include <cmath>
#include <functional>
#include <map>
#include <string>
#include <vector>

#include "copycat/common/check.h"
#include "copycat/common/rng.h"
#include "copycat/il/ccil.h"
#include "copycat/il/fca.h"
#include "copycat/il/keyframe.h"
#include "copycat/il/policy.h"
#include "copycat/nn/hscic.h"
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

// Episodes of one action dimension a_t = action(e, t) (observations all zero).
data::DemoSet ActionDemos(int episodes, int length, const std::function<double(int, int)>& action) {
  data::DemoSet s;
  for (int e = 0; e < episodes; ++e) {
    data::Episode ep;
    ep.positions.setZero(1, length);
    ep.full.setZero(1, length);
    ep.rewards.setZero(length);
    ep.actions.resize(1, length);
    for (int t = 0; t < length; ++t) ep.actions(0, t) = action(e, t);
    s.episodes.push_back(ep);
  }
  return s;
}

TEST(Keyframe, LaggedActionsComeFromTheWindowsEpisodeEdgePadded) {
  const data::DemoSet s = ActionDemos(2, 6, [](int e, int t) { return 10 * e + t; });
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
  const data::DemoSet s =
      ActionDemos(8, 60, [](int e, int t) { return std::sin(0.2 * t + e) + (t == 30 ? 3.0 : 0.0); });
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

// ---- palr -----------------------------------------------------------------------------

// HSCIC written out as the note defines it, loop by loop, in double.
double NaiveHscic(const Eigen::MatrixXd& x, const Eigen::MatrixXd& y, const Eigen::MatrixXd& z, double sigma2,
                  double lambda) {
  const int n = static_cast<int>(x.cols());
  auto kernel = [&](const Eigen::MatrixXd& u) {
    Eigen::MatrixXd k(n, n);
    for (int a = 0; a < n; ++a)
      for (int b = 0; b < n; ++b) k(a, b) = std::exp(-(u.col(a) - u.col(b)).squaredNorm() / sigma2);
    return k;
  };
  const Eigen::MatrixXd kx = kernel(x), ky = kernel(y), kz = kernel(z);
  const Eigen::MatrixXd a = kz + lambda * n * Eigen::MatrixXd::Identity(n, n);
  const Eigen::MatrixXd w = a.inverse() * kz;
  double sum = 0;
  for (int i = 0; i < n; ++i) {
    const Eigen::VectorXd wi = w.col(i);
    const Eigen::VectorXd kxw = kx * wi, kyw = ky * wi;
    double t1 = 0, t2 = 0;
    for (int a = 0; a < n; ++a) {
      t2 += wi(a) * kxw(a) * kyw(a);
      for (int b = 0; b < n; ++b) t1 += wi(a) * kx(a, b) * ky(a, b) * wi(b);
    }
    sum += t1 - 2 * t2 + wi.dot(kxw) * wi.dot(kyw);
  }
  return sum / n;
}

TEST(Palr, HscicMatchesTheDefinitionTermByTerm) {
  Rng rng(4);
  for (int n : {2, 5, 16}) {
    nn::Mat x(3, n), y(2, n), z(2, n);
    for (auto* m : {&x, &y, &z})
      for (Eigen::Index i = 0; i < m->size(); ++i) m->data()[i] = static_cast<float>(rng.Uniform(-1, 1));
    for (double lambda : {1e-5, 1e-2}) {
      nn::HscicOptions o;
      o.lambda = lambda;
      const double naive = NaiveHscic(x.cast<double>(), y.cast<double>(), z.cast<double>(), 1.0, lambda);
      EXPECT_NEAR(nn::Hscic(x, y, z, o), naive, 1e-9 + 1e-7 * std::abs(naive)) << "n " << n;
    }
  }
}

// A batch drawn with replacement repeats samples. Merged (the default), they are computed once
// with their counts: the same value as the definition on the whole batch, the same gradient
// as without merging, and equal gradients for the repeats of a sample. A batch without repeats
// takes the unmerged steps exactly.
TEST(Palr, RepeatedSamplesAreMergedWithoutChangingTheEstimate) {
  Rng rng(12);
  const int distinct = 7;
  nn::Mat xd(3, distinct), yd(2, distinct), zd(2, distinct);
  for (auto* m : {&xd, &yd, &zd})
    for (Eigen::Index i = 0; i < m->size(); ++i) m->data()[i] = static_cast<float>(rng.Uniform(-1, 1));
  // Sample 2 three times, 0, 4 and 6 twice, 1, 3 and 5 once; repeats apart and side by side.
  const std::vector<int> pick = {2, 0, 4, 2, 1, 6, 6, 3, 0, 5, 4, 2};
  const int n = static_cast<int>(pick.size());
  nn::Mat x(3, n), y(2, n), z(2, n);
  for (int j = 0; j < n; ++j) {
    x.col(j) = xd.col(pick[j]);
    y.col(j) = yd.col(pick[j]);
    z.col(j) = zd.col(pick[j]);
  }
  for (bool double_precision : {true, false}) {
    for (double lambda : {1e-5, 1e-2}) {
      nn::HscicOptions merged, whole;
      merged.lambda = whole.lambda = lambda;
      merged.double_precision = whole.double_precision = double_precision;
      whole.merge_repeats = false;
      nn::Mat gm, gw;
      const double vm = nn::Hscic(x, y, z, merged, &gm, 2.0), vw = nn::Hscic(x, y, z, whole, &gw, 2.0);
      const double naive = NaiveHscic(x.cast<double>(), y.cast<double>(), z.cast<double>(), 1.0, lambda);
      const double tol = double_precision ? 1e-7 : 1e-3;
      EXPECT_NEAR(vm, naive, 1e-9 + tol * std::abs(naive)) << "lambda " << lambda;
      EXPECT_NEAR(vw, naive, 1e-9 + tol * std::abs(naive)) << "lambda " << lambda;
      ASSERT_EQ(gm.rows(), 3);
      ASSERT_EQ(gm.cols(), n);
      EXPECT_GT(gw.norm(), 0);
      EXPECT_LT((gm - gw).norm(), tol * gw.norm()) << "lambda " << lambda;
      for (int j = 0; j < n; ++j) {
        for (int k = 0; k < n; ++k) {
          if (pick[j] == pick[k]) {
            EXPECT_EQ(gm.col(j), gm.col(k)) << j << " " << k;
          }
        }
      }
    }
  }
  // Without repeats: the same bits either way.
  nn::HscicOptions merged, whole;
  whole.merge_repeats = false;
  nn::Mat gm, gw;
  EXPECT_EQ(nn::Hscic(xd, yd, zd, merged, &gm), nn::Hscic(xd, yd, zd, whole, &gw));
  EXPECT_EQ(gm, gw);
  // Equal in a_{t-1} and a_t but not in the embedding: not a repeat.
  nn::Mat x2 = x;
  x2(0, 3) += 0.5f;  // column 3 was sample 2, as columns 0 and 11
  const double v2 = nn::Hscic(x2, y, z, merged);
  EXPECT_NEAR(v2, NaiveHscic(x2.cast<double>(), y.cast<double>(), z.cast<double>(), 1.0, 1e-5),
              1e-9 + 1e-7 * std::abs(v2));
}

// PALR's code runs the penalty in float32: on a batch like a training batch (256 samples of
// a 16-d embedding, a_{t-1} correlated with a_t), single precision keeps the value to 1e-4
// and the gradient's direction and size to 1e-2 of double precision's.
TEST(Palr, SinglePrecisionAgreesWithDoublePrecision) {
  Rng rng(6);
  const int n = 256;
  nn::Mat x(16, n), y(3, n), z(3, n);
  for (int j = 0; j < n; ++j) {
    for (int i = 0; i < 3; ++i) {
      z(i, j) = static_cast<float>(rng.Normal());
      y(i, j) = static_cast<float>(0.8 * z(i, j) + 0.6 * rng.Normal());
    }
    for (int i = 0; i < 16; ++i) x(i, j) = static_cast<float>(0.2 * (y(i % 3, j) + rng.Normal()));
  }
  nn::HscicOptions d, f;
  f.double_precision = false;
  nn::Mat gd, gf;
  const double vd = nn::Hscic(x, y, z, d, &gd, 10.0), vf = nn::Hscic(x, y, z, f, &gf, 10.0);
  EXPECT_GT(vd, 0);
  EXPECT_NEAR(vf, vd, 1e-4 * vd);
  EXPECT_LT((gf - gd).norm(), 1e-2 * gd.norm()) << gd.norm();
}

TEST(Palr, ThePenaltyIsSmallWhenXIsAFunctionOfZAndLargeWhenOfY) {
  // X = f(a_t) carries nothing about a_{t-1} beyond a_t; X = a_{t-1} carries it all.
  Rng rng(8);
  const int n = 64;
  nn::Mat y(1, n), z(1, n);
  for (int j = 0; j < n; ++j) {
    y(0, j) = static_cast<float>(rng.Uniform(-1.5, 1.5));
    z(0, j) = static_cast<float>(rng.Uniform(-1.5, 1.5));
  }
  nn::HscicOptions o;
  const double of_z = nn::Hscic(2 * z, y, z, o), of_y = nn::Hscic(2 * y, y, z, o);
  EXPECT_LT(of_z, 0.2 * of_y) << of_z << " vs " << of_y;
}

TEST(Palr, ThePenaltyEntersTheObjectiveWithItsWeightOnStandardisedActions) {
  FcaOptions fo;
  fo.bottleneck = fo.adversary = false;
  fo.width = 16;
  fo.embedding = 4;
  fo.hscic_weight = 10;
  FcaModel m(4, 2, fo, 3, 2);
  nn::Mat mean(2, 1), std(2, 1);
  mean << 0.5, -1;
  std << 2, 0.5;
  m.SetActionStatistics(mean, std);
  const nn::Mat obs = nn::Mat::Random(4, 12), act = nn::Mat::Random(2, 12), prev = nn::Mat::Random(2, 12);
  const FcaLosses l = m.Evaluate(obs, act, prev);
  const nn::Mat e = m.encoder().Forward(obs, nn::Mode::kTrain);
  const nn::Mat za = (act.colwise() - mean.col(0)).array().colwise() / std.col(0).array();
  const nn::Mat zp = (prev.colwise() - mean.col(0)).array().colwise() / std.col(0).array();
  EXPECT_NEAR(l.penalty, nn::Hscic(e, zp, za, nn::HscicOptions{}), 1e-6);
  EXPECT_GT(l.penalty, 0);
  EXPECT_NEAR(l.total, l.bc + 10 * l.penalty, 1e-5);
  // hscic_double: false reaches the estimate.
  FcaOptions single = fo;
  single.hscic_double = false;
  FcaModel ms(4, 2, single, 3, 2);
  ms.SetActionStatistics(mean, std);
  nn::HscicOptions ho;
  ho.double_precision = false;
  const double single_penalty = ms.Evaluate(obs, act, prev).penalty;
  EXPECT_EQ(single_penalty, nn::Hscic(e, zp, za, ho));
  EXPECT_NE(single_penalty, l.penalty);  // the two precisions round differently
  nn::Mat bad(2, 1);
  bad << 1, 0;
  EXPECT_THROW(m.SetActionStatistics(mean, bad), InvalidArgument);
}

// ---- rap ------------------------------------------------------------------------------

FcaOptions RapOptions() {
  FcaOptions o;
  o.bottleneck = o.adversary = false;
  o.residual_branches = true;
  o.width = 16;
  o.embedding = 4;
  o.encoder_depth = 2;
  return o;
}

std::map<std::string, nn::Mat> Grads(FcaModel& m) {
  std::map<std::string, nn::Mat> g;
  for (const nn::Param& p : m.Params()) g[p.name] = *p.grad;
  return g;
}

TEST(Rap, NoGradientReachesTheMemoryBranchFromThePolicyLoss) {
  FcaModel m(6, 2, RapOptions(), 5, 2);
  // Multiples of 1/64 and a shift of 1/2: the shifted difference is bit-identical in float.
  auto grid = [](nn::Mat x) { return nn::Mat((x * 64).array().round() / 64); };
  const nn::Mat obs = nn::Mat::Random(6, 8), act = grid(nn::Mat::Random(2, 8)),
                prev = grid(nn::Mat::Random(2, 8));
  m.ComputeGradients(obs, act, prev);
  const auto base = Grads(m);
  // Shift a_t and a_{t-1} alike: the residual target a_t - a_{t-1} is the same, the policy's
  // target is not. E and R (the memory branch) must get exactly the same gradients; F and P
  // (the policy branch) other ones.
  const nn::Mat shift = nn::Mat::Constant(2, 8, 0.5f);
  m.ComputeGradients(obs, act + shift, prev + shift);
  const auto shifted = Grads(m);
  int memory = 0, policy = 0;
  for (const auto& [name, g] : base) {
    const nn::Mat& h = shifted.at(name);
    if (name[0] == 'E' || name[0] == 'R') {
      EXPECT_EQ(g, h) << name;
      EXPECT_GT(g.norm(), 0) << name;
      ++memory;
    } else if (name[0] == 'F' || name[0] == 'P') {
      // (A Linear's bias before BatchNorm has no gradient in either: BN removes the mean.)
      if ((g - h).norm() > 1e-4 * std::max(1.0f, g.norm())) ++policy;
    }
  }
  EXPECT_GE(memory, 6);  // E: Linear-BN blocks and its last Linear; R: two Linears
  EXPECT_GE(policy, 6);  // F's Linears, P's weights and BN parameters
}

TEST(Rap, TheResidualHeadLearnsTheActionChangeAndThePolicyActsOnBothBranches) {
  FcaModel m(6, 2, RapOptions(), 9, 2);
  const nn::Mat obs = nn::Mat::Random(6, 8), act = nn::Mat::Random(2, 8), prev = nn::Mat::Random(2, 8);
  const FcaLosses l = m.Evaluate(obs, act, prev);
  // By hand: the residual loss is R(E(window)) against a_t - a_{t-1}; the BC loss is F on
  // [E(window); P(o_t)] against a_t, o_t being the window's newest observation.
  const nn::Mat e = m.encoder().Forward(obs, nn::Mode::kTrain);
  EXPECT_NEAR(l.d, nn::SquaredErrorLoss(m.residual_head().Forward(e, nn::Mode::kTrain), act - prev), 1e-5);
  nn::Mat z(8, 8);
  z.topRows(4) = e;
  z.bottomRows(4) = m.policy_branch().Forward(obs.bottomRows(3), nn::Mode::kTrain);
  EXPECT_NEAR(l.bc, nn::SquaredErrorLoss(m.decoder().Forward(z, nn::Mode::kTrain), act), 1e-5);
  EXPECT_NEAR(l.total, l.bc + l.d, 1e-6);
  // The policy branch sees o_t only: changing the older observation moves the action only
  // through the memory branch's feature.
  EXPECT_EQ(m.policy_branch().in_dim(), 3);
}

TEST(Rap, AStateWithoutRapsOptimisersLoadsOnlyIntoAModelWithoutThem) {
  FcaOptions bc;
  bc.bottleneck = bc.adversary = false;
  bc.width = 16;
  bc.embedding = 4;
  FcaModel plain(4, 2, bc, 1, 2), rap(6, 2, RapOptions(), 1, 2);
  for (FcaModel* m : {&plain, &rap}) {
    nn::Checkpoint c;
    FcaModel::OptimizerSteps steps = m->SaveOptimizer(&c);
    ASSERT_EQ(steps.adam_steps.size(), 6u);
    steps.adam_steps.resize(4);  // as a state written before R and P existed
    if (m == &plain) {
      EXPECT_NO_THROW(m->LoadOptimizer(c, steps));
    } else {
      EXPECT_THROW(m->LoadOptimizer(c, steps), InvalidArgument);
    }
  }
}

// ---- ccil -----------------------------------------------------------------------------

TEST(Ccil, RidgeWithAnUnpenalisedInterceptByHand) {
  Eigen::MatrixXd x(3, 1);
  x << 1, 2, 3;
  Eigen::VectorXd y(3);
  y << 2, 4, 6;
  Eigen::VectorXd w;
  double b = 0;
  RidgeFit(x, y, 0.0, &w, &b);
  EXPECT_NEAR(w(0), 2, 1e-12);
  EXPECT_NEAR(b, 0, 1e-12);
  // alpha 1: centred x = (-1, 0, 1), y = (-2, 0, 2): w = 4 / (2 + 1), b = 4 - 2 w.
  RidgeFit(x, y, 1.0, &w, &b);
  EXPECT_NEAR(w(0), 4.0 / 3, 1e-12);
  EXPECT_NEAR(b, 4 - 2 * 4.0 / 3, 1e-12);
}

TEST(Ccil, MasksFollowTheSoftQDistribution) {
  Rng rng(2);
  Eigen::VectorXd w(3);
  w << 200, -200, 0;  // T = 10: sigmoid(20) ~ 1, sigmoid(-20) ~ 0, sigmoid(0) = 1/2
  int third = 0;
  for (int k = 0; k < 2000; ++k) {
    const Eigen::VectorXd g = SampleMask(w, 10.0, rng);
    ASSERT_EQ(g(0), 1);
    ASSERT_EQ(g(1), 0);
    third += static_cast<int>(g(2));
  }
  EXPECT_NEAR(third / 2000.0, 0.5, 0.05);
}

PolicyInfo HopperInfo() {
  PolicyInfo info;
  info.method = "ccil";
  info.robot = "hopper";
  info.history = 2;
  info.obs_dim = 5;
  info.act_dim = 3;
  return info;
}

FcaOptions CcilModel() {
  FcaOptions o;
  o.bottleneck = o.adversary = false;
  o.graph_mask = true;
  o.width = 16;
  o.embedding = 4;
  return o;
}

TEST(Ccil, TheDeployedMaskHidesWhatItZeroesAndTrainingDrawsMasks) {
  FcaModel m(10, 3, CcilModel(), 4, 2);
  nn::Mat a = nn::Mat::Random(10, 1), b = a;
  b(2, 0) += 1.0f;  // differs in window dimension 2 only
  const nn::Mat act_a = m.Act(a), act_b = m.Act(b);
  EXPECT_GT((act_a - act_b).norm(), 1e-6);  // all ones: dimension 2 is seen
  nn::Mat mask = nn::Mat::Ones(10, 1);
  mask(2, 0) = 0;
  m.SetGraphMask(mask);
  EXPECT_EQ(m.Act(a), m.Act(b));  // masked out: not seen
  EXPECT_EQ(m.graph_mask(), mask);
  nn::Mat half = mask;
  half(0, 0) = 0.5f;
  EXPECT_THROW(m.SetGraphMask(half), InvalidArgument);
  // Training forwards draw a fresh mask per sample: the same batch gives another loss.
  const nn::Mat obs = nn::Mat::Random(10, 16), act = nn::Mat::Random(3, 16);
  EXPECT_NE(m.Evaluate(obs, act, act).bc, m.Evaluate(obs, act, act).bc);
  // The mask is saved with the model.
  Policy p(HopperInfo(), CcilModel(), 4);
  p.model().SetGraphMask(mask);
  const std::string path = ::testing::TempDir() + "/ccil_mask.ckpt";
  p.Save(path);
  EXPECT_EQ(Policy::Load(path)->model().graph_mask(), mask);
  nn::Mat ones = nn::Mat::Ones(10, 1);
  ApplyCcilMask({path}, ones.cast<double>());
  EXPECT_EQ(Policy::Load(path)->model().graph_mask(), ones);
}

TEST(Ccil, TheInterventionUsesExactlyItsEpisodeBudgetAndDeploysWAboveZero) {
  Policy p(HopperInfo(), CcilModel(), 6);
  sim::EnvOptions env;
  env.robot = "hopper";
  env.clip_actions = true;
  CcilOptions o;
  o.episodes = 7;
  const CcilResult r = RunCcilIntervention(p, env, o, 3);
  EXPECT_EQ(r.episodes, 7);
  ASSERT_EQ(r.masks.size(), 7u);
  ASSERT_EQ(r.returns.size(), 7u);
  // The final w is the ridge fit of all 7 returns on all 7 masks, and the mask is w > 0.
  Eigen::MatrixXd x(7, 10);
  Eigen::VectorXd y(7);
  for (int k = 0; k < 7; ++k) {
    x.row(k) = r.masks[k].transpose();
    y(k) = r.returns[k];
  }
  Eigen::VectorXd w;
  double b = 0;
  RidgeFit(x, y, 1.0, &w, &b);
  EXPECT_LT((w - r.w).norm(), 1e-9);
  for (int j = 0; j < 10; ++j) EXPECT_EQ(r.mask(j), r.w(j) > 0 ? 1.0 : 0.0);
  EXPECT_EQ(p.model().graph_mask(), r.mask.cast<nn::Scalar>());
  // The same seed, the same run.
  Policy q(HopperInfo(), CcilModel(), 6);
  EXPECT_EQ(RunCcilIntervention(q, env, o, 3).returns, r.returns);
}

TEST(Ccil, AntAndHumanoidAreRefusedWithTheReason) {
  CcilOptions o;
  try {
    CheckCcilRobot("ant", o);
    FAIL() << "ant was accepted";
  } catch (const InvalidArgument& e) {
    EXPECT_NE(std::string(e.what()).find("high-dimensional observations"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("allow_any_robot"), std::string::npos) << e.what();
  }
  EXPECT_THROW(CheckCcilRobot("humanoid", o), InvalidArgument);
  EXPECT_NO_THROW(CheckCcilRobot("hopper", o));
  o.allow_any_robot = true;
  EXPECT_NO_THROW(CheckCcilRobot("humanoid", o));
}

}  // namespace
}  // namespace copycat::il
