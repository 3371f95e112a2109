#include "copycat/nn/gemm.h"

#include <algorithm>
#include <atomic>
#include <vector>

#include "copycat/common/check.h"
#include "copycat/nn/profile.h"

#if !defined(COPYCAT_NN_DOUBLE) && (defined(__AVX512F__) || (defined(__AVX2__) && defined(__FMA__)))
#include <immintrin.h>
#endif

namespace copycat::nn {
namespace {

// One vector instruction set: a float vector, its lane mask and the handful of operations
// the block needs. The block below is written once against this interface.
#if !defined(COPYCAT_NN_DOUBLE) && defined(__AVX512F__)
#define COPYCAT_GEMM_AVX512 1
struct Avx512 {
  using V = __m512;
  using Mask = __mmask16;
  static constexpr int kLanes = 16;
  static constexpr int kPrefetchColumns = 0;  // not measured on an AVX-512 machine yet
  static V Zero() { return _mm512_setzero_ps(); }
  static V Load(const float* p) { return _mm512_loadu_ps(p); }
  static V LoadFirst(const float* p, Mask m) { return _mm512_maskz_loadu_ps(m, p); }
  static V Broadcast(const float* p) { return _mm512_set1_ps(*p); }
  static V Fma(V a, V b, V c) { return _mm512_fmadd_ps(a, b, c); }
  static void Store(float* p, V v) { _mm512_storeu_ps(p, v); }
  static void StoreFirst(float* p, Mask m, V v) { _mm512_mask_storeu_ps(p, m, v); }
  static Mask FirstLanes(int n) { return static_cast<Mask>((1u << n) - 1); }
};
#else
#define COPYCAT_GEMM_AVX512 0
#endif

#if !defined(COPYCAT_NN_DOUBLE) && defined(__AVX2__) && defined(__FMA__)
#define COPYCAT_GEMM_AVX2 1
struct Avx2 {
  using V = __m256;
  using Mask = __m256i;
  static constexpr int kLanes = 8;
  // A's column k + 8 is prefetched: +13% on the forward product (300 x 300 x 64), medians of
  // 6 alternated runs on the AVX2 EPYC VM; the other two products unchanged.
  static constexpr int kPrefetchColumns = 8;
  static V Zero() { return _mm256_setzero_ps(); }
  static V Load(const float* p) { return _mm256_loadu_ps(p); }
  static V LoadFirst(const float* p, Mask m) { return _mm256_maskload_ps(p, m); }
  static V Broadcast(const float* p) { return _mm256_broadcast_ss(p); }
  static V Fma(V a, V b, V c) { return _mm256_fmadd_ps(a, b, c); }
  static void Store(float* p, V v) { _mm256_storeu_ps(p, v); }
  static void StoreFirst(float* p, Mask m, V v) { _mm256_maskstore_ps(p, m, v); }
  static Mask FirstLanes(int n) {
    return _mm256_cmpgt_epi32(_mm256_set1_epi32(n), _mm256_setr_epi32(0, 1, 2, 3, 4, 5, 6, 7));
  }
};
#else
#define COPYCAT_GEMM_AVX2 0
#endif

#if COPYCAT_GEMM_AVX512 || COPYCAT_GEMM_AVX2

// C(0:L*MV, 0:NR) = A(0:L*MV, 0:K) * B(0:K, 0:NR) with L = Isa::kLanes, where
// B(k, j) = b[k * bsk + j * bsj] (bsk = 1, bsj = ldb: B as stored; bsk = ldb, bsj = 1: B
// transposed) and C(i, j) = c[i * csi + j * csj] (csi = 1, csj = ldc: C as stored; csi = ldc,
// csj = 1: C^T is written, lane by lane). The MV x NR accumulators stay in registers for the
// whole inner loop. With kTail the last of the MV row vectors holds only `last_rows` rows,
// masked by `last` (rows beyond M are neither read nor written). kTransC marks csi != 1 (a
// template parameter: a run-time branch here cost the plain blocks half their speed).
template <class Isa, int MV, int NR, bool kTail, bool kTransC>
__attribute__((noinline)) void Block(Eigen::Index K, const float* a, Eigen::Index lda, const float* b,
                                     Eigen::Index bsk, Eigen::Index bsj, float* c, Eigen::Index csi,
                                     Eigen::Index csj, typename Isa::Mask last, int last_rows) {
  constexpr int L = Isa::kLanes;
  typename Isa::V acc[MV][NR];
#pragma GCC unroll 4
  for (int v = 0; v < MV; ++v) {
#pragma GCC unroll 8
    for (int j = 0; j < NR; ++j) acc[v][j] = Isa::Zero();
  }
  for (Eigen::Index k = 0; k < K; ++k) {
    typename Isa::V av[MV];
#pragma GCC unroll 4
    for (int v = 0; v < MV; ++v) {
      av[v] = kTail && v == MV - 1 ? Isa::LoadFirst(a + L * v, last) : Isa::Load(a + L * v);
    }
    if constexpr (Isa::kPrefetchColumns > 0) __builtin_prefetch(a + Isa::kPrefetchColumns * lda);
    const float* bk = b + k * bsk;
#pragma GCC unroll 8
    for (int j = 0; j < NR; ++j) {
      const typename Isa::V bj = Isa::Broadcast(bk + j * bsj);
#pragma GCC unroll 4
      for (int v = 0; v < MV; ++v) acc[v][j] = Isa::Fma(av[v], bj, acc[v][j]);
    }
    a += lda;
  }
  if constexpr (kTransC) {  // once per block, against K x MV x NR FMAs
    // (Unrolled like the loops above: acc indexed by run-time values would live in memory.)
#pragma GCC unroll 8
    for (int j = 0; j < NR; ++j) {
#pragma GCC unroll 4
      for (int v = 0; v < MV; ++v) {
        float lanes[L];
        Isa::Store(lanes, acc[v][j]);
        const int n = kTail && v == MV - 1 ? last_rows : L;
        for (int l = 0; l < n; ++l) c[(L * v + l) * csi + j * csj] = lanes[l];
      }
    }
    return;
  }
#pragma GCC unroll 8
  for (int j = 0; j < NR; ++j) {
    float* cj = c + j * csj;
#pragma GCC unroll 4
    for (int v = 0; v < MV; ++v) {
      if (kTail && v == MV - 1) {
        Isa::StoreFirst(cj + L * v, last, acc[v][j]);
      } else {
        Isa::Store(cj + L * v, acc[v][j]);
      }
    }
  }
}

// Runs the block for mv (1..MV) row vectors and nr (1..NR) columns.
template <class Isa, int MV, int NR>
void RunBlock(int mv, int nr, int last_rows, Eigen::Index K, const float* a, Eigen::Index lda, const float* b,
              Eigen::Index bsk, Eigen::Index bsj, float* c, Eigen::Index csi, Eigen::Index csj) {
  if constexpr (MV > 1) {
    if (mv < MV) return RunBlock<Isa, MV - 1, NR>(mv, nr, last_rows, K, a, lda, b, bsk, bsj, c, csi, csj);
  }
  if constexpr (NR > 1) {
    if (nr < NR) return RunBlock<Isa, MV, NR - 1>(mv, nr, last_rows, K, a, lda, b, bsk, bsj, c, csi, csj);
  }
  const typename Isa::Mask last = Isa::FirstLanes(last_rows);
  const bool tail = last_rows < Isa::kLanes;
  if (csi != 1) {
    (tail ? &Block<Isa, MV, NR, true, true> : &Block<Isa, MV, NR, false, true>)(K, a, lda, b, bsk, bsj, c,
                                                                                csi, csj, last, last_rows);
  } else {
    (tail ? &Block<Isa, MV, NR, true, false> : &Block<Isa, MV, NR, false, false>)(K, a, lda, b, bsk, bsj, c,
                                                                                  csi, csj, last, last_rows);
  }
}

// A block reads its MV x L rows of A in place, one column of A per step of K. With A's columns
// 4 KB or more apart (lda >= 1024 floats: HSCIC's n x n products, MatMulTransA at a batch of
// 1024) every step lands on another page (and likewise for B's rows in A B^T, below). Such an A is first
// copied into panels of MV x L rows by K, each column's rows contiguous and zero below M, which the blocks
// then read in order: 1024^3 went from 47 to 90-95 GFLOP/s on the AVX2 EPYC VM (docs/performance.md). The
// FMAs and their order are unchanged, so the result is the same to the bit.
constexpr Eigen::Index kPackStride = 1024;

// The panels of A for Tiled: panel p holds rows [p R, p R + R) with R = MV x L, column k at
// offset k R. The buffer is the calling thread's, kept from one product to the next.
const float* PackedPanels(Eigen::Index M, Eigen::Index K, const float* a, Eigen::Index lda, int R) {
  thread_local std::vector<float> panels;
  const Eigen::Index count = (M + R - 1) / R;
  if (static_cast<Eigen::Index>(panels.size()) < count * R * K) panels.resize(count * R * K);
  for (Eigen::Index p = 0; p < count; ++p) {
    const Eigen::Index rows = std::min<Eigen::Index>(R, M - p * R);
    float* out = panels.data() + p * R * K;
    for (Eigen::Index k = 0; k < K; ++k, out += R) {
      const float* in = a + p * R + k * lda;
      std::copy(in, in + rows, out);
      std::fill(out + rows, out + R, 0.0f);
    }
  }
  return panels.data();
}

// C (M x N) = A (M x K) * B, tiled into blocks of MV vectors of rows by NR columns, with
// smaller blocks at the bottom and right edges. Each column panel of B (K x NR) stays in L1
// while A's row blocks pass over it.
template <class Isa, int MV, int NR>
void Tiled(Eigen::Index M, Eigen::Index N, Eigen::Index K, const float* a, Eigen::Index lda, const float* b,
           Eigen::Index bsk, Eigen::Index bsj, float* c, Eigen::Index csi, Eigen::Index csj) {
  constexpr int L = Isa::kLanes;
  constexpr int R = MV * L;
  const float* panels = lda >= kPackStride ? PackedPanels(M, K, a, lda, R) : nullptr;
  // B read with its rows 4 KB or more apart (B^T stored: A B^T of n x n matrices) is copied
  // too, one column panel at a time: K x NR, each row's NR entries contiguous.
  thread_local std::vector<float> b_panel;
  if (bsk >= kPackStride && static_cast<Eigen::Index>(b_panel.size()) < K * NR) b_panel.resize(K * NR);
  for (Eigen::Index j0 = 0; j0 < N; j0 += NR) {
    const int nr = static_cast<int>(std::min<Eigen::Index>(NR, N - j0));
    const float* bj = b + j0 * bsj;
    Eigen::Index bk = bsk, bc = bsj;
    if (bsk >= kPackStride) {
      for (Eigen::Index k = 0; k < K; ++k) {
        for (int j = 0; j < NR; ++j) b_panel[k * NR + j] = j < nr ? bj[k * bsk + j * bsj] : 0.0f;
      }
      bj = b_panel.data(), bk = NR, bc = 1;
    }
    for (Eigen::Index i0 = 0; i0 < M; i0 += R) {
      const int rows = static_cast<int>(std::min<Eigen::Index>(R, M - i0));
      const int mv = (rows + L - 1) / L;
      const int in_last = rows - L * (mv - 1);
      const float* ai = panels != nullptr ? panels + (i0 / R) * R * K : a + i0;
      RunBlock<Isa, MV, NR>(mv, nr, in_last, K, ai, panels != nullptr ? R : lda, bj, bk, bc,
                            c + i0 * csi + j0 * csj, csi, csj);
    }
  }
}

#endif

// (Scalar is float wherever an own kernel is built; the float64 build has none.)
using GemmFn = void (*)(Eigen::Index M, Eigen::Index N, Eigen::Index K, const Scalar* a, Eigen::Index lda,
                        const Scalar* b, Eigen::Index bsk, Eigen::Index bsj, Scalar* c, Eigen::Index csi,
                        Eigen::Index csj);

#if COPYCAT_GEMM_AVX512
// 32 zmm registers: 64 x 6 blocks (24 accumulators) when M is a multiple of 64 (e.g. a
// batch of 64 as rows), else 48 x 8 (24 accumulators).
void GemmAvx512(Eigen::Index M, Eigen::Index N, Eigen::Index K, const float* a, Eigen::Index lda,
                const float* b, Eigen::Index bsk, Eigen::Index bsj, float* c, Eigen::Index csi,
                Eigen::Index csj) {
  if (M % 64 == 0) return Tiled<Avx512, 4, 6>(M, N, K, a, lda, b, bsk, bsj, c, csi, csj);
  Tiled<Avx512, 3, 8>(M, N, K, a, lda, b, bsk, bsj, c, csi, csj);
}
#endif

#if COPYCAT_GEMM_AVX2
// 16 ymm registers: 16 x 6 blocks, 12 accumulators + 2 rows of A + 1 broadcast.
void GemmAvx2(Eigen::Index M, Eigen::Index N, Eigen::Index K, const float* a, Eigen::Index lda,
              const float* b, Eigen::Index bsk, Eigen::Index bsj, float* c, Eigen::Index csi,
              Eigen::Index csj) {
  Tiled<Avx2, 2, 6>(M, N, K, a, lda, b, bsk, bsj, c, csi, csj);
}
#endif

GemmKernel BestKernel() {
#if COPYCAT_GEMM_AVX512
  return GemmKernel::kAvx512;
#elif COPYCAT_GEMM_AVX2
  return GemmKernel::kAvx2;
#else
  return GemmKernel::kEigen;
#endif
}

std::atomic<GemmKernel> g_kernel{BestKernel()};

// The own kernel's entry point for the active kernel; nullptr for Eigen.
GemmFn ActiveFn() {
  switch (g_kernel.load(std::memory_order_relaxed)) {
#if COPYCAT_GEMM_AVX512
    case GemmKernel::kAvx512:
      return &GemmAvx512;
#endif
#if COPYCAT_GEMM_AVX2
    case GemmKernel::kAvx2:
      return &GemmAvx2;
#endif
    default:
      return nullptr;
  }
}

// The own kernel for products of this shape (rows x cols of C, inner size), or nullptr.
GemmFn KernelFor(Eigen::Index rows, Eigen::Index cols, Eigen::Index inner) {
  if (rows < 16 || cols < 8 || inner < 8) return nullptr;
  return ActiveFn();
}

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
#if COPYCAT_GEMM_AVX2
  kernels.push_back(GemmKernel::kAvx2);
#endif
#if COPYCAT_GEMM_AVX512
  kernels.push_back(GemmKernel::kAvx512);
#endif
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

bool UsesOwnKernel(Eigen::Index rows, Eigen::Index cols, Eigen::Index inner) {
  return KernelFor(rows, cols, inner) != nullptr;
}

void MatMul(const Mat& a, const Mat& b, Mat* c) {
  EnsureShape(*c, a.rows(), b.cols());
  const profile::Scope scope("product A B", a.rows(), b.cols(), a.cols());
  if (const GemmFn gemm = KernelFor(a.rows(), b.cols(), a.cols())) {
    gemm(a.rows(), b.cols(), a.cols(), a.data(), a.rows(), b.data(), 1, b.rows(), c->data(), 1, c->rows());
    return;
  }
  c->noalias() = a * b;
}

void MatMulTransB(const Mat& a, const Mat& b, Mat* c) {
  EnsureShape(*c, a.rows(), b.rows());
  const profile::Scope scope("product A B^T", a.rows(), b.rows(), a.cols());
  if (const GemmFn gemm = KernelFor(a.rows(), b.rows(), a.cols())) {
    gemm(a.rows(), b.rows(), a.cols(), a.data(), a.rows(), b.data(), b.rows(), 1, c->data(), 1, c->rows());
    return;
  }
  c->noalias() = a * b.transpose();
}

void MatMulTransA(const Mat& a, const Mat& b, Mat* c, TransAScratch* scratch) {
  EnsureShape(*c, a.cols(), b.cols());
  const profile::Scope scope("product A^T B", a.cols(), b.cols(), a.rows());
  // C^T = B^T A: B^T's rows (the batch) are contiguous once B is transposed. The blocks of C^T
  // are written into C transposed (csi = ldc, csj = 1).
  const GemmFn gemm = KernelFor(b.cols(), a.cols(), a.rows());
  if (gemm == nullptr) {
    c->noalias() = a.transpose() * b;
    return;
  }
  {
    const profile::Scope transpose("transpose for A^T B");
    EnsureShape(scratch->bt, b.cols(), b.rows());
    scratch->bt = b.transpose();
  }
  gemm(b.cols(), a.cols(), a.rows(), scratch->bt.data(), scratch->bt.rows(), a.data(), 1, a.rows(), c->data(),
       c->rows(), 1);
}

}  // namespace copycat::nn
