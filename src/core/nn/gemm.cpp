#include "copycat/nn/gemm.h"

#include <algorithm>
#include <atomic>
#include <cstdint>
#include <cstring>
#include <vector>

#include "copycat/common/check.h"
#include "copycat/nn/profile.h"
#include "gemm_kernels.h"

#if !defined(COPYCAT_NN_DOUBLE)
#include <immintrin.h>
#endif

namespace copycat::nn {
namespace {

#if !defined(COPYCAT_NN_DOUBLE) && defined(__AVX__)
// One 8 x 8 tile: dst(q, r) = src(r, q) for r, q < 8, column-major with leading dimensions
// ldi and ldo, transposed in ymm registers (unpack, shuffle, lane permute).
inline void Tile8(const float* src, Eigen::Index ldi, float* dst, Eigen::Index ldo) {
  __m256 r0 = _mm256_loadu_ps(src), r1 = _mm256_loadu_ps(src + ldi), r2 = _mm256_loadu_ps(src + 2 * ldi),
         r3 = _mm256_loadu_ps(src + 3 * ldi), r4 = _mm256_loadu_ps(src + 4 * ldi),
         r5 = _mm256_loadu_ps(src + 5 * ldi), r6 = _mm256_loadu_ps(src + 6 * ldi),
         r7 = _mm256_loadu_ps(src + 7 * ldi);
  const __m256 t0 = _mm256_unpacklo_ps(r0, r1), t1 = _mm256_unpackhi_ps(r0, r1);
  const __m256 t2 = _mm256_unpacklo_ps(r2, r3), t3 = _mm256_unpackhi_ps(r2, r3);
  const __m256 t4 = _mm256_unpacklo_ps(r4, r5), t5 = _mm256_unpackhi_ps(r4, r5);
  const __m256 t6 = _mm256_unpacklo_ps(r6, r7), t7 = _mm256_unpackhi_ps(r6, r7);
  const __m256 u0 = _mm256_shuffle_ps(t0, t2, 0x44), u1 = _mm256_shuffle_ps(t0, t2, 0xEE);
  const __m256 u2 = _mm256_shuffle_ps(t1, t3, 0x44), u3 = _mm256_shuffle_ps(t1, t3, 0xEE);
  const __m256 u4 = _mm256_shuffle_ps(t4, t6, 0x44), u5 = _mm256_shuffle_ps(t4, t6, 0xEE);
  const __m256 u6 = _mm256_shuffle_ps(t5, t7, 0x44), u7 = _mm256_shuffle_ps(t5, t7, 0xEE);
  r0 = _mm256_permute2f128_ps(u0, u4, 0x20), r1 = _mm256_permute2f128_ps(u1, u5, 0x20);
  r2 = _mm256_permute2f128_ps(u2, u6, 0x20), r3 = _mm256_permute2f128_ps(u3, u7, 0x20);
  r4 = _mm256_permute2f128_ps(u0, u4, 0x31), r5 = _mm256_permute2f128_ps(u1, u5, 0x31);
  r6 = _mm256_permute2f128_ps(u2, u6, 0x31), r7 = _mm256_permute2f128_ps(u3, u7, 0x31);
  _mm256_storeu_ps(dst, r0), _mm256_storeu_ps(dst + ldo, r1), _mm256_storeu_ps(dst + 2 * ldo, r2);
  _mm256_storeu_ps(dst + 3 * ldo, r3), _mm256_storeu_ps(dst + 4 * ldo, r4);
  _mm256_storeu_ps(dst + 5 * ldo, r5), _mm256_storeu_ps(dst + 6 * ldo, r6);
  _mm256_storeu_ps(dst + 7 * ldo, r7);
}

// out (cols x rows, leading dimension ldo) = in (rows x cols, leading dimension ldi)^T, both
// column-major: 8 x 8 tiles, two side by side (16 columns of in), so that each tile row
// writes a whole 64-byte line of out (300 x 64: 2.04 -> 1.45 us on the Zen 5 VM); the edges
// one entry at a time. A copy: exact.
void TransposeInto(Eigen::Index rows, Eigen::Index cols, const float* in, Eigen::Index ldi, float* out,
                   Eigen::Index ldo) {
  const Eigen::Index r8 = rows - rows % 8, c8 = cols - cols % 8;
  for (Eigen::Index j = 0; j < c8; j += 16) {
    const bool pair = j + 16 <= c8;
    for (Eigen::Index i = 0; i < r8; i += 8) {
      Tile8(in + i + j * ldi, ldi, out + j + i * ldo, ldo);
      if (pair) Tile8(in + i + (j + 8) * ldi, ldi, out + j + 8 + i * ldo, ldo);
    }
    for (Eigen::Index q = j; q < j + (pair ? 16 : 8); ++q) {
      for (Eigen::Index i = r8; i < rows; ++i) out[q + i * ldo] = in[i + q * ldi];
    }
  }
  for (Eigen::Index q = c8; q < cols; ++q) {
    for (Eigen::Index i = 0; i < rows; ++i) out[q + i * ldo] = in[i + q * ldi];
  }
}
#define COPYCAT_FAST_TRANSPOSE 1
#else
#define COPYCAT_FAST_TRANSPOSE 0
#endif

// The own kernel of a GemmKernel: nullptr for Eigen, for the float64 build and for a kernel
// not built in.
detail::GemmFn KernelFn(GemmKernel kernel) {
#if defined(COPYCAT_NN_DOUBLE)
  (void)kernel;
  return nullptr;
#else
  switch (kernel) {
    case GemmKernel::kAvx512:
      return detail::kGemmAvx512;
    case GemmKernel::kAvx2:
      return detail::kGemmAvx2;
    case GemmKernel::kEigen:
      break;
  }
  return nullptr;
#endif
}

GemmKernel BestKernel() {
  for (GemmKernel k : {GemmKernel::kAvx512, GemmKernel::kAvx2}) {
    if (KernelFn(k) != nullptr) return k;
  }
  return GemmKernel::kEigen;
}

std::atomic<GemmKernel> g_kernel{BestKernel()};
thread_local Precision t_precision = Precision::kFp32;

// The own kernel for products of this shape (rows x cols of C, inner size), or nullptr: the
// bf16 kernel when the thread asks for it, else the active fp32 kernel.
constexpr Eigen::Index kMinRows = 16, kMinCols = 8, kMinInner = 8;
detail::GemmFn KernelFor(Eigen::Index rows, Eigen::Index cols, Eigen::Index inner) {
  if (rows < kMinRows || cols < kMinCols || inner < kMinInner) return nullptr;
#if !defined(COPYCAT_NN_DOUBLE)
  if (t_precision == Precision::kBf16) return detail::kGemmBf16;  // checked by ScopedPrecision
#endif
  return KernelFn(g_kernel.load(std::memory_order_relaxed));
}

// Under kBf16 the products the own kernel does not take (Eigen's) get bf16-rounded operands
// too, so that every product of the thread has the same contract. *out = m rounded to bf16
// (round to nearest even; NaN stays NaN), held in `scratch`; m itself under kFp32.
const Mat& Operand(const Mat& m, Mat* scratch) {
#if !defined(COPYCAT_NN_DOUBLE)
  if (t_precision == Precision::kBf16) {
    EnsureShape(*scratch, m.rows(), m.cols());
    const float* __restrict in = m.data();
    float* __restrict out = scratch->data();
    for (Eigen::Index i = 0; i < m.size(); ++i) {
      uint32_t u;
      std::memcpy(&u, in + i, sizeof(u));
      const bool nan = (u & 0x7FFFFFFFu) > 0x7F800000u;
      u = nan ? (u | 0x00400000u) : u + 0x7FFFu + ((u >> 16) & 1u);
      u &= 0xFFFF0000u;
      std::memcpy(out + i, &u, sizeof(u));
    }
    return *scratch;
  }
#endif
  (void)scratch;
  return m;
}
thread_local Mat t_round_a, t_round_b;

}  // namespace

const char* Name(GemmKernel kernel) {
  switch (kernel) {
    case GemmKernel::kEigen:
      return "eigen";
    case GemmKernel::kAvx2:
      return "avx2";
    case GemmKernel::kAvx512:
      return "avx512";
  }
  return "?";
}

GemmKernel GemmKernelNamed(const std::string& name) {
  for (GemmKernel k : {GemmKernel::kEigen, GemmKernel::kAvx2, GemmKernel::kAvx512}) {
    if (name == Name(k)) return k;
  }
  throw InvalidArgument(StrCat("unknown GEMM kernel '", name, "'; expected one of: eigen, avx2, avx512"));
}

std::vector<GemmKernel> AvailableGemmKernels() {
  std::vector<GemmKernel> kernels{GemmKernel::kEigen};
  for (GemmKernel k : {GemmKernel::kAvx2, GemmKernel::kAvx512}) {
    if (KernelFn(k) != nullptr) kernels.push_back(k);
  }
  return kernels;
}

GemmKernel ActiveGemmKernel() { return g_kernel.load(std::memory_order_relaxed); }

void SetGemmKernel(GemmKernel kernel) {
  const auto available = AvailableGemmKernels();
  COPYCAT_CHECK_ARG(std::find(available.begin(), available.end(), kernel) != available.end(), "GEMM kernel '",
                    Name(kernel),
                    "' is not built into this binary (it needs the instruction set at build time)");
  g_kernel.store(kernel, std::memory_order_relaxed);
}

std::atomic<bool> g_bf16_enabled{true};

bool Bf16Available() {
#if defined(COPYCAT_NN_DOUBLE)
  return false;
#else
  return g_bf16_enabled.load(std::memory_order_relaxed) && detail::kGemmBf16 != nullptr &&
         detail::CpuHasBf16();
#endif
}

void SetBf16Enabled(bool enabled) { g_bf16_enabled.store(enabled, std::memory_order_relaxed); }

Precision ThreadPrecision() { return t_precision; }

ScopedPrecision::ScopedPrecision(Precision precision) : saved_(t_precision) {
  if (precision == Precision::kBf16 && !Bf16Available()) {
#if defined(COPYCAT_NN_DOUBLE)
    throw FailedPrecondition("precision bf16: not in the float64 build");
#else
    throw FailedPrecondition(
        detail::kGemmBf16 == nullptr
            ? "precision bf16: this binary was built without AVX-512 (the bf16 kernel needs AVX-512 at build "
              "time and AVX512_BF16 on the CPU); use fp32"
        : !g_bf16_enabled.load(std::memory_order_relaxed)
            ? "precision bf16: switched off in this process (nn::SetBf16Enabled); use fp32"
            : "precision bf16: this CPU has no AVX512_BF16 (see the avx512_bf16 flag in /proc/cpuinfo); use "
              "fp32");
#endif
  }
  t_precision = precision;
}

ScopedPrecision::~ScopedPrecision() { t_precision = saved_; }

bool UsesOwnKernel(Eigen::Index rows, Eigen::Index cols, Eigen::Index inner) {
  return KernelFor(rows, cols, inner) != nullptr;
}

void Transpose(const Mat& in, Mat* out) {
  const profile::Scope scope("transpose");
  EnsureShape(*out, in.cols(), in.rows());
#if COPYCAT_FAST_TRANSPOSE
  TransposeInto(in.rows(), in.cols(), in.data(), in.rows(), out->data(), out->rows());
#else
  *out = in.transpose();
#endif
}

void Bf16Weights::Size(const Mat& w) {
  if (w.rows() == rows_ && w.cols() == cols_) return;
#if defined(COPYCAT_NN_DOUBLE)
  throw FailedPrecondition("bf16 weight copies: not in the float64 build");
#else
  rows_ = w.rows(), cols_ = w.cols();
  // Zero: the panels' rows beyond the matrix stay so.
  forward_.assign(static_cast<size_t>(detail::Bf16PanelWords(rows_, cols_)), 0);
  backward_.assign(static_cast<size_t>(cols_ * ((rows_ + 1) / 2)), 0);
  fresh_ = false;
#endif
}

void Bf16Weights::Refresh(const Mat& w, Eigen::Index j0, Eigen::Index j1) {
  Size(w);
  if (j0 % kRefreshColumns != 0 || j0 < 0 || j1 > w.cols())
    throw FailedPrecondition(StrCat("bf16 weight copies: columns [", j0, ", ", j1, ") of ", w.cols()));
#if !defined(COPYCAT_NN_DOUBLE)  // (Size has thrown in the float64 build, which has no bf16 kernel)
  if (j1 > j0) detail::PackBf16Weights(w.data(), rows_, cols_, j0, j1, forward_.data(), backward_.data());
#endif
}

void Bf16Weights::Rebuild(const Mat& w) {
  Refresh(w, 0, w.cols());
  fresh_ = true;
}

namespace {
// The bf16 copies of a for a product of this shape, or nullptr: the thread runs bf16 and
// the bf16 kernel takes the shape.
const Bf16Weights* CopiesFor(const Bf16Weights* copies, Eigen::Index rows, Eigen::Index cols,
                             Eigen::Index inner) {
#if defined(COPYCAT_NN_DOUBLE)
  (void)copies, (void)rows, (void)cols, (void)inner;
  return nullptr;
#else
  if (copies == nullptr || t_precision != Precision::kBf16 ||
      KernelFor(rows, cols, inner) != detail::kGemmBf16)
    return nullptr;
  if (!copies->fresh())
    throw FailedPrecondition("bf16 weight copies: stale (rebuild them before the product)");
  return copies;
#endif
}
}  // namespace

void MatMul(const Mat& a, const Mat& b, Mat* c, const Mat* bias, const Bf16Weights* a_bf16) {
  EnsureShape(*c, a.rows(), b.cols());
  const profile::Scope scope("product A B", a.rows(), b.cols(), a.cols());
  if (const detail::GemmFn gemm = KernelFor(a.rows(), b.cols(), a.cols())) {
    detail::GemmArgs args{a.rows(),  b.cols(), a.cols(),  a.data(),
                          a.rows(),  b.data(), 1,         b.rows(),
                          c->data(), 1,        c->rows(), bias != nullptr ? bias->data() : nullptr};
    if (const Bf16Weights* w = CopiesFor(a_bf16, a.rows(), b.cols(), a.cols())) {
      args.a_bf16 = w->forward();
    }
    gemm(args);
    return;
  }
  // A with few rows (an output layer, 3 x 300 by 300 x 64): C^T = B^T A^T on the own kernel,
  // B transposed first, the blocks written into C transposed; the bias after.
  const detail::GemmFn flipped =
      a.rows() < kMinRows && a.rows() > 1 ? KernelFor(b.cols(), kMinCols, a.cols()) : nullptr;
  if (flipped != nullptr) {
    thread_local Mat bt;
    Transpose(b, &bt);
    flipped(
        {b.cols(), a.rows(), a.cols(), bt.data(), bt.rows(), a.data(), a.rows(), 1, c->data(), c->rows(), 1});
    if (bias != nullptr) c->colwise() += bias->col(0);
    return;
  }
  c->noalias() = Operand(a, &t_round_a) * Operand(b, &t_round_b);
  if (bias != nullptr) c->colwise() += bias->col(0);
}

void MatMulTransB(const Mat& a, const Mat& b, Mat* c) {
  EnsureShape(*c, a.rows(), b.rows());
  const profile::Scope scope("product A B^T", a.rows(), b.rows(), a.cols());
  if (const detail::GemmFn gemm = KernelFor(a.rows(), b.rows(), a.cols())) {
    gemm({a.rows(), b.rows(), a.cols(), a.data(), a.rows(), b.data(), b.rows(), 1, c->data(), 1, c->rows()});
    return;
  }
  // A with few rows (an output layer's weight gradient, 3 x 300 from 3 x 64 and 300 x 64):
  // C^T = B A^T, B's columns as the rows of the blocks, the blocks written into C transposed.
  const detail::GemmFn flipped =
      a.rows() < kMinRows && a.rows() > 1 ? KernelFor(b.rows(), kMinCols, a.cols()) : nullptr;
  if (flipped != nullptr) {
    flipped(
        {b.rows(), a.rows(), a.cols(), b.data(), b.rows(), a.data(), a.rows(), 1, c->data(), c->rows(), 1});
    return;
  }
  c->noalias() = Operand(a, &t_round_a) * Operand(b, &t_round_b).transpose();
}

void MatMulTransA(const Mat& a, const Mat& b, Mat* c, TransAScratch* scratch, const Bf16Weights* a_bf16) {
  EnsureShape(*c, a.cols(), b.cols());
  const profile::Scope scope("product A^T B", a.cols(), b.cols(), a.rows());
  // Few inner terms (an output layer's input gradient, 300 x 64 from 3 x 300 and 3 x 64): A
  // is small, so it is A that is transposed, and C comes out of the blocks as stored.
  if (a.rows() < kMinInner) {
    if (const detail::GemmFn gemm = KernelFor(a.cols(), b.cols(), kMinInner)) {
      Transpose(a, &scratch->at);
      gemm({a.cols(), b.cols(), a.rows(), scratch->at.data(), scratch->at.rows(), b.data(), 1, b.rows(),
            c->data(), 1, c->rows()});
      return;
    }
  }
  // Else C^T = B^T A: B^T's rows (the batch) are contiguous once B is transposed, and C^T comes
  // out of the blocks as stored; one more transpose gives C. Both transposes move batch-sized
  // matrices (not A, the weights), and cost less than writing the blocks of C^T into C lane
  // by lane (docs/performance.md).
  const detail::GemmFn gemm = KernelFor(b.cols(), a.cols(), a.rows());
  if (gemm == nullptr) {
    c->noalias() = Operand(a, &t_round_a).transpose() * Operand(b, &t_round_b);
    return;
  }
  Transpose(b, &scratch->bt);
  EnsureShape(scratch->ct, b.cols(), a.cols());
  detail::GemmArgs args{b.cols(),          a.cols(), a.rows(), scratch->bt.data(), scratch->bt.rows(),
                        a.data(),          1,        a.rows(), scratch->ct.data(), 1,
                        scratch->ct.rows()};
  if (const Bf16Weights* w = CopiesFor(a_bf16, b.cols(), a.cols(), a.rows())) args.b_bf16 = w->backward();
  gemm(args);
  Transpose(scratch->ct, c);
}

}  // namespace copycat::nn
