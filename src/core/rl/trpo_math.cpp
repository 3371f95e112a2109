#include "copycat/rl/trpo_math.h"

#include <cmath>

#include "copycat/common/check.h"
#include "copycat/nn/loss.h"

namespace copycat::rl {

Eigen::VectorXd ConjugateGradient(const std::function<Eigen::VectorXd(const Eigen::VectorXd&)>& Av,
                                  const Eigen::VectorXd& b, int iterations, double residual_tol) {
  Eigen::VectorXd x = Eigen::VectorXd::Zero(b.size()), r = b, p = b;
  double rr = r.squaredNorm();
  for (int i = 0; i < iterations && rr > residual_tol; ++i) {
    const Eigen::VectorXd Ap = Av(p);
    const double alpha = rr / p.dot(Ap);
    x += alpha * p;
    r -= alpha * Ap;
    const double rr_new = r.squaredNorm();
    p = r + (rr_new / rr) * p;
    rr = rr_new;
  }
  return x;
}

void ComputeGae(const std::vector<double>& rewards, const std::vector<double>& values,
                const std::vector<double>& next_values, const std::vector<char>& terminal,
                const std::vector<char>& episode_end, double gamma, double lambda,
                std::vector<double>* advantages, std::vector<double>* returns) {
  const size_t n = rewards.size();
  advantages->assign(n, 0.0);
  returns->assign(n, 0.0);
  double next_adv = 0.0;
  for (size_t k = n; k-- > 0;) {
    const double next_v = terminal[k] ? 0.0 : next_values[k];
    const double delta = rewards[k] + gamma * next_v - values[k];
    const double carry = episode_end[k] || k + 1 == n ? 0.0 : next_adv;
    next_adv = delta + gamma * lambda * carry;
    (*advantages)[k] = next_adv;
    (*returns)[k] = next_adv + values[k];
  }
}

// d logp / d mean = (a - mu) / sigma^2; d logp / d log_std = ((a - mu) / sigma)^2 - 1.
double Surrogate(GaussianPolicy& pi, const SurrogateBatch& b, Eigen::VectorXd* grad) {
  const nn::Mat& mu = pi.Mean(*b.obs);
  nn::Mat logp;
  nn::GaussianLogLikelihood(mu, pi.log_std(), *b.actions, &logp);
  const Eigen::Index n = b.obs->cols();
  const auto inv_var = (-2 * pi.log_std().col(0).array()).exp().cast<double>();
  double surr = 0;
  nn::Mat dmu(pi.act_dim(), n);
  Eigen::VectorXd dlog_std = Eigen::VectorXd::Zero(pi.act_dim());
  for (Eigen::Index j = 0; j < n; ++j) {
    const double ratio = std::exp(static_cast<double>(logp(0, j)) - (*b.old_log_prob)(0, j));
    const double w = ratio * (*b.advantages)[j] / static_cast<double>(n);
    surr += w;
    for (int i = 0; i < pi.act_dim(); ++i) {
      const double diff = (*b.actions)(i, j) - mu(i, j);
      dmu(i, j) = static_cast<nn::Scalar>(w * diff * inv_var[i]);
      dlog_std[i] += w * (diff * diff * inv_var[i] - 1.0);
    }
  }
  if (grad != nullptr) {
    pi.mean_net().Backward(dmu, false, true);
    auto params = pi.Params();
    for (int i = 0; i < pi.act_dim(); ++i) pi.log_std_grad()(i, 0) = static_cast<nn::Scalar>(dlog_std[i]);
    nn::Vec flat;
    nn::FlattenGrads(params, &flat);
    *grad = flat.cast<double>();
  }
  return surr;
}

Eigen::VectorXd FisherVectorProduct(GaussianPolicy& pi, const nn::Mat& obs, const Eigen::VectorXd& v,
                                    double damping) {
  auto params = pi.Params();
  const size_t np = params.size() - 1;  // the last one is log std
  std::vector<nn::Mat> tangents;
  tangents.reserve(np);
  Eigen::Index k = 0;
  for (size_t i = 0; i < np; ++i) {
    const nn::Mat& shape = *params[i].value;
    tangents.push_back(
        Eigen::Map<const Eigen::MatrixXd>(v.data() + k, shape.rows(), shape.cols()).cast<nn::Scalar>());
    k += shape.size();
  }
  std::vector<const nn::Mat*> tptr;
  for (auto& t : tangents) tptr.push_back(&t);
  pi.mean_net().Forward(obs, nn::Mode::kEval);
  nn::Mat jv;
  pi.mean_net().JvpParams(tptr, &jv);
  const Eigen::Index n = obs.cols();
  const auto inv_var = (-2 * pi.log_std().col(0).array()).exp();
  jv.array().colwise() *= inv_var / static_cast<nn::Scalar>(n);
  pi.mean_net().Backward(jv, false, true);
  nn::Vec flat;
  nn::FlattenGrads(params, &flat);
  Eigen::VectorXd out = flat.cast<double>();
  out.tail(pi.act_dim()) = 2.0 * v.tail(pi.act_dim());
  return out + damping * v;
}

double MeanKl(GaussianPolicy& pi, const nn::Mat& obs, const nn::Mat& mean_old, const nn::Mat& log_std_old) {
  const nn::Mat& mu = pi.Mean(obs);
  return nn::GaussianKl(mean_old, log_std_old, mu, pi.log_std());
}

}  // namespace copycat::rl
