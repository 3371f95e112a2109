// Inside nn/gemm: the register-blocked product, written once against a small vector
// interface `Isa` (a float vector V of kLanes lanes, its lane mask, Load, LoadFirst, Broadcast,
// Fma, Store, StoreFirst, FirstLanes, kPrefetchColumns) and instantiated by each kernel's
// translation unit for its own instruction set. Everything here has internal linkage: every
// translation unit that includes it is built with other instruction-set flags.
#pragma once

#include <algorithm>
#include <vector>

#include "gemm_kernels.h"

namespace copycat::nn::detail {
namespace {

// C(0:L*MV, 0:NR) = A(0:L*MV, 0:K) * B(0:K, 0:NR) [+ bias(0:L*MV)] with L = Isa::kLanes and
// the layout of GemmArgs. The MV x NR accumulators stay in registers for the whole inner loop;
// they start from the bias (or 0). With kTail the last of the MV row vectors holds only
// `last_rows` rows, masked by `last` (rows beyond M are neither read nor written). kTransC
// marks csi != 1 (a template parameter: a run-time branch here cost the plain blocks half
// their speed).
template <class Isa, int MV, int NR, bool kTail, bool kTransC>
__attribute__((noinline)) void Block(Eigen::Index K, const float* a, Eigen::Index lda, const float* b,
                                     Eigen::Index bsk, Eigen::Index bsj, float* c, Eigen::Index csi,
                                     Eigen::Index csj, const float* bias, typename Isa::Mask last,
                                     int last_rows) {
  constexpr int L = Isa::kLanes;
  typename Isa::V acc[MV][NR];
#pragma GCC unroll 4
  for (int v = 0; v < MV; ++v) {
    const typename Isa::V start = bias == nullptr        ? Isa::Zero()
                                  : kTail && v == MV - 1 ? Isa::LoadFirst(bias + L * v, last)
                                                         : Isa::Load(bias + L * v);
#pragma GCC unroll 8
    for (int j = 0; j < NR; ++j) acc[v][j] = start;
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
              Eigen::Index bsk, Eigen::Index bsj, float* c, Eigen::Index csi, Eigen::Index csj,
              const float* bias) {
  if constexpr (MV > 1) {
    if (mv < MV)
      return RunBlock<Isa, MV - 1, NR>(mv, nr, last_rows, K, a, lda, b, bsk, bsj, c, csi, csj, bias);
  }
  if constexpr (NR > 1) {
    if (nr < NR)
      return RunBlock<Isa, MV, NR - 1>(mv, nr, last_rows, K, a, lda, b, bsk, bsj, c, csi, csj, bias);
  }
  const typename Isa::Mask last = Isa::FirstLanes(last_rows);
  const bool tail = last_rows < Isa::kLanes;
  if (csi != 1) {
    (tail ? &Block<Isa, MV, NR, true, true>
          : &Block<Isa, MV, NR, false, true>)(K, a, lda, b, bsk, bsj, c, csi, csj, bias, last, last_rows);
  } else {
    (tail ? &Block<Isa, MV, NR, true, false>
          : &Block<Isa, MV, NR, false, false>)(K, a, lda, b, bsk, bsj, c, csi, csj, bias, last, last_rows);
  }
}

// A block reads its MV x L rows of A in place, one column of A per step of K. With A's columns
// 4 KB or more apart (lda >= 1024 floats: HSCIC's n x n products) every step lands on another
// page (and likewise for B's rows in A B^T, below). Such an A is first copied into panels, one
// per row block by K, each column's rows contiguous and zero below M, which the blocks then read
// in order: 1024^3 went from 47 to 90-95 GFLOP/s on the AVX2 EPYC VM (docs/performance.md).
// The FMAs and their order are unchanged, so the result is the same to the bit.
constexpr Eigen::Index kPackStride = 1024;

// The panels of A for Tiled, one per row block: block q's rows [Start(q), Start(q) + Height(q))
// at Start(q) K, column k at offset k Height(q), zero below M. The buffer is the calling
// thread's, kept from one product to the next.
const float* PackedPanels(Eigen::Index M, Eigen::Index K, const float* a, Eigen::Index lda,
                          const RowBlocks& blocks) {
  thread_local std::vector<float> panels;
  const Eigen::Index size = blocks.lanes * blocks.vectors * K;
  if (static_cast<Eigen::Index>(panels.size()) < size) panels.resize(size);
  for (Eigen::Index q = 0; q < blocks.count; ++q) {
    const Eigen::Index i0 = blocks.Start(q), height = blocks.Height(q);
    const Eigen::Index rows = std::min<Eigen::Index>(height, M - i0);
    float* out = panels.data() + i0 * K;
    for (Eigen::Index k = 0; k < K; ++k, out += height) {
      const float* in = a + i0 + k * lda;
      std::copy(in, in + rows, out);
      std::fill(out + rows, out + height, 0.0f);
    }
  }
  return panels.data();
}

// C = A B (+ bias) tiled into blocks of MV vectors of rows by NR columns, with smaller blocks
// at the bottom and right edges. Each column panel of B (K x NR) stays in L1 while A's row
// blocks pass over it.
template <class Isa, int MV, int NR>
void Tiled(const GemmArgs& g) {
  constexpr int L = Isa::kLanes;
  const RowBlocks blocks(g.M, L, MV);
  const float* panels = g.lda >= kPackStride ? PackedPanels(g.M, g.K, g.a, g.lda, blocks) : nullptr;
  // B read with its rows 4 KB or more apart (B^T stored: A B^T of n x n matrices) is copied
  // too, one column panel at a time: K x NR, each row's NR entries contiguous.
  thread_local std::vector<float> b_panel;
  if (g.bsk >= kPackStride && static_cast<Eigen::Index>(b_panel.size()) < g.K * NR) b_panel.resize(g.K * NR);
  for (Eigen::Index j0 = 0; j0 < g.N; j0 += NR) {
    const int nr = static_cast<int>(std::min<Eigen::Index>(NR, g.N - j0));
    const float* bj = g.b + j0 * g.bsj;
    Eigen::Index bk = g.bsk, bc = g.bsj;
    if (g.bsk >= kPackStride) {
      for (Eigen::Index k = 0; k < g.K; ++k) {
        for (int j = 0; j < NR; ++j) b_panel[k * NR + j] = j < nr ? bj[k * g.bsk + j * g.bsj] : 0.0f;
      }
      bj = b_panel.data(), bk = NR, bc = 1;
    }
    for (Eigen::Index q = 0; q < blocks.count && blocks.Start(q) < g.M; ++q) {
      const Eigen::Index i0 = blocks.Start(q), height = blocks.Height(q);
      const int rows = static_cast<int>(std::min<Eigen::Index>(height, g.M - i0));
      const int mv = (rows + L - 1) / L;
      const int in_last = rows - L * (mv - 1);
      const float* ai = panels != nullptr ? panels + i0 * g.K : g.a + i0;
      RunBlock<Isa, MV, NR>(mv, nr, in_last, g.K, ai, panels != nullptr ? height : g.lda, bj, bk, bc,
                            g.c + i0 * g.csi + j0 * g.csj, g.csi, g.csj,
                            g.bias != nullptr ? g.bias + i0 : nullptr);
    }
  }
}

}  // namespace
}  // namespace copycat::nn::detail
