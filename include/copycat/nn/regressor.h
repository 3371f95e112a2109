// A fresh probe network fitted to (x -> y) and scored on held-out data: the measuring tool
// behind the action-predictability metric and the adversary probe. The network is
// Linear(in, hidden)-LeakyReLU(0.2)-Linear(hidden, out), trained with Adam (beta1 0.9) in
// shuffled minibatches, lr x 0.1 after each third of the epochs (the authors' schedule).
#pragma once

#include <cstdint>

#include "copycat/nn/types.h"

namespace copycat::nn {

struct RegressorOptions {
  int hidden = 300;
  int epochs = 300;
  int batch = 512;
  double lr = 1e-3;
  uint64_t seed = 0;
};

// x: in x N, y: out x N (train); tx, ty the test set. Returns the test squared error
// (summed over the output dims, averaged over the test samples). Throws InvalidArgument for
// mismatched sizes or fewer than 2 training / 1 test samples.
// With `predict_x`, the fitted network's predictions for its columns go to `predictions`.
double FitRegressorTestMse(const nn::Mat& x, const nn::Mat& y, const nn::Mat& tx, const nn::Mat& ty,
                           const RegressorOptions& options, const nn::Mat* predict_x = nullptr,
                           nn::Mat* predictions = nullptr);

}  // namespace copycat::nn
