// Finite-difference gradient checks, compiled against the float64 build of the nn core
// (COPYCAT_NN_DOUBLE), of every layer, the bottleneck, the parameter JVP used by TRPO, and
// the whole FCA objective (E, F, D, KL and the adversarial sign).
#include <gtest/gtest.h>

#include <cmath>
#include <functional>

#include "copycat/il/fca.h"
#include "copycat/nn/bottleneck.h"
#include "copycat/nn/hscic.h"
#include "copycat/nn/loss.h"
#include "copycat/nn/mlp.h"

namespace copycat::nn {
namespace {

static_assert(sizeof(Scalar) == 8, "gradient checks need the float64 build");

Mat RandomMat(int r, int c, Rng& rng) {
  Mat m(r, c);
  for (Eigen::Index i = 0; i < m.size(); ++i) m.data()[i] = rng.Uniform(-1, 1);
  return m;
}

// Central differences of f along every entry of x (or a sample of `max_entries`).
void CheckGradient(const std::string& what, Mat& x, const Mat& analytic, const std::function<double()>& f,
                   Rng& rng, int max_entries = 60, double tol = 1e-6) {
  ASSERT_EQ(analytic.rows(), x.rows()) << what;
  ASSERT_EQ(analytic.cols(), x.cols()) << what;
  const double h = 1e-6;
  const Eigen::Index n = x.size();
  for (int k = 0; k < std::min<Eigen::Index>(n, max_entries); ++k) {
    const Eigen::Index i = n <= max_entries ? k : static_cast<Eigen::Index>(rng.Below(n));
    const double saved = x.data()[i];
    x.data()[i] = saved + h;
    const double up = f();
    x.data()[i] = saved - h;
    const double down = f();
    x.data()[i] = saved;
    const double numeric = (up - down) / (2 * h);
    const double a = analytic.data()[i];
    ASSERT_NEAR(a, numeric, tol * (1 + std::fabs(numeric))) << what << " entry " << i;
  }
}

// Loss = sum(c .* layer(x)); checks d/dx and d/dparams of one layer.
void CheckLayer(const LayerSpec& spec, int in_dim, int batch, Mode mode) {
  Rng rng(1), noise(2);
  std::unique_ptr<Layer> layer = MakeLayer(spec, in_dim, noise);
  Mat x = RandomMat(in_dim, batch, rng);
  const Mat c = RandomMat(layer->out_dim(), batch, rng);
  auto loss = [&] {
    noise.Seed(7);  // the same dropout mask on every evaluation
    return (c.array() * layer->Forward(x, mode).array()).sum();
  };
  loss();
  const Mat dx = layer->Backward(c, true, true);
  std::vector<Param> params;
  layer->CollectParams("", &params);
  std::vector<Mat> grads;
  for (auto& p : params) grads.push_back(*p.grad);
  const std::string name = EnumToString(spec.type);
  CheckGradient(name + " input", x, dx, loss, rng);
  for (size_t i = 0; i < params.size(); ++i)
    CheckGradient(name + " " + params[i].name, *params[i].value, grads[i], loss, rng);
}

TEST(GradCheck, Linear) {
  LayerSpec s;
  s.out = 7;
  CheckLayer(s, 5, 4, Mode::kTrain);
  s.bias = false;
  CheckLayer(s, 5, 4, Mode::kTrain);
}

TEST(GradCheck, Activations) {
  for (LayerType t : {LayerType::kTanh, LayerType::kLeakyReLU, LayerType::kReLU}) {
    LayerSpec s;
    s.type = t;
    s.slope = 0.2;
    CheckLayer(s, 6, 5, Mode::kTrain);
  }
}

TEST(GradCheck, BatchNormTrainAndEval) {
  LayerSpec s;
  s.type = LayerType::kBatchNorm;
  CheckLayer(s, 6, 8, Mode::kTrain);
  CheckLayer(s, 6, 8, Mode::kEval);
}

TEST(GradCheck, DropoutOnASlice) {
  LayerSpec s;
  s.type = LayerType::kDropout;
  s.p = 0.3;
  s.slice_begin = 2;
  s.slice_end = 5;
  CheckLayer(s, 6, 5, Mode::kTrain);
}

TEST(GradCheck, GruThroughTime) {
  LayerSpec s;
  s.type = LayerType::kGru;
  s.out = 4;
  s.steps = 3;
  CheckLayer(s, 9, 5, Mode::kTrain);
}

TEST(GradCheck, GaussianBottleneckWithKlAndExtraMuGradient) {
  Rng rng(3), noise(4);
  const int d = 4, b = 6;
  GaussianBottleneck ib(d);
  Mat h = RandomMat(2 * d, b, rng);
  const Mat c = RandomMat(d, b, rng), c_mu = RandomMat(d, b, rng);
  const double kl_weight = 0.7;
  auto loss = [&] {
    noise.Seed(9);
    const Mat& z = ib.Forward(h, Mode::kTrain, noise);
    return (c.array() * z.array()).sum() + (c_mu.array() * ib.mu().array()).sum() + kl_weight * ib.Kl();
  };
  loss();
  const Mat dh = ib.Backward(c, &c_mu, kl_weight);
  CheckGradient("bottleneck input", h, dh, loss, rng);
}

TEST(GradCheck, MlpParameterJvpMatchesFiniteDifferences) {
  Rng rng(5);
  Mlp mlp(PlainSpecs({8, 8}, 3, LayerType::kTanh), 4, rng);
  const Mat x = RandomMat(4, 6, rng);
  std::vector<Param> params = mlp.Params();
  std::vector<Mat> tangent;
  for (auto& p : params) tangent.push_back(RandomMat(p.value->rows(), p.value->cols(), rng));
  std::vector<const Mat*> tptr;
  for (auto& t : tangent) tptr.push_back(&t);
  mlp.Forward(x, Mode::kEval);
  Mat jvp;
  mlp.JvpParams(tptr, &jvp);
  const double h = 1e-6;
  auto shifted = [&](double s) {
    for (size_t i = 0; i < params.size(); ++i) *params[i].value += s * tangent[i];
    Mat y = mlp.Forward(x, Mode::kEval);
    for (size_t i = 0; i < params.size(); ++i) *params[i].value -= s * tangent[i];
    return y;
  };
  const Mat numeric = (shifted(h) - shifted(-h)) / (2 * h);
  EXPECT_LT((numeric - jvp).cwiseAbs().maxCoeff(), 1e-7);
}

// The whole FCA objective: E and F gradients against V = bc + lambda KL - alpha adv,
// D gradients against D's loss (with its embedding noise).
// With stage2 (two-stage recipe), the check runs after BeginStage2: the objective is IB-F's
// (bc + lambda KL), D takes no part, and a frozen E has no gradient to check.
void CheckFca(il::FcaOptions o, bool stage2 = false) {
  o.width = 12;
  o.embedding = 4;
  o.encoder_depth = 2;
  const int in = 6, act = 2, b = 8;
  il::FcaModel model(in, act, o, 11);
  Rng rng(13);
  const Mat x = RandomMat(in, b, rng), a = RandomMat(act, b, rng), ap = RandomMat(act, b, rng);
  if (stage2) {
    for (int k = 0; k < 3; ++k) model.TrainStep(x, a, ap);  // move B off its identity start
    model.BeginStage2();
    for (int k = 0; k < 3; ++k) model.TrainStep(x, a, ap);
  }
  model.rng().Seed(21);
  model.ComputeGradients(x, a, ap);
  std::vector<Param> params = model.Params();
  std::vector<Mat> grads;
  for (auto& p : params) grads.push_back(*p.grad);
  for (size_t i = 0; i < params.size(); ++i) {
    const bool is_d = params[i].name.rfind("D.", 0) == 0;
    const bool is_e = params[i].name.rfind("E.", 0) == 0;
    if (stage2 && (is_d || (is_e && o.stage2_frozen_encoder))) continue;
    auto f = [&] {
      model.rng().Seed(21);
      const il::FcaLosses l = model.Evaluate(x, a, ap);
      return is_d ? l.d : l.total;
    };
    CheckGradient("fca " + params[i].name, *params[i].value, grads[i], f, rng, 25, 1e-5);
  }
}

TEST(GradCheck, FcaFullObjective) {
  il::FcaOptions o;
  o.d_noise_std = 0.5;
  o.alpha = 2.0;
  o.kl_weight = 0.1;  // large enough that the KL term matters in the check
  CheckFca(o);
}

TEST(GradCheck, FcaTwoStageSecondStage) {
  il::FcaOptions o;
  o.ib_recipe = il::IbRecipe::kTwoStage;
  o.kl_weight = 0.1;
  CheckFca(o);  // stage 1: TCA without a bottleneck
  CheckFca(o, /*stage2=*/true);
  o.stage2_frozen_encoder = true;
  CheckFca(o, /*stage2=*/true);
}

TEST(GradCheck, FcaAblations) {
  il::FcaOptions no_tca;
  no_tca.target_conditioned = false;
  CheckFca(no_tca);
  il::FcaOptions no_ib;
  no_ib.bottleneck = false;
  CheckFca(no_ib);
  il::FcaOptions bc;
  bc.bottleneck = false;
  bc.adversary = false;
  CheckFca(bc);
}

// PALR's penalty: HSCIC(x, y | z) by finite differences in x, for a few kernel widths and
// ridges (the default lambda 1e-5 included), and the whole PALR objective.
TEST(GradCheck, HscicPenalty) {
  Rng rng(5);
  for (const auto& [sigma2, lambda] : {std::pair{1.0, 1e-5}, std::pair{0.5, 1e-3}, std::pair{2.0, 1e-2}}) {
    Mat x = RandomMat(4, 10, rng);
    const Mat y = RandomMat(2, 10, rng), z = RandomMat(2, 10, rng);
    HscicOptions o;
    o.sigma2 = sigma2;
    o.lambda = lambda;
    Mat grad;
    const double value = Hscic(x, y, z, o, &grad, 3.0);
    EXPECT_GT(value, 0);
    CheckGradient(
        "hscic", x, grad, [&] { return 3.0 * Hscic(x, y, z, o); }, rng, 40, 1e-6);
  }
}

// With repeated samples (merged into counts, nn/hscic.h): a change to one repeat's embedding
// makes it a sample of its own, so the differences also cross from the merged to the unmerged
// sample sets.
TEST(GradCheck, HscicPenaltyWithRepeatedSamples) {
  Rng rng(6);
  const std::vector<int> pick = {0, 1, 0, 2, 3, 1, 0, 4};
  Mat xd = RandomMat(4, 5, rng), yd = RandomMat(2, 5, rng), zd = RandomMat(2, 5, rng);
  Mat x(4, 8), y(2, 8), z(2, 8);
  for (int j = 0; j < 8; ++j) {
    x.col(j) = xd.col(pick[j]);
    y.col(j) = yd.col(pick[j]);
    z.col(j) = zd.col(pick[j]);
  }
  HscicOptions o;
  o.lambda = 1e-3;
  Mat grad;
  EXPECT_GT(Hscic(x, y, z, o, &grad, 3.0), 0);
  CheckGradient(
      "hscic with repeats", x, grad, [&] { return 3.0 * Hscic(x, y, z, o); }, rng, 32, 1e-6);
}

TEST(GradCheck, PalrObjective) {
  il::FcaOptions palr;
  palr.bottleneck = false;
  palr.adversary = false;
  palr.hscic_weight = 10.0;
  CheckFca(palr);
}

TEST(GradCheck, KeyframeWeightedLoss) {
  Rng rng(9);
  Mat pred = RandomMat(3, 6, rng);
  const Mat target = RandomMat(3, 6, rng);
  Mat w(1, 6);
  w << 5, 1, 1, 0.5, 2, 1;
  Mat grad;
  WeightedSquaredErrorLoss(pred, target, w, &grad, 0.7);
  CheckGradient(
      "weighted squared error", pred, grad, [&] { return 0.7 * WeightedSquaredErrorLoss(pred, target, w); },
      rng);
}

// RAP: each branch's parameters against its own loss (E and R: the residual loss; F and P:
// the BC loss, with E's output held fixed by the stop-gradient).
TEST(GradCheck, RapBranches) {
  il::FcaOptions o;
  o.bottleneck = o.adversary = false;
  o.residual_branches = true;
  o.width = 12;
  o.embedding = 4;
  o.encoder_depth = 2;
  il::FcaModel model(6, 2, o, 11, 2);
  Rng rng(13);
  const Mat x = RandomMat(6, 8, rng), a = RandomMat(2, 8, rng), ap = RandomMat(2, 8, rng);
  model.ComputeGradients(x, a, ap);
  std::vector<Param> params = model.Params();
  std::vector<Mat> grads;
  for (auto& p : params) grads.push_back(*p.grad);
  int checked = 0;
  for (size_t i = 0; i < params.size(); ++i) {
    const char branch = params[i].name[0];
    if (branch == 'E' || branch == 'R') {
      CheckGradient(
          "rap " + params[i].name, *params[i].value, grads[i], [&] { return model.Evaluate(x, a, ap).d; },
          rng, 25, 1e-5);
      ++checked;
    } else if (branch == 'F' || branch == 'P') {
      CheckGradient(
          "rap " + params[i].name, *params[i].value, grads[i], [&] { return model.Evaluate(x, a, ap).bc; },
          rng, 25, 1e-5);
      ++checked;
    }
  }
  EXPECT_GE(checked, 12);
}

TEST(GradCheck, AdversarialTermPushesTheEncoderAgainstD) {
  // The E gradient is linear in alpha, and descending its adversarial part raises D's loss:
  // E ascends the adversary's loss while D descends it.
  il::FcaOptions o;
  o.width = 12;
  o.embedding = 4;
  o.encoder_depth = 2;
  o.bottleneck = false;
  Rng rng(2);
  const Mat x = RandomMat(6, 8, rng), a = RandomMat(2, 8, rng), ap = RandomMat(2, 8, rng);
  auto make = [&](double alpha) {
    il::FcaOptions oo = o;
    oo.alpha = alpha;
    return std::make_unique<il::FcaModel>(6, 2, oo, 3);
  };
  auto m0 = make(0.0), m1 = make(1.0), m2 = make(2.0);
  m0->ComputeGradients(x, a, ap);
  m1->ComputeGradients(x, a, ap);
  m2->ComputeGradients(x, a, ap);
  const std::vector<Param> p0 = m0->encoder().Params(), p1 = m1->encoder().Params(),
                           p2 = m2->encoder().Params();
  const double adv_before = m1->Evaluate(x, a, ap).adversary;
  for (size_t i = 0; i < p1.size(); ++i) {
    const Mat adv_part = *p1[i].grad - *p0[i].grad;  // = -dL_adv/dE
    EXPECT_LT((*p2[i].grad - *p0[i].grad - 2.0 * adv_part).norm(), 1e-9 * (1 + p2[i].grad->norm()));
    *p1[i].value -= 1e-3 * adv_part;  // a descent step on V's adversarial part
  }
  EXPECT_GT(m1->Evaluate(x, a, ap).adversary, adv_before);
}

}  // namespace
}  // namespace copycat::nn
