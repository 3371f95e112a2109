#include "copycat/nn/regressor.h"

#include <algorithm>
#include <numeric>
#include <vector>

#include "copycat/common/check.h"
#include "copycat/common/rng.h"
#include "copycat/nn/adam.h"
#include "copycat/nn/loss.h"
#include "copycat/nn/mlp.h"

namespace copycat::nn {

double FitRegressorTestMse(const nn::Mat& x, const nn::Mat& y, const nn::Mat& tx, const nn::Mat& ty,
                           const RegressorOptions& o, const nn::Mat* predict_x, nn::Mat* predictions) {
  COPYCAT_CHECK_ARG(
      x.cols() == y.cols() && tx.cols() == ty.cols() && x.rows() == tx.rows() && y.rows() == ty.rows(),
      "regressor: inconsistent sizes (train ", x.rows(), "x", x.cols(), " -> ", y.rows(), "x", y.cols(),
      ", test ", tx.rows(), "x", tx.cols(), " -> ", ty.rows(), "x", ty.cols(), ")");
  COPYCAT_CHECK_ARG(x.cols() >= 2 && tx.cols() >= 1,
                    "regressor: needs >= 2 training and >= 1 test samples, got ", x.cols(), " and ",
                    tx.cols());
  COPYCAT_CHECK_ARG(o.hidden >= 1 && o.epochs >= 1 && o.batch >= 1 && o.lr > 0,
                    "regressor: hidden, epochs, batch and lr must be positive");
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
  const double test_mse = nn::SquaredErrorLoss(mlp.Forward(tx, nn::Mode::kEval), ty);
  if (predict_x != nullptr && predictions != nullptr) {
    COPYCAT_CHECK_ARG(predict_x->rows() == x.rows(), "regressor: inputs to predict have ", predict_x->rows(),
                      " rows; expected ", x.rows());
    *predictions = mlp.Forward(*predict_x, nn::Mode::kEval);
  }
  return test_mse;
}

}  // namespace copycat::nn
