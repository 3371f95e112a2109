#include "copycat/nn/loss.h"

#include <cmath>

#include "copycat/common/check.h"
#include "copycat/nn/profile.h"

namespace copycat::nn {

double SquaredErrorLoss(const Mat& pred, const Mat& target, Mat* grad, double scale) {
  const profile::Scope scope("loss");
  COPYCAT_CHECK_ARG(pred.rows() == target.rows() && pred.cols() == target.cols(),
                    "squared error: prediction is ", pred.rows(), "x", pred.cols(), ", target is ",
                    target.rows(), "x", target.cols());
  const double b = static_cast<double>(pred.cols());
  if (grad != nullptr) {
    EnsureShape(*grad, pred.rows(), pred.cols());
    *grad = pred - target;
    const double loss = grad->squaredNorm() / b;
    *grad *= static_cast<Scalar>(2.0 * scale / b);
    return loss;
  }
  return (pred - target).squaredNorm() / b;
}

double WeightedSquaredErrorLoss(const Mat& pred, const Mat& target, const Mat& weights, Mat* grad,
                                double scale) {
  COPYCAT_CHECK_ARG(pred.rows() == target.rows() && pred.cols() == target.cols() && weights.rows() == 1 &&
                        weights.cols() == pred.cols(),
                    "weighted squared error: prediction is ", pred.rows(), "x", pred.cols(), ", target is ",
                    target.rows(), "x", target.cols(), ", weights ", weights.rows(), "x", weights.cols());
  const double b = static_cast<double>(pred.cols());
  if (grad == nullptr) return ((pred - target).colwise().squaredNorm().array() * weights.array()).sum() / b;
  EnsureShape(*grad, pred.rows(), pred.cols());
  *grad = pred - target;
  const double loss = (grad->colwise().squaredNorm().array() * weights.array()).sum() / b;
  for (Eigen::Index j = 0; j < grad->cols(); ++j)
    grad->col(j) *= static_cast<Scalar>(2.0 * scale / b) * weights(0, j);
  return loss;
}

void GaussianLogLikelihood(const Mat& mean, const Mat& log_std, const Mat& actions, Mat* out) {
  constexpr double kLog2Pi = 1.8378770664093453;
  const Eigen::Index k = mean.rows();
  EnsureShape(*out, 1, mean.cols());
  const auto inv_std = (-log_std.col(0).array()).exp();
  const double constant = -log_std.sum() - 0.5 * static_cast<double>(k) * kLog2Pi;
  for (Eigen::Index j = 0; j < mean.cols(); ++j) {
    const auto z = (actions.col(j).array() - mean.col(j).array()) * inv_std;
    (*out)(0, j) = static_cast<Scalar>(constant - 0.5 * z.square().sum());
  }
}

double GaussianKl(const Mat& mean_old, const Mat& log_std_old, const Mat& mean_new, const Mat& log_std_new) {
  // sum_i log(s_new/s_old) + (s_old^2 + (m_old - m_new)^2) / (2 s_new^2) - 1/2
  const auto lo = log_std_old.col(0).array(), ln = log_std_new.col(0).array();
  const auto var_new = (2 * ln).exp();
  const double per_state =
      (ln - lo).sum() + ((2 * lo).exp() / (2 * var_new)).sum() - 0.5 * static_cast<double>(mean_old.rows());
  const double mean_term = ((mean_old - mean_new).array().square().colwise() / (2 * var_new)).sum() /
                           static_cast<double>(mean_old.cols());
  return per_state + mean_term;
}

double GaussianEntropy(const Mat& log_std) {
  constexpr double kHalfLog2PiE = 1.4189385332046727;
  return log_std.sum() + kHalfLog2PiE * static_cast<double>(log_std.rows());
}

}  // namespace copycat::nn
