#include "copycat/nn/random.h"
#include "copycat/nn/profile.h"

#include <math.h>

#include <algorithm>

namespace copycat::nn {

void FillNormal(Rng& rng, Mat* m) {
  const profile::Scope scope("sampling (normal)");
  Scalar* out = m->data();
  const Eigen::Index n = m->size();
  constexpr float kTwoPi = 6.28318530718f;
  constexpr Eigen::Index kBlock = 256;  // pairs per block (stack arrays: no allocation)
  float u1[kBlock], u2[kBlock], c[kBlock], s[kBlock];
  for (Eigen::Index p0 = 0; 2 * p0 < n; p0 += kBlock) {
    const Eigen::Index pairs = std::min<Eigen::Index>(kBlock, (n - 2 * p0 + 1) / 2);
    // Two uniforms in (0, 1] and [0, 1) from the halves of one engine draw (24 bits each).
    for (Eigen::Index q = 0; q < pairs; ++q) {
      const uint64_t bits = rng.NextU64();
      u1[q] = (static_cast<float>(bits >> 40) + 1.0f) * 0x1.0p-24f;
      u2[q] = static_cast<float>((bits >> 8) & 0xFFFFFF) * 0x1.0p-24f;
    }
    // Box-Muller, vectorised (this file is built with -ffast-math: glibc's vector logf,
    // sinf, cosf; u1 > 0, so the logarithm is finite).
#pragma omp simd
    for (Eigen::Index q = 0; q < pairs; ++q) u1[q] = sqrtf(-2.0f * logf(u1[q]));
#pragma omp simd
    for (Eigen::Index q = 0; q < pairs; ++q) c[q] = u1[q] * cosf(kTwoPi * u2[q]);
#pragma omp simd
    for (Eigen::Index q = 0; q < pairs; ++q) s[q] = u1[q] * sinf(kTwoPi * u2[q]);
    Scalar* o = out + 2 * p0;
    const Eigen::Index left = n - 2 * p0;
    for (Eigen::Index q = 0; q < pairs; ++q) {
      o[2 * q] = static_cast<Scalar>(c[q]);
      if (2 * q + 1 < left) o[2 * q + 1] = static_cast<Scalar>(s[q]);
    }
  }
}

}  // namespace copycat::nn
