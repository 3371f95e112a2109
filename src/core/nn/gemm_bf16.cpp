// The bf16 kernel (nn/gemm.h, Precision::kBf16): A and B rounded to bf16 (round to nearest
// even, vcvtne2ps2bf16) into packed copies, then vdpbf16ps blocks: each instruction adds two
// inner terms' products of 16 rows into 16 fp32 accumulators, twice the work of an fp32 FMA
// at the same issue rate. C, the bias and every accumulation stay fp32.
//
// Packing (per call, on the calling thread's buffers):
// - A (M x K) into panels of R = MV x 16 rows, pair of columns (2kk, 2kk + 1) by pair: for
//   each pair the R rows' (A(i, 2kk), A(i, 2kk + 1)) as one 32-bit lane each, rows beyond M
//   and a column beyond K zero. The blocks read a panel in order.
// - B (K x N): pairs (B(2kk, j), B(2kk + 1, j)) as 32-bit words, broadcast by the blocks. With
//   B's columns contiguous (B as stored) each column is converted in place order ([j][kk]);
//   with its rows contiguous (B^T stored) two rows are interleaved ([kk][j]).
//
// Built for AVX512_BF16 by a target pragma where the build has AVX-512 at all, and used only
// where the CPU reports AVX512_BF16 (CpuHasBf16). Every header is included before the pragma,
// so the inline functions and templates they define keep the build's own target wherever
// their out-of-line copies land; only this file's functions carry bf16 instructions.
#include <cstdint>
#include <stdexcept>

#include "copycat/nn/profile.h"
#include "gemm_kernels.h"

#if defined(__AVX512F__) && defined(__AVX512BW__) && !defined(COPYCAT_NN_DOUBLE)
#include <immintrin.h>

#pragma GCC push_options
#pragma GCC target("avx512bf16")

namespace copycat::nn::detail {
namespace {

using Index = Eigen::Index;

// A buffer of 32-bit words, grown on demand, kept by the thread from one product to the next.
struct Words {
  uint32_t* data = nullptr;
  Index capacity = 0;
  Words() = default;
  Words(const Words&) = delete;
  Words& operator=(const Words&) = delete;
  ~Words() { delete[] data; }
  uint32_t* Get(Index n) {
    if (n > capacity) {
      delete[] data;
      data = new uint32_t[static_cast<size_t>(n)];
      capacity = n;
    }
    return data;
  }
};
thread_local Words t_a, t_b;

__mmask16 FirstLanes(Index n) {
  return n >= 16 ? static_cast<__mmask16>(0xFFFF) : n <= 0 ? 0 : static_cast<__mmask16>((1u << n) - 1);
}

// Word t of the result holds (bf16(lo[t]), bf16(hi[t])): the pair of inner terms for lane t.
__m512i Pairs(__m512 lo, __m512 hi) {
  alignas(64) static const uint16_t kInterleave[32] = {0,  16, 1,  17, 2,  18, 3,  19, 4,  20, 5,
                                                       21, 6,  22, 7,  23, 8,  24, 9,  25, 10, 26,
                                                       11, 27, 12, 28, 13, 29, 14, 30, 15, 31};
  const __m512i converted = (__m512i)_mm512_cvtne2ps_pbh(hi, lo);  // words 0-15: lo, 16-31: hi
  return _mm512_permutexvar_epi16(_mm512_load_si512(kInterleave), converted);
}

// Blocks of MV vectors for an M-row A (as GemmBf16 chooses them).
int PanelVectors(Index M) { return M % 64 == 0 ? 4 : 3; }

// Pairs kk in [kk0, kk1) of the panels of A (M x K, A(i, k) = a[i + k lda]) into `out`, one
// panel per row block (RowBlocks of 16-row vectors, as the blocks read them): in block q's
// panel, pair kk's Height(q) words (one a row: A(i, 2kk) and A(i, 2kk + 1)) at
// Start(q) KK + kk Height(q), KK = ceil(K / 2); rows past M zero.
void PanelsOf(const float* a, Index lda, Index M, Index K, int MV, Index kk0, Index kk1, uint32_t* out) {
  const RowBlocks blocks(M, 16, MV);
  const Index KK = (K + 1) / 2;
  for (Index kk = kk0; kk < kk1; ++kk) {
    const Index k0 = 2 * kk, k1 = 2 * kk + 1;
    for (Index q = 0; q < blocks.count; ++q) {
      const Index i0 = blocks.Start(q), height = blocks.Height(q);
      uint32_t* o = out + i0 * KK + kk * height;
      for (Index r = 0; r < height; r += 16) {
        const Index i = i0 + r;
        const __mmask16 m = FirstLanes(M - i);
        const __m512 lo = _mm512_maskz_loadu_ps(m, a + i + k0 * lda);
        const __m512 hi = k1 < K ? _mm512_maskz_loadu_ps(m, a + i + k1 * lda) : _mm512_setzero_ps();
        _mm512_storeu_si512(o + r, Pairs(lo, hi));
      }
    }
  }
}

// Columns [j0, j1) of B (K x N, B(k, j) = b[k + j ldb]) as pairs of inner terms in order:
// column j at out + j KK, KK = ceil(K / 2), 32 inner terms (16 pairs) at a time.
void ColumnsOf(const float* b, Index ldb, Index K, Index j0, Index j1, uint32_t* out) {
  const Index KK = (K + 1) / 2;
  for (Index j = j0; j < j1; ++j) {
    const float* col = b + j * ldb;
    uint32_t* o = out + j * KK;
    for (Index k = 0; k < 2 * KK; k += 32) {
      const __m512 lo = _mm512_maskz_loadu_ps(FirstLanes(K - k), col + k);
      const __m512 hi = _mm512_maskz_loadu_ps(FirstLanes(K - k - 16), col + k + 16);
      const __m512i words = (__m512i)_mm512_cvtne2ps_pbh(hi, lo);  // inner terms in order
      _mm512_mask_storeu_epi32(o + k / 2, FirstLanes(KK - k / 2), words);
    }
  }
}

// The panels of A; returns the packed copy.
const uint32_t* PackA(const GemmArgs& g, int MV, Index KK) {
  const profile::Scope scope("bf16 packing");
  uint32_t* out = t_a.Get((g.M + 15) / 16 * 16 * KK);
  PanelsOf(g.a, g.lda, g.M, g.K, MV, 0, KK, out);
  return out;
}

// B's pairs; sets the strides at which the blocks read them (in words).
const uint32_t* PackB(const GemmArgs& g, Index KK, Index* bsk, Index* bsj) {
  const profile::Scope scope("bf16 packing");
  if (g.bsk == 1) {  // columns contiguous: [j][kk]
    *bsk = 1, *bsj = KK;
    if (g.b_bf16 != nullptr) return g.b_bf16;
    uint32_t* out = t_b.Get(g.N * KK);
    ColumnsOf(g.b, g.bsj, g.K, 0, g.N, out);
    return out;
  }
  // rows contiguous (bsj == 1; any other stride one entry at a time): [kk][j], 16 columns at a time
  const Index ldp = (g.N + 15) / 16 * 16;
  uint32_t* out = t_b.Get(KK * ldp);
  for (Index kk = 0; kk < KK; ++kk) {
    const Index k0 = 2 * kk, k1 = 2 * kk + 1;
    for (Index j = 0; j < g.N; j += 16) {
      const __mmask16 m = FirstLanes(g.N - j);
      __m512 lo, hi = _mm512_setzero_ps();
      if (g.bsj == 1) {
        lo = _mm512_maskz_loadu_ps(m, g.b + k0 * g.bsk + j);
        if (k1 < g.K) hi = _mm512_maskz_loadu_ps(m, g.b + k1 * g.bsk + j);
      } else {
        alignas(64) float l[16] = {}, h[16] = {};
        for (Index q = 0; q < 16 && j + q < g.N; ++q) {
          l[q] = g.b[k0 * g.bsk + (j + q) * g.bsj];
          if (k1 < g.K) h[q] = g.b[k1 * g.bsk + (j + q) * g.bsj];
        }
        lo = _mm512_load_ps(l), hi = _mm512_load_ps(h);
      }
      _mm512_storeu_si512(out + kk * ldp + j, Pairs(lo, hi));
    }
  }
  *bsk = ldp, *bsj = 1;
  return out;
}

// C(0:16 MV, 0:NR) (+ bias) from a packed panel of A (16 MV words a pair) and B's pairs at
// b[kk bsk + j bsj]; the store as in the fp32 blocks (gemm_block.h).
template <int MV, int NR, bool kTail, bool kTransC>
__attribute__((noinline)) void BlockBf16(Index KK, const uint32_t* a, Index lda, const uint32_t* b, Index bsk,
                                         Index bsj, float* c, Index csi, Index csj, const float* bias,
                                         __mmask16 last, int last_rows) {
  __m512 acc[MV][NR];
#pragma GCC unroll 4
  for (int v = 0; v < MV; ++v) {
    const __m512 start = bias == nullptr        ? _mm512_setzero_ps()
                         : kTail && v == MV - 1 ? _mm512_maskz_loadu_ps(last, bias + 16 * v)
                                                : _mm512_loadu_ps(bias + 16 * v);
#pragma GCC unroll 8
    for (int j = 0; j < NR; ++j) acc[v][j] = start;
  }
  for (Index kk = 0; kk < KK; ++kk) {
    __m512bh av[MV];
#pragma GCC unroll 4
    for (int v = 0; v < MV; ++v) av[v] = (__m512bh)_mm512_loadu_si512(a + 16 * v);
    const uint32_t* bk = b + kk * bsk;
#pragma GCC unroll 8
    for (int j = 0; j < NR; ++j) {
      const __m512bh bj = (__m512bh)_mm512_set1_epi32(static_cast<int>(bk[j * bsj]));
#pragma GCC unroll 4
      for (int v = 0; v < MV; ++v) acc[v][j] = _mm512_dpbf16_ps(acc[v][j], av[v], bj);
    }
    a += lda;  // the panel's rows a pair: 16 MV of the widest block, whatever this one's MV
  }
  if constexpr (kTransC) {
#pragma GCC unroll 8
    for (int j = 0; j < NR; ++j) {
#pragma GCC unroll 4
      for (int v = 0; v < MV; ++v) {
        alignas(64) float lanes[16];
        _mm512_store_ps(lanes, acc[v][j]);
        const int n = kTail && v == MV - 1 ? last_rows : 16;
        for (int l = 0; l < n; ++l) c[(16 * v + l) * csi + j * csj] = lanes[l];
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
        _mm512_mask_storeu_ps(cj + 16 * v, last, acc[v][j]);
      } else {
        _mm512_storeu_ps(cj + 16 * v, acc[v][j]);
      }
    }
  }
}

template <int MV, int NR>
void RunBlockBf16(int mv, int nr, int last_rows, Index KK, const uint32_t* a, Index lda, const uint32_t* b,
                  Index bsk, Index bsj, float* c, Index csi, Index csj, const float* bias) {
  if constexpr (MV > 1) {
    if (mv < MV)
      return RunBlockBf16<MV - 1, NR>(mv, nr, last_rows, KK, a, lda, b, bsk, bsj, c, csi, csj, bias);
  }
  if constexpr (NR > 1) {
    if (nr < NR)
      return RunBlockBf16<MV, NR - 1>(mv, nr, last_rows, KK, a, lda, b, bsk, bsj, c, csi, csj, bias);
  }
  const __mmask16 last = FirstLanes(last_rows);
  const bool tail = last_rows < 16;
  if (csi != 1) {
    (tail ? &BlockBf16<MV, NR, true, true> : &BlockBf16<MV, NR, false, true>)(KK, a, lda, b, bsk, bsj, c, csi,
                                                                              csj, bias, last, last_rows);
  } else {
    (tail ? &BlockBf16<MV, NR, true, false>
          : &BlockBf16<MV, NR, false, false>)(KK, a, lda, b, bsk, bsj, c, csi, csj, bias, last, last_rows);
  }
}

template <int MV, int NR>
void TiledBf16(const GemmArgs& g) {
  const Index KK = (g.K + 1) / 2;
  const uint32_t* ap = g.a_bf16 != nullptr ? g.a_bf16 : PackA(g, MV, KK);
  Index bsk = 0, bsj = 0;
  const uint32_t* bp = PackB(g, KK, &bsk, &bsj);
  const RowBlocks blocks(g.M, 16, MV);
  for (Index j0 = 0; j0 < g.N; j0 += NR) {
    const int nr = static_cast<int>(g.N - j0 < NR ? g.N - j0 : NR);
    for (Index q = 0; q < blocks.count && blocks.Start(q) < g.M; ++q) {
      const Index i0 = blocks.Start(q), height = blocks.Height(q);
      const int rows = static_cast<int>(g.M - i0 < height ? g.M - i0 : height);
      const int mv = (rows + 15) / 16;
      RunBlockBf16<MV, NR>(mv, nr, rows - 16 * (mv - 1), KK, ap + i0 * KK, height, bp + j0 * bsj, bsk, bsj,
                           g.c + i0 * g.csi + j0 * g.csj, g.csi, g.csj,
                           g.bias != nullptr ? g.bias + i0 : nullptr);
    }
  }
}

void GemmBf16(const GemmArgs& g) {
  if (PanelVectors(g.M) == 4) return TiledBf16<4, 6>(g);
  TiledBf16<3, 8>(g);
}

}  // namespace

const GemmFn kGemmBf16 = &GemmBf16;

void PackBf16Weights(const float* w, Index rows, Index cols, Index j0, Index j1, uint32_t* forward,
                     uint32_t* backward) {
  // W's panels: pairs of columns, so the pairs [j0 / 2, ceil(j1 / 2)); W's columns in order.
  PanelsOf(w, rows, rows, cols, PanelVectors(rows), j0 / 2, (j1 + 1) / 2, forward);
  ColumnsOf(w, rows, rows, j0, j1, backward);
}

}  // namespace copycat::nn::detail

#pragma GCC pop_options

namespace copycat::nn::detail {
bool CpuHasBf16() { return __builtin_cpu_supports("avx512bf16"); }
}  // namespace copycat::nn::detail

#else
namespace copycat::nn::detail {
const GemmFn kGemmBf16 = nullptr;
bool CpuHasBf16() { return false; }
void PackBf16Weights(const KernelScalar*, Eigen::Index, Eigen::Index, Eigen::Index, Eigen::Index, uint32_t*,
                     uint32_t*) {
  throw std::logic_error("bf16 weight copies: no bf16 kernel in this build");
}
}  // namespace copycat::nn::detail
#endif

namespace copycat::nn::detail {
Eigen::Index Bf16PanelWords(Eigen::Index M, Eigen::Index K) { return (M + 15) / 16 * 16 * ((K + 1) / 2); }
}  // namespace copycat::nn::detail
