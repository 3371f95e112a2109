// Losses. Conventions follow the authors' code: squared error summed over action dims,
// averaged over the batch (columns).
#pragma once

#include "copycat/nn/types.h"

namespace copycat::nn {

// Returns mean_b sum_i (pred - target)^2. If grad is given, writes scale * dLoss/dpred.
double SquaredErrorLoss(const Mat& pred, const Mat& target, Mat* grad = nullptr, double scale = 1.0);

// Per-sample weighted: mean_b w_b sum_i (pred - target)^2, with w 1 x batch.
double WeightedSquaredErrorLoss(const Mat& pred, const Mat& target, const Mat& weights, Mat* grad = nullptr,
                                double scale = 1.0);

// Diagonal Gaussian policy with state-independent log std (act_dim x 1).
// Log-likelihood of each column of `actions`: written to out (1 x batch).
void GaussianLogLikelihood(const Mat& mean, const Mat& log_std, const Mat& actions, Mat* out);

// mean over the batch of KL(N(mean_old, std_old) || N(mean_new, std_new)).
double GaussianKl(const Mat& mean_old, const Mat& log_std_old, const Mat& mean_new, const Mat& log_std_new);

// Differential entropy of the diagonal Gaussian (independent of the state).
double GaussianEntropy(const Mat& log_std);

}  // namespace copycat::nn
