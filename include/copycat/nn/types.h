// Scalar and matrix types of the neural-network core.
//
// Activations are stored features x batch (one column per sample), column-major, so a
// Linear layer is one GEMM: Y = W X + b. The scalar is float; a float64 build of the same
// sources (COPYCAT_NN_DOUBLE) backs the finite-difference gradient tests.
#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

namespace copycat::nn {

#ifdef COPYCAT_NN_DOUBLE
using Scalar = double;
#else
using Scalar = float;
#endif

using Mat = Eigen::Matrix<Scalar, Eigen::Dynamic, Eigen::Dynamic>;
using Vec = Eigen::Matrix<Scalar, Eigen::Dynamic, 1>;

enum class Mode { kTrain, kEval };

class Bf16Weights;  // nn/gemm.h

// A trainable tensor and its gradient (same shape), owned by a layer; for a Linear layer's
// weight also its bf16 copies, which whoever writes the value must refresh or mark stale.
struct Param {
  std::string name;
  Mat* value = nullptr;
  Mat* grad = nullptr;
  Bf16Weights* bf16 = nullptr;
};

// Resizes m only when the shape changes (no allocation in steady state).
inline void EnsureShape(Mat& m, Eigen::Index rows, Eigen::Index cols) {
  if (m.rows() != rows || m.cols() != cols) m.resize(rows, cols);
}

}  // namespace copycat::nn
