#include "copycat/nn/hscic.h"

#include <Eigen/Cholesky>

#include "copycat/common/check.h"

namespace copycat::nn {
namespace {

// K_ab = exp(-|u_a - u_b|^2 / sigma2) over the columns of u.
Eigen::MatrixXd GaussianKernel(const Mat& u, double sigma2) {
  const Eigen::MatrixXd d = u.cast<double>();
  const Eigen::VectorXd sq = d.colwise().squaredNorm().transpose();
  Eigen::MatrixXd k = -2.0 * d.transpose() * d;
  k.colwise() += sq;
  k.rowwise() += sq.transpose();
  return (-k.array().max(0.0) / sigma2).exp().matrix();
}

}  // namespace

double Hscic(const Mat& x, const Mat& y, const Mat& z, const HscicOptions& o, Mat* grad_x, double scale) {
  const Eigen::Index n = x.cols();
  COPYCAT_CHECK_ARG(n >= 2 && y.cols() == n && z.cols() == n,
                    "hscic: X, Y and Z need the same n >= 2 columns (", x.cols(), ", ", y.cols(), ", ",
                    z.cols(), ")");
  COPYCAT_CHECK_ARG(o.sigma2 > 0 && o.lambda > 0, "hscic: sigma2 and lambda must be positive");
  const Eigen::MatrixXd kx = GaussianKernel(x, o.sigma2), ky = GaussianKernel(y, o.sigma2),
                        kz = GaussianKernel(z, o.sigma2);
  Eigen::MatrixXd a = kz;
  a.diagonal().array() += o.lambda * static_cast<double>(n);
  const Eigen::MatrixXd w = a.llt().solve(kz);
  // The estimate is linear in Kx: HSCIC = <Kx, G> / n with
  // G = Ky o WW' - 2 (W o KyW) W' + W diag(b) W', b_i = w_i' Ky w_i (the three terms of the
  // sum above, each rewritten as sum_jk Kx_jk (...)_jk); G is also n dHSCIC/dKx.
  const Eigen::MatrixXd kyw = ky * w;
  const Eigen::ArrayXXd w_kyw = w.array() * kyw.array();
  const Eigen::VectorXd b = w_kyw.colwise().sum().transpose();
  Eigen::MatrixXd wwt = Eigen::MatrixXd::Zero(n, n);
  wwt.selfadjointView<Eigen::Lower>().rankUpdate(w);
  wwt.triangularView<Eigen::StrictlyUpper>() = wwt.transpose();
  const Eigen::MatrixXd m = -2.0 * w_kyw.matrix() + w * b.asDiagonal();
  Eigen::MatrixXd g = m * w.transpose();
  g.array() += ky.array() * wwt.array();
  const double nd = static_cast<double>(n);
  const double value = (kx.array() * g.array()).sum() / nd;
  if (grad_x != nullptr) {
    // S_jk = (G_jk + G_kj) Kx_jk / n; dL/dx_j = (-2 / sigma2) sum_k S_jk (x_j - x_k).
    const Eigen::MatrixXd s = ((g + g.transpose()).array() * kx.array()).matrix() / nd;
    const Eigen::MatrixXd xd = x.cast<double>();
    Eigen::MatrixXd grad = xd * s.rowwise().sum().asDiagonal();
    grad -= xd * s;
    grad *= -2.0 / o.sigma2 * scale;
    EnsureShape(*grad_x, x.rows(), n);
    *grad_x = grad.cast<Scalar>();
  }
  return value;
}

}  // namespace copycat::nn
