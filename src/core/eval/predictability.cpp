#include "copycat/eval/predictability.h"

#include <algorithm>
#include <numeric>

#include "copycat/common/check.h"
#include "copycat/common/rng.h"
#include "copycat/data/windows.h"
#include "copycat/nn/adam.h"
#include "copycat/nn/loss.h"
#include "copycat/nn/mlp.h"

namespace copycat::eval {
namespace {

// Inputs [a_{t-1}; ...; a_{t-lags}] and targets a_t of the given episodes.
void Samples(const std::vector<Eigen::MatrixXd>& episodes, const std::vector<int>& which, int lags,
             nn::Mat* x, nn::Mat* y) {
  const int ad = static_cast<int>(episodes[0].rows());
  int n = 0;
  for (int e : which) n += static_cast<int>(episodes[e].cols()) - 1;
  x->resize(lags * ad, n);
  y->resize(ad, n);
  int k = 0;
  for (int e : which) {
    const Eigen::MatrixXd& a = episodes[e];
    for (Eigen::Index t = 1; t < a.cols(); ++t, ++k) {
      for (int l = 1; l <= lags; ++l) {
        x->block((l - 1) * ad, k, ad, 1) = a.col(std::max<Eigen::Index>(t - l, 0)).cast<nn::Scalar>();
      }
      y->col(k) = a.col(t).cast<nn::Scalar>();
    }
  }
}

}  // namespace

double ActionPredictabilityMse(const std::vector<Eigen::MatrixXd>& episodes, const PredictabilityOptions& o) {
  COPYCAT_CHECK_ARG(episodes.size() >= 2, "action predictability: needs at least 2 episodes, got ",
                    episodes.size());
  const data::Split split =
      data::SplitByTrajectory(static_cast<int>(episodes.size()), o.test_fraction, o.seed);
  nn::Mat x, y, tx, ty;
  Samples(episodes, split.train, o.lags, &x, &y);
  Samples(episodes, split.test, o.lags, &tx, &ty);
  COPYCAT_CHECK_ARG(x.cols() >= 2 && tx.cols() >= 1, "action predictability: episodes too short");
  Rng rng(MixSeed(o.seed, 3));
  nn::LayerSpec hidden, act, out;
  hidden.out = o.hidden;
  act.type = nn::LayerType::kLeakyReLU;
  act.slope = 0.2;
  out.out = static_cast<int>(y.rows());
  nn::Mlp mlp({hidden, act, out}, static_cast<int>(x.rows()), rng);
  nn::AdamOptions adam_options;
  adam_options.lr = o.lr;
  adam_options.beta1 = 0.9;
  nn::Adam adam(mlp.Params(), adam_options);
  const int n = static_cast<int>(x.cols()), b = std::min(o.batch, n);
  std::vector<int> order(n);
  std::iota(order.begin(), order.end(), 0);
  nn::Mat bx(x.rows(), b), by(y.rows(), b), grad;
  for (int epoch = 0; epoch < o.epochs; ++epoch) {
    // lr x 0.1 after each third of the epochs (the authors' schedule).
    adam.set_lr(o.lr * (epoch >= 2 * o.epochs / 3 ? 0.01 : epoch >= o.epochs / 3 ? 0.1 : 1.0));
    for (int i = n - 1; i > 0; --i) std::swap(order[i], order[rng.Below(static_cast<uint64_t>(i) + 1)]);
    for (int start = 0; start + b <= n; start += b) {
      for (int j = 0; j < b; ++j) {
        bx.col(j) = x.col(order[start + j]);
        by.col(j) = y.col(order[start + j]);
      }
      nn::SquaredErrorLoss(mlp.Forward(bx, nn::Mode::kTrain), by, &grad);
      mlp.Backward(grad, false, true);
      adam.Step();
    }
  }
  return nn::SquaredErrorLoss(mlp.Forward(tx, nn::Mode::kEval), ty);
}

}  // namespace copycat::eval
