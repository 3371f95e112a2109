#include "copycat/nn/hscic.h"

#include <Eigen/Cholesky>
#include <algorithm>
#include <cstdint>
#include <cstring>
#include <numeric>
#include <optional>
#include <type_traits>
#include <vector>

#include "copycat/common/check.h"
#include "copycat/common/hash.h"
#include "copycat/nn/gemm.h"

namespace copycat::nn {
namespace {

template <typename T>
using MatT = Eigen::Matrix<T, Eigen::Dynamic, Eigen::Dynamic>;
template <typename T>
using VecT = Eigen::Matrix<T, Eigen::Dynamic, 1>;

// One precision's matrices of the estimate, named as in the comments of HscicIn.
// With repeated samples, x, y and z hold the m distinct ones and `d` their counts (empty: all
// distinct); then w is V = S^{-1} W~ S^{-1} (below) and `dw` is D V.
template <typename T>
struct BuffersT {
  MatT<T> x, y, z, kx, ky, kz, a, linv, w, dw, kyw, wwt, m, g, s, grad;
  Eigen::Array<T, Eigen::Dynamic, Eigen::Dynamic> w_kyw;
  VecT<T> sq, b, row_sums, d, sqrt_d;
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
// n = 1024 in float32 the own kernel runs 1.4x Eigen's rate (docs/performance.md). Always
// fp32: the penalty's kernel matrices are not rounded to bf16 whatever the trainer's precision.
template <typename T>
void Product(const MatT<T>& a, const MatT<T>& b, MatT<T>* c) {
  if constexpr (std::is_same_v<MatT<T>, Mat>) {
    const ScopedPrecision fp32(Precision::kFp32);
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

// The estimate and its gradient with every step in T; x, y and z are B's, and B.d, if not
// empty, counts how often each column stands in the batch of n = sum(d) samples.
//
// Repeats (a batch drawn with replacement, e.g. PALR's 1024 from 1000 training windows) give
// the n x n matrices repeated rows and columns: K = P Kd P' with P the n x m selection of the
// distinct samples, D = P'P = diag(d). Then W = P V P' with V = Kd_z (D Kd_z + c I)^{-1}, and
// with S = D^{1/2}, A = S Kd_z S + c I and W~ = I - c A^{-1} (computed as W is, from A):
// V = S^{-1} W~ S^{-1}, symmetric. The estimate becomes <Kd_x, Gd> / n, Gd = D Gm D with
// Gm = Kd_y o (V D V) - 2 (V o Kd_y D V) D V + V D diag(b) V, b_k = sum_j d_j (V o Kd_y D V)_jk:
// the same products on m x m matrices (m^3 instead of n^3 flops). Each repeat of a sample gets
// 1/d of its column's gradient: at a batch whose repeats are equal, they have equal gradients.
// With B.d empty every scaling is skipped and the steps are those of the distinct case.
template <typename T>
double HscicIn(BuffersT<T>& B, const HscicOptions& o, Mat* grad_x, double scale) {
  const Eigen::Index m = B.x.cols();
  const bool repeats = B.d.size() > 0;
  const double n = repeats ? static_cast<double>(B.d.sum()) : static_cast<double>(m);
  const T sigma2 = static_cast<T>(o.sigma2);
  const T c = static_cast<T>(o.lambda * n);
  GaussianKernel(B.x, sigma2, &B.sq, &B.kx);
  GaussianKernel(B.y, sigma2, &B.sq, &B.ky);
  GaussianKernel(B.z, sigma2, &B.sq, &B.kz);
  if (repeats) {
    B.sqrt_d = B.d.cwiseSqrt();
    B.a = B.sqrt_d.asDiagonal() * B.kz * B.sqrt_d.asDiagonal();
  } else {
    B.a = B.kz;
  }
  B.a.diagonal().array() += c;
  B.llt.compute(B.a);
  COPYCAT_CHECK_ARG(B.llt.info() == Eigen::Success, "hscic: Kz + lambda n I is not positive definite in ",
                    o.double_precision ? "double" : "single", " precision (lambda ", o.lambda, ", n ", n,
                    ")");
  ConditionalMeanWeights(B, c);
  // dw: W, or D V with repeats (w becomes V).
  const MatT<T>* dw = &B.w;
  if (repeats) {
    B.w = B.sqrt_d.cwiseInverse().asDiagonal() * B.w * B.sqrt_d.cwiseInverse().asDiagonal();
    B.dw = B.d.asDiagonal() * B.w;
    dw = &B.dw;
  }
  // The estimate is linear in Kx: HSCIC = <Kx, G> / n with
  // G = Ky o WW' - 2 (W o KyW) W' + W diag(b) W', b_i = w_i' Ky w_i (the three terms of the
  // sum above, each rewritten as sum_jk Kx_jk (...)_jk); G is also n dHSCIC/dKx.
  Product(B.ky, *dw, &B.kyw);
  B.w_kyw = B.w.array() * B.kyw.array();
  if (repeats) {
    B.b.noalias() = B.w_kyw.matrix().transpose() * B.d;
  } else {
    B.b = B.w_kyw.colwise().sum().transpose();
  }
  B.wwt.setZero(m, m);
  if (repeats) {
    B.m = B.w * B.sqrt_d.asDiagonal();  // V S, as scratch: (V S)(V S)' = V D V
    B.wwt.template selfadjointView<Eigen::Lower>().rankUpdate(B.m);
  } else {
    B.wwt.template selfadjointView<Eigen::Lower>().rankUpdate(B.w);
  }
  B.wwt.template triangularView<Eigen::StrictlyUpper>() = B.wwt.transpose();
  B.m = T(-2) * B.w_kyw.matrix() + B.w * B.b.asDiagonal();
  Product(B.m, *dw, &B.g);  // = M W' (W is symmetric), or M D V
  B.g.array() += B.ky.array() * B.wwt.array();
  if (repeats) B.g = B.d.asDiagonal() * B.g * B.d.asDiagonal();
  const double value = static_cast<double>((B.kx.array() * B.g.array()).sum()) / n;
  if (grad_x != nullptr) {
    // S_jk = (G_jk + G_kj) Kx_jk / n; dL/dx_j = (-2 / sigma2) sum_k S_jk (x_j - x_k).
    B.s = ((B.g + B.g.transpose()).array() * B.kx.array()).matrix() / static_cast<T>(n);
    // The row sums evaluated first: inside the product Eigen would recompute them per element.
    B.row_sums.noalias() = B.s.rowwise().sum();
    B.grad = B.x * B.row_sums.asDiagonal();
    B.grad.noalias() -= B.x * B.s;
    B.grad *= static_cast<T>(-2.0 / o.sigma2 * scale);
    if (repeats) B.grad.array().rowwise() /= B.d.transpose().array();
  }
  return value;
}

// The batch's repeated samples: column j of the batch is distinct sample group[j], whose first
// column is first[group[j]]; hash and order are scratch.
struct Repeats {
  std::vector<Eigen::Index> order, group, first;
  std::vector<uint64_t> hash;
};

// Groups the columns of the batch that are equal in x, y and z, bit for bit. Returns the
// number of distinct samples; b.group[j] numbers them in order of first appearance.
Eigen::Index GroupRepeats(const Mat& x, const Mat& y, const Mat& z, Repeats& b) {
  const Eigen::Index n = x.cols();
  const Mat* parts[] = {&x, &y, &z};
  b.hash.resize(n);
  for (Eigen::Index j = 0; j < n; ++j) {
    uint64_t h = kFnv1aOffset;
    for (const Mat* u : parts)
      h = Fnv1a(u->col(j).data(), sizeof(Scalar) * static_cast<size_t>(u->rows()), h);
    b.hash[j] = h;
  }
  const auto equal = [&](Eigen::Index i, Eigen::Index j) {
    for (const Mat* u : parts) {
      if (std::memcmp(u->col(i).data(), u->col(j).data(), sizeof(Scalar) * u->rows()) != 0) return false;
    }
    return true;
  };
  b.order.resize(n);
  std::iota(b.order.begin(), b.order.end(), Eigen::Index{0});
  // By hash, then by column: equal columns are neighbours, in order of appearance.
  std::sort(b.order.begin(), b.order.end(), [&](Eigen::Index i, Eigen::Index j) {
    return b.hash[i] != b.hash[j] ? b.hash[i] < b.hash[j] : i < j;
  });
  b.group.assign(n, -1);
  b.first.clear();
  for (Eigen::Index s = 0; s < n; ++s) {
    const Eigen::Index j = b.order[s];
    if (b.group[j] >= 0) continue;  // a repeat of an earlier column
    b.group[j] = j;                 // the first of a sample; its repeats follow, same hash
    for (Eigen::Index t = s + 1; t < n && b.hash[b.order[t]] == b.hash[j]; ++t) {
      const Eigen::Index k = b.order[t];
      if (b.group[k] == -1 && equal(j, k)) b.group[k] = j;  // j's column, for now
    }
  }
  // Renumber: each distinct sample by its first column's rank.
  for (Eigen::Index j = 0; j < n; ++j) {
    if (b.group[j] == j) {
      b.group[j] = static_cast<Eigen::Index>(b.first.size());
      b.first.push_back(j);
    } else {
      b.group[j] = b.group[b.group[j]];
    }
  }
  return static_cast<Eigen::Index>(b.first.size());
}

}  // namespace

struct HscicWorkspace::Buffers {
  BuffersT<float> f;
  BuffersT<double> d;
  Repeats repeats;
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
  HscicWorkspace::Buffers& ws_b = *ws.buffers_;
  Repeats& b = ws_b.repeats;
  const Eigen::Index m = o.merge_repeats ? GroupRepeats(x, y, z, b) : n;
  auto run = [&](auto& buffers) {
    using T = typename std::decay_t<decltype(buffers.x)>::Scalar;
    if (m == n) {
      buffers.x = x.cast<T>();
      buffers.y = y.cast<T>();
      buffers.z = z.cast<T>();
      buffers.d.resize(0);
    } else {
      buffers.x.resize(x.rows(), m);
      buffers.y.resize(y.rows(), m);
      buffers.z.resize(z.rows(), m);
      buffers.d.setZero(m);
      for (Eigen::Index j = 0; j < n; ++j) buffers.d(b.group[j]) += T(1);
      for (Eigen::Index k = 0; k < m; ++k) {
        buffers.x.col(k) = x.col(b.first[k]).template cast<T>();
        buffers.y.col(k) = y.col(b.first[k]).template cast<T>();
        buffers.z.col(k) = z.col(b.first[k]).template cast<T>();
      }
    }
    const double value = HscicIn(buffers, o, grad_x, scale);
    if (grad_x != nullptr) {
      EnsureShape(*grad_x, x.rows(), n);
      if (m == n) {
        *grad_x = buffers.grad.template cast<Scalar>();
      } else {
        for (Eigen::Index j = 0; j < n; ++j)
          grad_x->col(j) = buffers.grad.col(b.group[j]).template cast<Scalar>();
      }
    }
    return value;
  };
  return o.double_precision ? run(ws_b.d) : run(ws_b.f);
}

}  // namespace copycat::nn
