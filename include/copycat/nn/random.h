// Filling matrices with seeded random numbers.
#pragma once

#include "copycat/common/rng.h"
#include "copycat/nn/types.h"

namespace copycat::nn {

// Fills m with standard normals (Box-Muller on 24-bit halves of the engine's output:
// fast, deterministic given the stream).
void FillNormal(Rng& rng, Mat* m);

}  // namespace copycat::nn
