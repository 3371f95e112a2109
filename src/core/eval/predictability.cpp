#include "copycat/eval/predictability.h"

#include <algorithm>

#include "copycat/common/check.h"
#include "copycat/data/windows.h"
#include "copycat/eval/regressor.h"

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
  RegressorOptions r;
  r.hidden = o.hidden;
  r.epochs = o.epochs;
  r.batch = o.batch;
  r.lr = o.lr;
  r.seed = o.seed;
  return FitRegressorTestMse(x, y, tx, ty, r);
}

}  // namespace copycat::eval
