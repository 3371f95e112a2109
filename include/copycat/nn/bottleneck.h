// The information bottleneck of the paper: the encoder outputs [mu; log sigma^2]
// (2 x dim rows); in training the output is the reparameterised sample
// z = mu + exp(log_var / 2) * eps, eps ~ N(0, I); in evaluation z = mu.
// KL(N(mu, sigma^2) || N(0, I)) is summed over dims and averaged over the batch.
#pragma once

#include "copycat/common/rng.h"
#include "copycat/nn/random.h"
#include "copycat/nn/types.h"

namespace copycat::nn {

class GaussianBottleneck {
 public:
  explicit GaussianBottleneck(int dim) : dim_(dim) {}

  int dim() const { return dim_; }
  // h: 2*dim x batch. Draws eps from rng in training.
  const Mat& Forward(const Mat& h, Mode mode, Rng& rng);
  const Mat& mu() const { return mu_; }
  const Mat& log_var() const { return log_var_; }
  double Kl() const;
  // dh for dL/dz = dz, an extra gradient on mu (e.g. from the adversary, may be null), and
  // kl_weight * dKL.
  const Mat& Backward(const Mat& dz, const Mat* dmu_extra, double kl_weight);

 private:
  int dim_;
  Mat mu_, log_var_, sigma_, eps_, z_, dh_;
  Mode mode_ = Mode::kEval;
};

}  // namespace copycat::nn
