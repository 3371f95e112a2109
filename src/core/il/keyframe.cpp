#include "copycat/il/keyframe.h"

#include <algorithm>
#include <cmath>
#include <functional>
#include <numeric>

#include "copycat/common/check.h"
#include "copycat/common/rng.h"
#include "copycat/il/methods.h"
#include "copycat/il/trainer.h"
#include "copycat/nn/regressor.h"

namespace copycat::il {

void KeyframeOptions::Validate() const {
  COPYCAT_CHECK_ARG(top_fraction > 0 && top_fraction < 1, "keyframe.top_fraction is ", top_fraction,
                    "; expected in (0, 1)");
  COPYCAT_CHECK_ARG(upweight >= 1, "keyframe.upweight is ", upweight, "; expected >= 1");
  COPYCAT_CHECK_ARG(temperature > 0, "keyframe.temperature is ", temperature, "; expected > 0");
  COPYCAT_CHECK_ARG(lags >= 1 && hidden >= 1 && epochs >= 1 && batch >= 1 && lr > 0,
                    "keyframe: lags, hidden, epochs, batch and lr must be positive");
  COPYCAT_CHECK_ARG(fit_fraction > 0 && fit_fraction < 1, "keyframe.fit_fraction is ", fit_fraction,
                    "; expected in (0, 1)");
}

void LaggedActions(const data::DemoSet& demos, const data::Windows& w, int lags, nn::Mat* x, nn::Mat* y) {
  const int ad = static_cast<int>(w.act.rows());
  x->resize(lags * ad, w.size());
  y->resize(ad, w.size());
  for (int k = 0; k < w.size(); ++k) {
    const Eigen::MatrixXd& a = demos.episodes.at(w.episode[k]).actions;
    const int t = w.step[k];
    for (int l = 1; l <= lags; ++l)
      x->block((l - 1) * ad, k, ad, 1) = a.col(std::max(t - l, 0)).cast<nn::Scalar>();
    y->col(k) = a.col(t).cast<nn::Scalar>();
  }
}

std::vector<double> ActionPredictionErrors(const data::DemoSet& demos, const data::Windows& windows,
                                           const KeyframeOptions& o) {
  o.Validate();
  const int n = windows.size();
  COPYCAT_CHECK_ARG(n >= 3, "keyframe: ", n, " training windows; the APE model needs at least 3");
  nn::Mat x, y;
  LaggedActions(demos, windows, o.lags, &x, &y);
  // A random fit_fraction of the samples fits the model, the rest scores it.
  std::vector<int> order(n);
  std::iota(order.begin(), order.end(), 0);
  Rng rng(MixSeed(o.seed, 41));
  for (int i = n - 1; i > 0; --i) std::swap(order[i], order[rng.Below(static_cast<uint64_t>(i) + 1)]);
  const int n_fit = std::clamp(static_cast<int>(std::lround(o.fit_fraction * n)), 2, n - 1);
  nn::Mat fx(x.rows(), n_fit), fy(y.rows(), n_fit), tx(x.rows(), n - n_fit), ty(y.rows(), n - n_fit);
  for (int i = 0; i < n; ++i) {
    if (i < n_fit) {
      fx.col(i) = x.col(order[i]);
      fy.col(i) = y.col(order[i]);
    } else {
      tx.col(i - n_fit) = x.col(order[i]);
      ty.col(i - n_fit) = y.col(order[i]);
    }
  }
  nn::RegressorOptions r;
  r.hidden = o.hidden;
  r.epochs = o.epochs;
  r.batch = o.batch;
  r.lr = o.lr;
  r.seed = o.seed;
  nn::Mat predictions;
  nn::FitRegressorTestMse(fx, fy, tx, ty, r, &x, &predictions);
  std::vector<double> ape(n);
  for (int k = 0; k < n; ++k) ape[k] = (predictions.col(k) - y.col(k)).cast<double>().squaredNorm();
  return ape;
}

std::vector<double> ThresholdWeights(const std::vector<double>& ape, double top_fraction, double upweight) {
  COPYCAT_CHECK_ARG(!ape.empty(), "keyframe: no samples to weight");
  const size_t k = static_cast<size_t>(std::floor(top_fraction * static_cast<double>(ape.size())));
  std::vector<double> weights(ape.size(), 1.0);
  if (k == 0) return weights;
  std::vector<double> sorted = ape;
  std::nth_element(sorted.begin(), sorted.begin() + static_cast<long>(k - 1), sorted.end(), std::greater<>());
  const double tau = sorted[k - 1];  // the k-th largest
  for (size_t i = 0; i < ape.size(); ++i) {
    if (ape[i] > tau) weights[i] = upweight;
  }
  return weights;
}

void SoftmaxBatchWeights(const std::vector<double>& ape, double temperature, nn::Mat* weights) {
  const int n = static_cast<int>(ape.size());
  COPYCAT_CHECK_ARG(n >= 1, "keyframe: an empty batch");
  const double top = *std::max_element(ape.begin(), ape.end()) / temperature;
  double sum = 0;
  for (double a : ape) sum += std::exp(a / temperature - top);
  nn::EnsureShape(*weights, 1, n);
  for (int j = 0; j < n; ++j)
    (*weights)(0, j) = static_cast<nn::Scalar>(n * std::exp(ape[j] / temperature - top) / sum);
}

namespace {
class KeyframeHooks : public MethodHooks {
 public:
  explicit KeyframeHooks(const KeyframeOptions& options) : options_(options) {}
  void Prepare(const data::DemoSet& demos, const data::Windows& train) override {
    ape_ = ActionPredictionErrors(demos, train, options_);
    if (options_.weighting == KeyframeWeighting::kThreshold) {
      weight_ = ThresholdWeights(ape_, options_.top_fraction, options_.upweight);
    }
  }
  bool BatchWeights(const std::vector<int64_t>& picked, nn::Mat* weights) override {
    const int n = static_cast<int>(picked.size());
    if (!weight_.empty()) {
      nn::EnsureShape(*weights, 1, n);
      for (int j = 0; j < n; ++j) (*weights)(0, j) = static_cast<nn::Scalar>(weight_[picked[j]]);
      return true;
    }
    batch_ape_.resize(picked.size());
    for (int j = 0; j < n; ++j) batch_ape_[j] = ape_[picked[j]];
    SoftmaxBatchWeights(batch_ape_, options_.temperature, weights);
    return true;
  }

 private:
  KeyframeOptions options_;
  std::vector<double> ape_, weight_, batch_ape_;
};
}  // namespace

std::unique_ptr<MethodHooks> MakeKeyframeHooks(const KeyframeOptions& options) {
  return std::make_unique<KeyframeHooks>(options);
}

namespace {
// BC-OH with the sample weights.
const bool kRegistered =
    RegisterMethod({"keyframe", MethodFamily::kSuccessor, WithoutBottleneckOrAdversary,
                    [](const TrainOptions& o) { return MakeKeyframeHooks(o.keyframe); }, nullptr});
}  // namespace

}  // namespace copycat::il
