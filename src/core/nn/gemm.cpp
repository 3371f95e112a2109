#include "copycat/nn/gemm.h"

#include <algorithm>
#include <array>
#include <utility>

#if defined(__AVX512F__) && !defined(COPYCAT_NN_DOUBLE)
#include <immintrin.h>
#define COPYCAT_OWN_GEMM 1
#else
#define COPYCAT_OWN_GEMM 0
#endif

namespace copycat::nn {

#if COPYCAT_OWN_GEMM
namespace {

// C(0:16*MV, 0:NR) = A(0:16*MV, 0:K) * B(0:K, 0:NR), where B(k, j) = b[k * bsk + j * bsj]
// (bsk = 1, bsj = ldb: B as stored; bsk = ldb, bsj = 1: B transposed). The last of the MV
// row vectors is masked by `last` (rows beyond M are neither read nor written).
template <int MV, int NR>
__attribute__((noinline)) void Block(Eigen::Index K, const float* a, Eigen::Index lda, const float* b,
                                     Eigen::Index bsk, Eigen::Index bsj, float* c, Eigen::Index ldc,
                                     __mmask16 last) {
  __m512 acc[MV][NR];
#pragma GCC unroll 4
  for (int v = 0; v < MV; ++v) {
#pragma GCC unroll 8
    for (int j = 0; j < NR; ++j) acc[v][j] = _mm512_setzero_ps();
  }
  for (Eigen::Index k = 0; k < K; ++k) {
    __m512 av[MV];
#pragma GCC unroll 4
    for (int v = 0; v < MV; ++v) {
      av[v] = v == MV - 1 ? _mm512_maskz_loadu_ps(last, a + 16 * v) : _mm512_loadu_ps(a + 16 * v);
    }
    const float* bk = b + k * bsk;
#pragma GCC unroll 8
    for (int j = 0; j < NR; ++j) {
      const __m512 bj = _mm512_set1_ps(bk[j * bsj]);
#pragma GCC unroll 4
      for (int v = 0; v < MV; ++v) acc[v][j] = _mm512_fmadd_ps(av[v], bj, acc[v][j]);
    }
    a += lda;
  }
#pragma GCC unroll 8
  for (int j = 0; j < NR; ++j) {
    float* cj = c + j * ldc;
#pragma GCC unroll 4
    for (int v = 0; v < MV; ++v) {
      const __mmask16 m = v == MV - 1 ? last : static_cast<__mmask16>(0xFFFF);
      _mm512_mask_storeu_ps(cj + 16 * v, m, acc[v][j]);
    }
  }
}

using BlockFn = void (*)(Eigen::Index, const float*, Eigen::Index, const float*, Eigen::Index, Eigen::Index,
                         float*, Eigen::Index, __mmask16);

template <int MV, int... NR>
constexpr auto Blocks(std::integer_sequence<int, NR...>) {
  return std::array<BlockFn, sizeof...(NR)>{&Block<MV, NR + 1>...};
}

// A table of blocks for MV row vectors and 1..kMaxNr columns.
template <int MV, int kMaxNr>
const std::array<BlockFn, kMaxNr>& BlockTable() {
  static constexpr auto table = Blocks<MV>(std::make_integer_sequence<int, kMaxNr>{});
  return table;
}

void Gemm(Eigen::Index M, Eigen::Index N, Eigen::Index K, const float* a, Eigen::Index lda, const float* b,
          Eigen::Index bsk, Eigen::Index bsj, float* c, Eigen::Index ldc) {
  if (M % 64 == 0) {  // e.g. a batch of 64 as rows: 64 x 6 blocks
    const auto& blocks = BlockTable<4, 6>();
    for (Eigen::Index j0 = 0; j0 < N; j0 += 6) {
      const Eigen::Index nr = std::min<Eigen::Index>(6, N - j0);
      for (Eigen::Index i0 = 0; i0 < M; i0 += 64) {
        blocks[nr - 1](K, a + i0, lda, b + j0 * bsj, bsk, bsj, c + i0 + j0 * ldc, ldc, 0xFFFF);
      }
    }
    return;
  }
  const auto& blocks3 = BlockTable<3, 8>();
  const auto& blocks2 = BlockTable<2, 8>();
  const auto& blocks1 = BlockTable<1, 8>();
  for (Eigen::Index j0 = 0; j0 < N; j0 += 8) {
    const Eigen::Index nr = std::min<Eigen::Index>(8, N - j0);
    for (Eigen::Index i0 = 0; i0 < M; i0 += 48) {
      const Eigen::Index rows = std::min<Eigen::Index>(48, M - i0);
      const Eigen::Index mv = (rows + 15) / 16;
      const auto last = static_cast<__mmask16>((1u << (rows - 16 * (mv - 1))) - 1);
      const auto& blocks = mv == 3 ? blocks3 : mv == 2 ? blocks2 : blocks1;
      blocks[nr - 1](K, a + i0, lda, b + j0 * bsj, bsk, bsj, c + i0 + j0 * ldc, ldc, last);
    }
  }
}

}  // namespace

bool UsesOwnKernel(Eigen::Index rows, Eigen::Index cols, Eigen::Index inner) {
  return rows >= 16 && cols >= 8 && inner >= 8;
}

void MatMul(const Mat& a, const Mat& b, Mat* c) {
  EnsureShape(*c, a.rows(), b.cols());
  if (!UsesOwnKernel(a.rows(), b.cols(), a.cols())) {
    c->noalias() = a * b;
    return;
  }
  Gemm(a.rows(), b.cols(), a.cols(), a.data(), a.rows(), b.data(), 1, b.rows(), c->data(), c->rows());
}

void MatMulTransB(const Mat& a, const Mat& b, Mat* c) {
  EnsureShape(*c, a.rows(), b.rows());
  if (!UsesOwnKernel(a.rows(), b.rows(), a.cols())) {
    c->noalias() = a * b.transpose();
    return;
  }
  Gemm(a.rows(), b.rows(), a.cols(), a.data(), a.rows(), b.data(), b.rows(), 1, c->data(), c->rows());
}

void MatMulTransA(const Mat& a, const Mat& b, Mat* c, TransAScratch* scratch) {
  EnsureShape(*c, a.cols(), b.cols());
  // C^T = B^T A: B^T's rows (the batch) are contiguous once B is transposed; then C = (C^T)^T.
  if (!UsesOwnKernel(b.cols(), a.cols(), a.rows())) {
    c->noalias() = a.transpose() * b;
    return;
  }
  EnsureShape(scratch->bt, b.cols(), b.rows());
  EnsureShape(scratch->ct, b.cols(), a.cols());
  scratch->bt = b.transpose();
  Gemm(b.cols(), a.cols(), a.rows(), scratch->bt.data(), scratch->bt.rows(), a.data(), 1, a.rows(),
       scratch->ct.data(), scratch->ct.rows());
  *c = scratch->ct.transpose();
}

#else  // no AVX-512 (or the float64 build): Eigen's products

bool UsesOwnKernel(Eigen::Index, Eigen::Index, Eigen::Index) { return false; }

void MatMul(const Mat& a, const Mat& b, Mat* c) {
  EnsureShape(*c, a.rows(), b.cols());
  c->noalias() = a * b;
}

void MatMulTransB(const Mat& a, const Mat& b, Mat* c) {
  EnsureShape(*c, a.rows(), b.rows());
  c->noalias() = a * b.transpose();
}

void MatMulTransA(const Mat& a, const Mat& b, Mat* c, TransAScratch*) {
  EnsureShape(*c, a.cols(), b.cols());
  c->noalias() = a.transpose() * b;
}

#endif

}  // namespace copycat::nn
