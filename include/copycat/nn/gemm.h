// The three matrix products of a Linear layer, on the layer's column-major matrices:
//   Y  = W X      (forward)          MatMul
//   dW = dY X^T   (weight gradient)  MatMulTransB
//   dX = W^T dY   (input gradient)   MatMulTransA
// float32 with AVX-512: the project's own register-blocked kernel (accumulators for a
// 48 x 8 or 64 x 6 block of C held in registers, A read in place, B broadcast), about 1.5x
// Eigen's general product on the paper's shapes (docs/performance.md). Other scalar types,
// machines without AVX-512 and small products (fewer than 16 rows, 8 columns or 8 inner
// terms, e.g. batch-1 inference or a 3-action output) use Eigen. Deterministic: the same
// inputs give the same bits; the results differ from Eigen's only by rounding.
#pragma once

#include "copycat/nn/types.h"

namespace copycat::nn {

// *c = a * b; *c is resized to (a.rows(), b.cols()).
void MatMul(const Mat& a, const Mat& b, Mat* c);
// *c = a * b^T; *c is resized to (a.rows(), b.rows()).
void MatMulTransB(const Mat& a, const Mat& b, Mat* c);
// *c = a^T * b. *c is resized to (a.cols(), b.cols()); `scratch` holds transposed copies
// (sized on first use: no allocation once shapes are steady).
struct TransAScratch {
  Mat bt, ct;
};
void MatMulTransA(const Mat& a, const Mat& b, Mat* c, TransAScratch* scratch);

// True if products of this shape (rows x cols of C, inner size) take the own kernel.
bool UsesOwnKernel(Eigen::Index rows, Eigen::Index cols, Eigen::Index inner);

}  // namespace copycat::nn
