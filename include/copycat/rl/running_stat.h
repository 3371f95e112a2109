// Running mean and variance of observations (parallel Welford), used to normalise the
// expert's inputs; saved with the policy.
#pragma once

#include "copycat/nn/types.h"

namespace copycat::rl {

class RunningMeanStd {
 public:
  explicit RunningMeanStd(int dim = 0);
  // Adds every column of x (dim x n).
  void Update(const Eigen::MatrixXd& x);
  // (x - mean) / sqrt(var + 1e-8), clipped to [-clip, clip], into out (float).
  void Normalize(const double* x, int n_cols, double clip, nn::Mat* out) const;
  // (x - mean) / (sqrt(var) + 1e-6), unclipped: openai/imitation's Standardizer.
  void NormalizeStdPlusEps(const double* x, int n_cols, nn::Mat* out) const;
  int dim() const { return static_cast<int>(mean_.size()); }
  double count() const { return count_; }
  Eigen::VectorXd& mean() { return mean_; }
  Eigen::VectorXd& var() { return var_; }
  void set_count(double c) { count_ = c; }

 private:
  Eigen::VectorXd mean_, var_;
  double count_ = 1e-4;
};

}  // namespace copycat::rl
