// The AVX2 kernel (nn/gemm.h): 16 ymm registers, 16 x 6 blocks (12 accumulators + 2 rows of
// A + 1 broadcast). Built without AVX-512 (CMakeLists.txt: -mno-avx512f), so that on an
// AVX-512 machine it still uses AVX2's 16 registers and encodings, as it would on an AVX2
// machine.
#include "gemm_block.h"

#if defined(__AVX2__) && defined(__FMA__)
#include <immintrin.h>

#if defined(__AVX512F__)
#error "gemm_avx2.cpp must be built without AVX-512 (-mno-avx512f)"
#endif

namespace copycat::nn::detail {
namespace {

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

void GemmAvx2(const GemmArgs& g) { Tiled<Avx2, 2, 6>(g); }

}  // namespace

const GemmFn kGemmAvx2 = &GemmAvx2;

}  // namespace copycat::nn::detail
#else
namespace copycat::nn::detail {
const GemmFn kGemmAvx2 = nullptr;
}  // namespace copycat::nn::detail
#endif
