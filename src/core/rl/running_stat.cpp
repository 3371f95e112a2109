#include "copycat/rl/running_stat.h"

#include <algorithm>
#include <cmath>

namespace copycat::rl {

RunningMeanStd::RunningMeanStd(int dim)
    : mean_(Eigen::VectorXd::Zero(dim)), var_(Eigen::VectorXd::Ones(dim)) {}

void RunningMeanStd::Update(const Eigen::MatrixXd& x) {
  const double n = static_cast<double>(x.cols());
  if (n == 0) return;
  const Eigen::VectorXd batch_mean = x.rowwise().mean();
  const Eigen::VectorXd batch_var = (x.colwise() - batch_mean).array().square().rowwise().mean();
  const double total = count_ + n;
  const Eigen::VectorXd delta = batch_mean - mean_;
  mean_ += delta * (n / total);
  const Eigen::VectorXd m2 =
      var_ * count_ + batch_var * n + delta.array().square().matrix() * (count_ * n / total);
  var_ = m2 / total;
  count_ = total;
}

void RunningMeanStd::Normalize(const double* x, int n_cols, double clip, nn::Mat* out) const {
  const int d = dim();
  nn::EnsureShape(*out, d, n_cols);
  for (int j = 0; j < n_cols; ++j) {
    for (int i = 0; i < d; ++i) {
      const double z = (x[static_cast<size_t>(j) * d + i] - mean_[i]) / std::sqrt(var_[i] + 1e-8);
      (*out)(i, j) = static_cast<nn::Scalar>(std::clamp(z, -clip, clip));
    }
  }
}

void RunningMeanStd::NormalizeStdPlusEps(const double* x, int n_cols, nn::Mat* out) const {
  const int d = dim();
  nn::EnsureShape(*out, d, n_cols);
  for (int j = 0; j < n_cols; ++j) {
    for (int i = 0; i < d; ++i) {
      const double z = (x[static_cast<size_t>(j) * d + i] - mean_[i]) / (std::sqrt(std::max(var_[i], 0.0)) + 1e-6);
      (*out)(i, j) = static_cast<nn::Scalar>(z);
    }
  }
}

}  // namespace copycat::rl
