// The numerical pieces of TRPO: conjugate gradient, GAE, and the Gaussian policy's
// surrogate gradient and Fisher-vector product.
#pragma once

#include <functional>
#include <vector>

#include "copycat/rl/gaussian_policy.h"

namespace copycat::rl {

// Solves A x = b for symmetric positive definite A given as a product function.
Eigen::VectorXd ConjugateGradient(const std::function<Eigen::VectorXd(const Eigen::VectorXd&)>& Av,
                                  const Eigen::VectorXd& b, int iterations, double residual_tol = 1e-10);

// Generalised advantage estimation over one env's segment of T steps.
// rewards[t], values[t] = V(s_t); terminal[t]: s_{t+1} is terminal (value 0);
// next_values[t] = V(s_{t+1}) used when not terminal (the truncation / segment-end bootstrap
// or simply V(s_{t+1}) within an episode); episode_end[t]: the episode ended after step t
// (terminal or truncated), so the advantage recursion restarts.
void ComputeGae(const std::vector<double>& rewards, const std::vector<double>& values,
                const std::vector<double>& next_values, const std::vector<char>& terminal,
                const std::vector<char>& episode_end, double gamma, double lambda,
                std::vector<double>* advantages, std::vector<double>* returns);

// For a batch (normalised obs: obs_dim x B, actions act_dim x B, advantages B):
// surrogate L = mean(exp(logp - logp_old) A) and its gradient wrt the policy parameters
// (flat, Params() order), evaluated at the current parameters.
struct SurrogateBatch {
  const nn::Mat* obs = nullptr;
  const nn::Mat* actions = nullptr;
  const nn::Mat* old_log_prob = nullptr;  // 1 x B
  const Eigen::VectorXd* advantages = nullptr;
};
double Surrogate(GaussianPolicy& pi, const SurrogateBatch& batch, Eigen::VectorXd* grad);

// Fisher-vector product of the mean KL at the current parameters (analytic for a diagonal
// Gaussian: J^T Sigma^-1 J v / B for the mean net via JVP + backprop, 2 v for log std)
// plus damping * v.
Eigen::VectorXd FisherVectorProduct(GaussianPolicy& pi, const nn::Mat& obs, const Eigen::VectorXd& v,
                                    double damping);

// Mean KL(old || current) over the batch; old = (mean_old, log_std_old).
double MeanKl(GaussianPolicy& pi, const nn::Mat& obs, const nn::Mat& mean_old, const nn::Mat& log_std_old);

}  // namespace copycat::rl
