// Keyframe-focused weighting (Wen et al., ICML 2021): BC-OH whose samples are weighted by how
// badly a_t is predicted from the previous actions alone, so the moments where copying the
// past fails (action changepoints) count more. docs/methods.md gives the sources.
//
// APE model: Linear(lags x act, hidden)-LeakyReLU(0.2)-Linear(hidden, act) on [a_{t-1}, ...,
// a_{t-lags}] -> a_t (before the episode start, the episode's first action), fitted with
// nn/regressor.h on a random fit_fraction of the training windows and evaluated on every
// one of them: APE_t = squared error summed over the action dims.
// Weights:
//   threshold: w = upweight where APE is above the value of the floor(top_fraction x N)-th
//              largest APE of the training set, else 1 (the authors' released config);
//   softmax:   per minibatch, w_b = B softmax_b(APE_b / temperature), so sum_b w_b l_b / B
//              = sum_b softmax_b l_b, the authors' softmax loss.
// The BC loss is then mean_b w_b l_b.
#pragma once

#include <cstdint>
#include <memory>
#include <vector>

#include "copycat/common/options.h"
#include "copycat/data/demonstrations.h"
#include "copycat/data/windows.h"
#include "copycat/il/method_hooks.h"
#include "copycat/nn/types.h"

namespace copycat::il {
enum class KeyframeWeighting { kThreshold, kSoftmax };
}  // namespace copycat::il

namespace copycat {
template <>
struct EnumNames<il::KeyframeWeighting> {
  static constexpr std::pair<il::KeyframeWeighting, const char*> kValues[] = {
      {il::KeyframeWeighting::kThreshold, "threshold"}, {il::KeyframeWeighting::kSoftmax, "softmax"}};
};
}  // namespace copycat

namespace copycat::il {

struct KeyframeOptions {
  KeyframeWeighting weighting = KeyframeWeighting::kThreshold;
  double top_fraction = 0.1;  // threshold: the share of samples upweighted
  double upweight = 5.0;      // threshold: their weight
  double temperature = 1.0;   // softmax
  int lags = 9;
  int hidden = 300;
  int epochs = 300;
  int batch = 512;
  double lr = 1e-3;
  double fit_fraction = 0.8;  // of the training windows, drawn at random with `seed`
  uint64_t seed = 0;

  template <typename Self, typename V>
  static void Fields(Self& self, V& v) {
    v("weighting", self.weighting);
    v("top_fraction", self.top_fraction);
    v("upweight", self.upweight);
    v("temperature", self.temperature);
    v("lags", self.lags);
    v("hidden", self.hidden);
    v("epochs", self.epochs);
    v("batch", self.batch);
    v("lr", self.lr);
    v("fit_fraction", self.fit_fraction);
    v("seed", self.seed);
  }
  void Validate() const;
};

// The lagged actions [a_{t-1}; ...; a_{t-lags}] (lags x act) and a_t of every window, read
// from the window's episode in `demos` (edge-padded with the episode's first action).
void LaggedActions(const data::DemoSet& demos, const data::Windows& windows, int lags, nn::Mat* x,
                   nn::Mat* y);

// APE of every window (see above).
std::vector<double> ActionPredictionErrors(const data::DemoSet& demos, const data::Windows& windows,
                                           const KeyframeOptions& options);

// The threshold rule's weight of every sample.
std::vector<double> ThresholdWeights(const std::vector<double>& ape, double top_fraction, double upweight);

// The softmax rule's weights of one minibatch (1 x n): n softmax(ape / temperature).
void SoftmaxBatchWeights(const std::vector<double>& ape, double temperature, nn::Mat* weights);

// Method keyframe's part of il::Train: every training window's APE once the windows are known,
// then each batch's weights by the options' rule.
std::unique_ptr<MethodHooks> MakeKeyframeHooks(const KeyframeOptions& options);

}  // namespace copycat::il
