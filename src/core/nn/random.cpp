#include "copycat/nn/random.h"

#include <cmath>

namespace copycat::nn {

void FillNormal(Rng& rng, Mat* m) {
  Scalar* out = m->data();
  const Eigen::Index n = m->size();
  constexpr double kTwoPi = 6.283185307179586;
  for (Eigen::Index i = 0; i < n; i += 2) {
    const uint64_t bits = rng.NextU64();
    // Two uniforms in (0, 1] and [0, 1) from the halves (24 bits each).
    const double u1 = (static_cast<double>(bits >> 40) + 1.0) * 0x1.0p-24;
    const double u2 = static_cast<double>((bits >> 8) & 0xFFFFFF) * 0x1.0p-24;
    const double r = std::sqrt(-2.0 * std::log(u1));
    out[i] = static_cast<Scalar>(r * std::cos(kTwoPi * u2));
    if (i + 1 < n) out[i + 1] = static_cast<Scalar>(r * std::sin(kTwoPi * u2));
  }
}

}  // namespace copycat::nn
