#include "copycat/nn/hscic.h"

#include <Eigen/Cholesky>
#include <algorithm>
#include <optional>
#include <type_traits>

#include "copycat/common/check.h"
#include "copycat/nn/gemm.h"

namespace copycat::nn {
namespace {

template <typename T>
using MatT = Eigen::Matrix<T, Eigen::Dynamic, Eigen::Dynamic>;
template <typename T>
using VecT = Eigen::Matrix<T, Eigen::Dynamic, 1>;

// One precision's matrices of the estimate, named as in the comments of HscicIn.
template <typename T>
struct BuffersT {
  MatT<T> x, y, z, kx, ky, kz, a, linv, w, kyw, wwt, m, g, s, grad;
  Eigen::Array<T, Eigen::Dynamic, Eigen::Dynamic> w_kyw;
  VecT<T> sq, b, row_sums;
  Eigen::LLT<MatT<T>> llt;
};

// k_ab = exp(-|u_a - u_b|^2 / sigma2) over the columns of u; `sq` is scratch.
template <typename T>
void GaussianKernel(const MatT<T>& u, T sigma2, VecT<T>* sq, MatT<T>* k) {
  sq->noalias() = u.colwise().squaredNorm().transpose();
  k->noalias() = T(-2) * u.transpose() * u;
  k->colwise() += *sq;
  k->rowwise() += sq->transpose();
  *k = (-k->array().max(T(0)) / sigma2).exp().matrix();
}

// c = a b, on the own kernel (nn/gemm.h) in the build's Scalar, else Eigen's product: at
// n = 1024 in float32 the own kernel runs 1.4x Eigen's rate (docs/performance.md).
template <typename T>
void Product(const MatT<T>& a, const MatT<T>& b, MatT<T>* c) {
  if constexpr (std::is_same_v<MatT<T>, Mat>) {
    MatMul(a, b, c);
  } else {
    c->noalias() = a * b;
  }
}

// W = Kz (Kz + c I)^{-1} from B.llt, the Cholesky factor L of Kz + c I. Kz and (Kz + c I)^{-1}
// commute, so W is symmetric and equals I - c P with P = (Kz + c I)^{-1} = L^{-T} L^{-1}.
// Both triangular steps skip the blocks that are known to be zero: L^{-1} one block of columns
// at a time (block j is zero above its diagonal block), then P as a sum over L^{-1}'s blocks of
// rows (block k is zero right of its diagonal block). About n^3 flops with the factorisation,
// against 2.3 n^3 for solving L L' W = Kz with n right-hand sides.
template <typename T>
void ConditionalMeanWeights(BuffersT<T>& B, T c) {
  constexpr Eigen::Index kBlock = 128;
  const Eigen::Index n = B.kz.rows();
  const auto& l = B.llt.matrixLLT();
  B.linv.setZero(n, n);
  for (Eigen::Index j = 0; j < n; j += kBlock) {
    const Eigen::Index rest = n - j, cols = std::min(kBlock, rest);
    B.linv.block(j, j, cols, cols).setIdentity();
    l.block(j, j, rest, rest)
        .template triangularView<Eigen::Lower>()
        .solveInPlace(B.linv.block(j, j, rest, cols));
  }
  B.w.setZero(n, n);
  for (Eigen::Index k = 0; k < n; k += kBlock) {
    const Eigen::Index rows = std::min(kBlock, n - k), cols = k + rows;
    B.w.topLeftCorner(cols, cols)
        .template selfadjointView<Eigen::Lower>()
        .rankUpdate(B.linv.block(k, 0, rows, cols).transpose(), -c);
  }
  B.w.template triangularView<Eigen::StrictlyUpper>() = B.w.transpose();
  B.w.diagonal().array() += T(1);
}

// The estimate and its gradient with every step in T; x, y and z are B's.
template <typename T>
double HscicIn(BuffersT<T>& B, const HscicOptions& o, Mat* grad_x, double scale) {
  const Eigen::Index n = B.x.cols();
  const T sigma2 = static_cast<T>(o.sigma2);
  GaussianKernel(B.x, sigma2, &B.sq, &B.kx);
  GaussianKernel(B.y, sigma2, &B.sq, &B.ky);
  GaussianKernel(B.z, sigma2, &B.sq, &B.kz);
  B.a = B.kz;
  B.a.diagonal().array() += static_cast<T>(o.lambda * static_cast<double>(n));
  B.llt.compute(B.a);
  COPYCAT_CHECK_ARG(B.llt.info() == Eigen::Success, "hscic: Kz + lambda n I is not positive definite in ",
                    o.double_precision ? "double" : "single", " precision (lambda ", o.lambda, ", n ", n,
                    ")");
  ConditionalMeanWeights(B, static_cast<T>(o.lambda * static_cast<double>(n)));
  // The estimate is linear in Kx: HSCIC = <Kx, G> / n with
  // G = Ky o WW' - 2 (W o KyW) W' + W diag(b) W', b_i = w_i' Ky w_i (the three terms of the
  // sum above, each rewritten as sum_jk Kx_jk (...)_jk); G is also n dHSCIC/dKx.
  Product(B.ky, B.w, &B.kyw);
  B.w_kyw = B.w.array() * B.kyw.array();
  B.b = B.w_kyw.colwise().sum().transpose();
  B.wwt.setZero(n, n);
  B.wwt.template selfadjointView<Eigen::Lower>().rankUpdate(B.w);
  B.wwt.template triangularView<Eigen::StrictlyUpper>() = B.wwt.transpose();
  B.m = T(-2) * B.w_kyw.matrix() + B.w * B.b.asDiagonal();
  Product(B.m, B.w, &B.g);  // = M W': W is symmetric
  B.g.array() += B.ky.array() * B.wwt.array();
  const double nd = static_cast<double>(n);
  const double value = static_cast<double>((B.kx.array() * B.g.array()).sum()) / nd;
  if (grad_x != nullptr) {
    // S_jk = (G_jk + G_kj) Kx_jk / n; dL/dx_j = (-2 / sigma2) sum_k S_jk (x_j - x_k).
    B.s = ((B.g + B.g.transpose()).array() * B.kx.array()).matrix() / static_cast<T>(nd);
    // The row sums evaluated first: inside the product Eigen would recompute them per element.
    B.row_sums.noalias() = B.s.rowwise().sum();
    B.grad = B.x * B.row_sums.asDiagonal();
    B.grad.noalias() -= B.x * B.s;
    B.grad *= static_cast<T>(-2.0 / o.sigma2 * scale);
    EnsureShape(*grad_x, B.x.rows(), n);
    *grad_x = B.grad.template cast<Scalar>();
  }
  return value;
}

}  // namespace

struct HscicWorkspace::Buffers {
  BuffersT<float> f;
  BuffersT<double> d;
};

HscicWorkspace::HscicWorkspace() : buffers_(std::make_unique<Buffers>()) {}
HscicWorkspace::~HscicWorkspace() = default;
HscicWorkspace::HscicWorkspace(const HscicWorkspace&) : HscicWorkspace() {}
HscicWorkspace& HscicWorkspace::operator=(const HscicWorkspace&) { return *this; }

double Hscic(const Mat& x, const Mat& y, const Mat& z, const HscicOptions& o, Mat* grad_x, double scale,
             HscicWorkspace* workspace) {
  const Eigen::Index n = x.cols();
  COPYCAT_CHECK_ARG(n >= 2 && y.cols() == n && z.cols() == n,
                    "hscic: X, Y and Z need the same n >= 2 columns (", x.cols(), ", ", y.cols(), ", ",
                    z.cols(), ")");
  COPYCAT_CHECK_ARG(o.sigma2 > 0 && o.lambda > 0, "hscic: sigma2 and lambda must be positive");
  std::optional<HscicWorkspace> local;
  HscicWorkspace& ws = workspace != nullptr ? *workspace : local.emplace();
  auto run = [&](auto& buffers) {
    using T = typename std::decay_t<decltype(buffers.x)>::Scalar;
    buffers.x = x.cast<T>();
    buffers.y = y.cast<T>();
    buffers.z = z.cast<T>();
    return HscicIn(buffers, o, grad_x, scale);
  };
  return o.double_precision ? run(ws.buffers_->d) : run(ws.buffers_->f);
}

}  // namespace copycat::nn
