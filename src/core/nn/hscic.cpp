#include "copycat/nn/hscic.h"

#include <Eigen/Cholesky>

#include "copycat/common/check.h"

namespace copycat::nn {
namespace {

template <typename T>
using MatT = Eigen::Matrix<T, Eigen::Dynamic, Eigen::Dynamic>;

// K_ab = exp(-|u_a - u_b|^2 / sigma2) over the columns of u.
template <typename T>
MatT<T> GaussianKernel(const MatT<T>& u, T sigma2) {
  const Eigen::Matrix<T, Eigen::Dynamic, 1> sq = u.colwise().squaredNorm().transpose();
  MatT<T> k = T(-2) * u.transpose() * u;
  k.colwise() += sq;
  k.rowwise() += sq.transpose();
  return (-k.array().max(T(0)) / sigma2).exp().matrix();
}

// The estimate and its gradient with every step in T.
template <typename T>
double HscicIn(const MatT<T>& x, const MatT<T>& y, const MatT<T>& z, const HscicOptions& o, Mat* grad_x,
               double scale) {
  const Eigen::Index n = x.cols();
  const T sigma2 = static_cast<T>(o.sigma2);
  const MatT<T> kx = GaussianKernel(x, sigma2), ky = GaussianKernel(y, sigma2),
                kz = GaussianKernel(z, sigma2);
  MatT<T> a = kz;
  a.diagonal().array() += static_cast<T>(o.lambda * static_cast<double>(n));
  const Eigen::LLT<MatT<T>> llt(a);
  COPYCAT_CHECK_ARG(llt.info() == Eigen::Success, "hscic: Kz + lambda n I is not positive definite in ",
                    o.double_precision ? "double" : "single", " precision (lambda ", o.lambda, ", n ", n,
                    ")");
  const MatT<T> w = llt.solve(kz);
  // The estimate is linear in Kx: HSCIC = <Kx, G> / n with
  // G = Ky o WW' - 2 (W o KyW) W' + W diag(b) W', b_i = w_i' Ky w_i (the three terms of the
  // sum above, each rewritten as sum_jk Kx_jk (...)_jk); G is also n dHSCIC/dKx.
  const MatT<T> kyw = ky * w;
  const Eigen::Array<T, Eigen::Dynamic, Eigen::Dynamic> w_kyw = w.array() * kyw.array();
  const Eigen::Matrix<T, Eigen::Dynamic, 1> b = w_kyw.colwise().sum().transpose();
  MatT<T> wwt = MatT<T>::Zero(n, n);
  wwt.template selfadjointView<Eigen::Lower>().rankUpdate(w);
  wwt.template triangularView<Eigen::StrictlyUpper>() = wwt.transpose();
  const MatT<T> m = T(-2) * w_kyw.matrix() + w * b.asDiagonal();
  MatT<T> g = m * w.transpose();
  g.array() += ky.array() * wwt.array();
  const double nd = static_cast<double>(n);
  const double value = static_cast<double>((kx.array() * g.array()).sum()) / nd;
  if (grad_x != nullptr) {
    // S_jk = (G_jk + G_kj) Kx_jk / n; dL/dx_j = (-2 / sigma2) sum_k S_jk (x_j - x_k).
    const MatT<T> s = ((g + g.transpose()).array() * kx.array()).matrix() / static_cast<T>(nd);
    // The row sums evaluated first: inside the product Eigen would recompute them per element.
    const Eigen::Matrix<T, Eigen::Dynamic, 1> row_sums = s.rowwise().sum();
    MatT<T> grad = x * row_sums.asDiagonal();
    grad.noalias() -= x * s;
    grad *= static_cast<T>(-2.0 / o.sigma2 * scale);
    EnsureShape(*grad_x, x.rows(), n);
    *grad_x = grad.template cast<Scalar>();
  }
  return value;
}

}  // namespace

double Hscic(const Mat& x, const Mat& y, const Mat& z, const HscicOptions& o, Mat* grad_x, double scale) {
  const Eigen::Index n = x.cols();
  COPYCAT_CHECK_ARG(n >= 2 && y.cols() == n && z.cols() == n,
                    "hscic: X, Y and Z need the same n >= 2 columns (", x.cols(), ", ", y.cols(), ", ",
                    z.cols(), ")");
  COPYCAT_CHECK_ARG(o.sigma2 > 0 && o.lambda > 0, "hscic: sigma2 and lambda must be positive");
  if (o.double_precision)
    return HscicIn<double>(x.cast<double>(), y.cast<double>(), z.cast<double>(), o, grad_x, scale);
  return HscicIn<float>(x.cast<float>(), y.cast<float>(), z.cast<float>(), o, grad_x, scale);
}

}  // namespace copycat::nn
