#include "copycat/eval/predictability.h"

#include <algorithm>

#include "copycat/common/check.h"
#include "copycat/common/rng.h"
#include "copycat/data/windows.h"
#include "copycat/nn/regressor.h"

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

int SampleCount(const std::vector<Eigen::MatrixXd>& episodes, const std::vector<int>& which) {
  int n = 0;
  for (int e : which) n += std::max<int>(0, static_cast<int>(episodes[e].cols()) - 1);
  return n;
}

// `n` columns of x/y drawn without replacement (seeded), in place.
void Subsample(int n, uint64_t seed, nn::Mat* x, nn::Mat* y) {
  const int total = static_cast<int>(x->cols());
  std::vector<int> order(total);
  for (int i = 0; i < total; ++i) order[i] = i;
  Rng rng(seed);
  for (int i = 0; i < n; ++i) std::swap(order[i], order[i + rng.Below(static_cast<uint64_t>(total - i))]);
  nn::Mat sx(x->rows(), n), sy(y->rows(), n);
  for (int i = 0; i < n; ++i) {
    sx.col(i) = x->col(order[i]);
    sy.col(i) = y->col(order[i]);
  }
  *x = std::move(sx);
  *y = std::move(sy);
}

nn::RegressorOptions Regressor(const PredictabilityOptions& o) {
  nn::RegressorOptions r;
  r.hidden = o.hidden;
  r.epochs = o.epochs;
  r.batch = o.batch;
  r.lr = o.lr;
  r.seed = o.seed;
  return r;
}

}  // namespace

void EqualSampleShortfall(const std::vector<Eigen::MatrixXd>& episodes, const PredictabilityOptions& o,
                          const EqualSampleBudget& budget, int* train_missing, int* test_missing) {
  if (episodes.size() < 2) {
    *train_missing = budget.train_samples;
    *test_missing = budget.test_samples;
    return;
  }
  const data::Split split =
      data::SplitByTrajectory(static_cast<int>(episodes.size()), o.test_fraction, o.seed);
  *train_missing = std::max(0, budget.train_samples - SampleCount(episodes, split.train));
  *test_missing = std::max(0, budget.test_samples - SampleCount(episodes, split.test));
}

double ActionPredictabilityEqualSample(const std::vector<Eigen::MatrixXd>& episodes,
                                       const PredictabilityOptions& o, const EqualSampleBudget& budget) {
  COPYCAT_CHECK_ARG(budget.train_samples >= 2 && budget.test_samples >= 1,
                    "action predictability: equal-sample budget needs >= 2 training and >= 1 test samples");
  int train_missing = 0, test_missing = 0;
  EqualSampleShortfall(episodes, o, budget, &train_missing, &test_missing);
  COPYCAT_CHECK_ARG(train_missing == 0 && test_missing == 0, "action predictability: ", episodes.size(),
                    " episodes lack ", train_missing, " training and ", test_missing,
                    " test samples for the ", budget.train_samples, " + ", budget.test_samples,
                    " equal-sample budget");
  const data::Split split =
      data::SplitByTrajectory(static_cast<int>(episodes.size()), o.test_fraction, o.seed);
  nn::Mat x, y, tx, ty;
  Samples(episodes, split.train, o.lags, &x, &y);
  Samples(episodes, split.test, o.lags, &tx, &ty);
  Subsample(budget.train_samples, MixSeed(o.seed, 1), &x, &y);
  Subsample(budget.test_samples, MixSeed(o.seed, 2), &tx, &ty);
  return nn::FitRegressorTestMse(x, y, tx, ty, Regressor(o));
}

double ActionPredictabilityMse(const std::vector<Eigen::MatrixXd>& episodes, const PredictabilityOptions& o) {
  COPYCAT_CHECK_ARG(episodes.size() >= 2, "action predictability: needs at least 2 episodes, got ",
                    episodes.size());
  const data::Split split =
      data::SplitByTrajectory(static_cast<int>(episodes.size()), o.test_fraction, o.seed);
  nn::Mat x, y, tx, ty;
  Samples(episodes, split.train, o.lags, &x, &y);
  Samples(episodes, split.test, o.lags, &tx, &ty);
  COPYCAT_CHECK_ARG(x.cols() >= 2 && tx.cols() >= 1, "action predictability: episodes too short");
  return nn::FitRegressorTestMse(x, y, tx, ty, Regressor(o));
}

}  // namespace copycat::eval
