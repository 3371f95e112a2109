// The AVX-512 kernel (nn/gemm.h): 32 zmm registers, blocks of 24 accumulators.
#include "gemm_block.h"

#if defined(__AVX512F__)
#include <immintrin.h>

namespace copycat::nn::detail {
namespace {

struct Avx512 {
  using V = __m512;
  using Mask = __mmask16;
  static constexpr int kLanes = 16;
  // Prefetching A 2, 4, 8 or 16 columns ahead (all of its lines) gained nothing on the Zen 5
  // EPYC VM (2026-12-22, the layer's three products): the hardware prefetcher keeps up.
  static constexpr int kPrefetchColumns = 0;
  static V Zero() { return _mm512_setzero_ps(); }
  static V Load(const float* p) { return _mm512_loadu_ps(p); }
  static V LoadFirst(const float* p, Mask m) { return _mm512_maskz_loadu_ps(m, p); }
  static V Broadcast(const float* p) { return _mm512_set1_ps(*p); }
  static V Fma(V a, V b, V c) { return _mm512_fmadd_ps(a, b, c); }
  static void Store(float* p, V v) { _mm512_storeu_ps(p, v); }
  static void StoreFirst(float* p, Mask m, V v) { _mm512_mask_storeu_ps(p, m, v); }
  static Mask FirstLanes(int n) { return static_cast<Mask>((1u << n) - 1); }
};

// 24 accumulators either way: 64 x 6 blocks when M is a multiple of 64 (e.g. a batch of 64 as
// rows) or N a multiple of 6 but not of 8 (E's weight gradients, 300 columns: 4% faster than
// 48 x 8 in a standalone harness, 2026-12-22; the forward product's 64 columns run 6% slower
// on it), else 48 x 8.
void GemmAvx512(const GemmArgs& g) {
  if (g.M % 64 == 0 || (g.N % 6 == 0 && g.N % 8 != 0)) return Tiled<Avx512, 4, 6>(g);
  Tiled<Avx512, 3, 8>(g);
}

}  // namespace

const GemmFn kGemmAvx512 = &GemmAvx512;

}  // namespace copycat::nn::detail
#else
namespace copycat::nn::detail {
const GemmFn kGemmAvx512 = nullptr;
}  // namespace copycat::nn::detail
#endif
