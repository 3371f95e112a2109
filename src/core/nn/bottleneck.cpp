#include "copycat/nn/bottleneck.h"

#include <cmath>

#include "copycat/common/check.h"
#include "copycat/nn/profile.h"

namespace copycat::nn {

const Mat& GaussianBottleneck::Forward(const Mat& h, Mode mode, Rng& rng) {
  const profile::Scope scope("bottleneck");
  COPYCAT_CHECK_ARG(h.rows() == 2 * dim_, "bottleneck: input has ", h.rows(), " rows; expected ", 2 * dim_,
                    " (mu and log variance)");
  mode_ = mode;
  const Eigen::Index b = h.cols();
  EnsureShape(mu_, dim_, b);
  EnsureShape(log_var_, dim_, b);
  mu_ = h.topRows(dim_);
  log_var_ = h.bottomRows(dim_);
  if (mode == Mode::kEval) {
    z_ = mu_;
    return z_;
  }
  EnsureShape(sigma_, dim_, b);
  EnsureShape(eps_, dim_, b);
  EnsureShape(z_, dim_, b);
  sigma_ = (Scalar(0.5) * log_var_.array()).exp().matrix();
  FillNormal(rng, &eps_);
  z_ = (mu_.array() + sigma_.array() * eps_.array()).matrix();
  return z_;
}

double GaussianBottleneck::Kl() const {
  const profile::Scope scope("bottleneck");
  const double b = static_cast<double>(mu_.cols());
  const double sum = (Scalar(1) + log_var_.array() - mu_.array().square() - log_var_.array().exp()).sum();
  return -0.5 * sum / b;
}

const Mat& GaussianBottleneck::Backward(const Mat& dz, const Mat* dmu_extra, double kl_weight) {
  const profile::Scope scope("bottleneck");
  const Eigen::Index b = mu_.cols();
  EnsureShape(dh_, 2 * dim_, b);
  const Scalar w = static_cast<Scalar>(kl_weight / static_cast<double>(b));
  auto dmu = dh_.topRows(dim_);
  auto dlv = dh_.bottomRows(dim_);
  // d KL / d mu = mu / b; d KL / d log_var = (exp(log_var) - 1) / (2 b).
  dmu = dz + w * mu_;
  if (dmu_extra != nullptr) dmu += *dmu_extra;
  if (mode_ == Mode::kTrain) {
    dlv = (dz.array() * eps_.array() * sigma_.array() * Scalar(0.5) +
           (Scalar(0.5) * w) * (log_var_.array().exp() - Scalar(1)))
              .matrix();
  } else {
    dlv = ((Scalar(0.5) * w) * (log_var_.array().exp() - Scalar(1))).matrix();
  }
  return dh_;
}

}  // namespace copycat::nn
