// Inside nn/gemm: the own kernels' common entry, one per instruction set, each in its own
// translation unit built for that instruction set (gemm_avx512.cpp, gemm_avx2.cpp without
// AVX-512 so that it uses AVX2's 16 registers as on an AVX2 machine, gemm_bf16.cpp).
#pragma once

#include <Eigen/Core>
#include <cstdint>

namespace copycat::nn::detail {

// float: the kernels are float32 only. (The float64 build of nn/, for gradient checks, builds
// none of them; its GemmArgs holds doubles only so that gemm.cpp's unreachable calls compile.)
#if defined(COPYCAT_NN_DOUBLE)
using KernelScalar = double;
#else
using KernelScalar = float;
#endif

// C (M x N) = A (M x K) B (K x N) [+ bias, one entry a row of C], where A(i, k) = a[i + k lda],
// B(k, j) = b[k bsk + j bsj] (bsk = 1, bsj = ldb: B as stored; bsk = ldb, bsj = 1: B
// transposed) and C(i, j) = c[i csi + j csj] (csi = 1, csj = ldc: C as stored; csi = ldc,
// csj = 1: C^T is written, lane by lane; no bias then).
struct GemmArgs {
  Eigen::Index M, N, K;
  const KernelScalar* a;
  Eigen::Index lda;
  const KernelScalar* b;
  Eigen::Index bsk, bsj;
  KernelScalar* c;
  Eigen::Index csi, csj;
  const KernelScalar* bias = nullptr;
  // bf16 kernel only: A already in its panels (as the kernel would pack a: PackBf16Weights), or
  // nullptr (a is then read and packed).
  const uint32_t* a_bf16 = nullptr;
  // bf16 kernel only, B as stored (bsk = 1): B's columns already as pairs in order, column j
  // at b_bf16 + j ceil(K / 2), or nullptr.
  const uint32_t* b_bf16 = nullptr;
};
using GemmFn = void (*)(const GemmArgs&);

namespace {
// The row blocks of an M-row A for blocks of up to MV vectors of L rows, the vectors dealt out
// evenly: 300 rows in 48-row blocks as 3,3,3,3,3,2,2 vectors, not 3,3,3,3,3,3,1, whose last
// block's few accumulators could not hide the FMA latency. Block q holds rows [Start(q),
// Start(q) + Height(q)), the last one reaching past M. Which block computes a row does not
// change its sums. (Internal linkage, as everything the kernels' translation units share:
// each is built with other instruction-set flags.)
struct RowBlocks {
  Eigen::Index lanes, vectors, count, base, extra;
  RowBlocks(Eigen::Index M, int L, int MV)
      : lanes(L),
        vectors((M + L - 1) / L),
        count(vectors > MV ? (vectors + MV - 1) / MV : 1),
        base(vectors / count),
        extra(vectors % count) {}
  Eigen::Index Start(Eigen::Index q) const { return lanes * (q * base + (q < extra ? q : extra)); }
  Eigen::Index Height(Eigen::Index q) const { return lanes * (base + (q < extra ? 1 : 0)); }
};
}  // namespace

// Each is built only where its instruction set is: nullptr otherwise (see gemm.cpp).
extern const GemmFn kGemmAvx512;
extern const GemmFn kGemmAvx2;

// bf16: A and B rounded to bf16 (round to nearest even) on the way in, products summed in
// fp32 by vdpbf16ps, two inner terms an instruction. Same arguments and layout as above;
// nullptr where the compiler cannot build AVX512_BF16. Check CpuHasBf16() before calling.
extern const GemmFn kGemmBf16;
bool CpuHasBf16();
// The size in words of the bf16 kernel's panels of an M x K A.
Eigen::Index Bf16PanelWords(Eigen::Index M, Eigen::Index K);
// Columns [j0, j1) of W (rows x cols, j0 even) into `forward`, the panels of W (as A of W X),
// and `backward`, W's columns as pairs (as B of dY^T W) (nn::Bf16Weights sizes them). Needs
// kGemmBf16.
void PackBf16Weights(const KernelScalar* w, Eigen::Index rows, Eigen::Index cols, Eigen::Index j0,
                     Eigen::Index j1, uint32_t* forward, uint32_t* backward);

}  // namespace copycat::nn::detail
