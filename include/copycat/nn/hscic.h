// The Hilbert-Schmidt conditional independence criterion HSCIC(X, Y | Z) as PALR estimates it
// on a minibatch (Seo et al., NeurIPS 2023; docs/methods.md): how much X still tells about Y
// once Z is known. PALR penalises HSCIC(embedding, a_{t-1} | a_t).
//
// With Gaussian kernels K_ab = exp(-|u_a - u_b|^2 / sigma2) on the n columns of X, Y and Z
// (no factor 2), W = (Kz + lambda n I)^{-1} Kz and w_i its column i:
//   HSCIC = (1/n) sum_i [ w_i' (Kx o Ky) w_i - 2 w_i' ((Kx w_i) o (Ky w_i)) + (w_i' Kx w_i)(w_i' Ky w_i) ].
// Only X carries a gradient: dL/dKx = (1/n)[Ky o WW' - 2 (W o KyW) W' + W diag(b) W'] with
// b_i = w_i' Ky w_i, then dL/dx_j = sum_k (G_jk + G_kj)(-2 / sigma2)(x_j - x_k) Kx_jk.
// One n x n Cholesky factorisation, W from its inverse (W = I - lambda n (Kz + lambda n I)^{-1},
// symmetric), and three n^3 products: in double precision by default, or in single precision
// (PALR's code runs it in PyTorch's float32), about twice as fast. With m distinct samples
// among the n, the same on m x m matrices.
#pragma once

#include <memory>

#include "copycat/nn/types.h"

namespace copycat::nn {

struct HscicOptions {
  double sigma2 = 1.0;           // kernel width, the same for X, Y and Z
  double lambda = 1e-5;          // ridge of the conditional mean embedding
  bool double_precision = true;  // false: every step in float32
  // Repeated samples (equal columns in x, y and z, as a batch drawn with replacement has)
  // computed once with their counts: the same estimate and gradient on m x m matrices for m
  // distinct samples (hscic.cpp). false: on the n x n matrices, as written above.
  bool merge_repeats = true;
};

// The estimate's n x n matrices (fourteen of them: 56 MB in float32 at PALR's n = 1024), kept
// from one call to the next so that a training loop allocates them once (with repeats they are
// m x m, and a batch with another count of distinct samples resizes them). A copy starts empty.
class HscicWorkspace {
 public:
  HscicWorkspace();
  ~HscicWorkspace();
  HscicWorkspace(const HscicWorkspace&);
  HscicWorkspace& operator=(const HscicWorkspace&);

 private:
  struct Buffers;
  friend double Hscic(const Mat&, const Mat&, const Mat&, const HscicOptions&, Mat*, double, HscicWorkspace*);
  std::unique_ptr<Buffers> buffers_;
};

// x: dx x n, y: dy x n, z: dz x n (n >= 2). With `grad_x`, writes scale * dHSCIC/dx. With
// `workspace`, its buffers are used (and no matrix is allocated once they have the size).
double Hscic(const Mat& x, const Mat& y, const Mat& z, const HscicOptions& options, Mat* grad_x = nullptr,
             double scale = 1.0, HscicWorkspace* workspace = nullptr);

}  // namespace copycat::nn
