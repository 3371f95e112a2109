// The three matrix products of a Linear layer, on the layer's column-major matrices:
//   Y  = W X (+ b)  (forward)          MatMul
//   dW = dY X^T     (weight gradient)  MatMulTransB
//   dX = W^T dY     (input gradient)   MatMulTransA
// float32 with AVX-512 or AVX2+FMA: the project's own register-blocked kernel (accumulators
// for a block of C held in registers, starting from the bias; A read in place, B broadcast:
// 48 x 8 or 64 x 6 with AVX-512, 16 x 6 with AVX2; src/core/nn/gemm_*.cpp), faster than
// Eigen's general product on the paper's shapes (docs/performance.md). A^T B runs as B^T A
// between two transposes of the batch-sized matrices; an operand with fewer than 16 rows (a
// 3-action output layer) is turned the other way round so that the kernel still takes the
// product. An A whose columns are 1024 floats or more apart (or B^T's rows, in A B^T) is
// first copied into contiguous panels, so that large products (PALR's 1024 x 1024) do not
// step across a page per term; the result is the same to the bit. The float64 build,
// machines without either instruction set and the remaining small products (e.g. batch-1
// inference) use Eigen. Deterministic: the same inputs, kernel and precision give the same
// bits; kernels differ from each other and from Eigen only by rounding. Under Precision::kBf16
// (below) every product of the thread is that of the bf16-rounded operands, to fp32 rounding.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "copycat/common/options.h"
#include "copycat/nn/types.h"

namespace copycat::nn {

// The arithmetic of the products on the calling thread. kFp32 (the default): the kernels
// above. kBf16: mixed precision (Kalamkar et al. 2019) for the own kernel's shapes: both
// operands rounded to bf16 (round to nearest even) on the way in, the products summed in fp32
// by vdpbf16ps; C, the bias and everything outside the products stay fp32. Only where the CPU
// has AVX512_BF16 (Bf16Available). Products the own kernel does not take stay fp32.
enum class Precision { kFp32, kBf16 };

}  // namespace copycat::nn

namespace copycat {
template <>
struct EnumNames<nn::Precision> {
  static constexpr std::pair<nn::Precision, const char*> kValues[] = {{nn::Precision::kFp32, "fp32"},
                                                                      {nn::Precision::kBf16, "bf16"}};
};
}  // namespace copycat

namespace copycat::nn {

// True if the bf16 kernel is built in, this CPU has AVX512_BF16 and it is not switched off.
bool Bf16Available();
// Process-wide: off makes Bf16Available() false, as on a CPU without AVX512_BF16 (for tests
// of the refusal and the fallback on any machine).
void SetBf16Enabled(bool enabled);
Precision ThreadPrecision();
// Sets the calling thread's precision until the end of the scope. Throws
// copycat::FailedPrecondition for kBf16 where !Bf16Available(), naming what is missing.
class ScopedPrecision {
 public:
  explicit ScopedPrecision(Precision precision);
  ~ScopedPrecision();
  ScopedPrecision(const ScopedPrecision&) = delete;
  ScopedPrecision& operator=(const ScopedPrecision&) = delete;

 private:
  Precision saved_;
};

// The bf16 copies of a weight matrix W (out x in) in the two layouts the bf16 kernel reads a
// weight in: the panels of W, for the forward product W X, and W's columns as pairs, for the
// input gradient (dY^T W, see MatMulTransA). A Linear layer keeps one, rebuilds it from W when
// it is stale, and Adam rewrites it from the values it has just computed (Refresh, a block of
// columns at a time, while they are in L1), so that the products do not read, round and
// repack W in every call. The copies are exactly what the products would pack from W
// themselves: the results are the same to the bit either way.
//
// Staleness: anything that writes W must call MarkStale. Layer::CollectParams hands out W for
// writing, so it marks it stale (checkpoints, flat parameter vectors, initialisers); Adam,
// which keeps its parameters, refreshes or marks it after each update.
class Bf16Weights {
 public:
  bool fresh() const { return fresh_; }
  void MarkStale() { fresh_ = false; }
  // Whether Adam should rewrite the copies after each update (the layer's products run in
  // bf16); when not, Adam marks them stale.
  bool active() const { return active_; }
  void set_active(bool on) { active_ = on; }
  // The copies of all of w; then fresh.
  void Rebuild(const Mat& w);
  // The copies of w's columns [j0, j1), j0 a multiple of kRefreshColumns; the caller marks
  // them fresh (MarkFresh) once every column is done. The buffers are sized to w's shape.
  static constexpr Eigen::Index kRefreshColumns = 16;
  void Refresh(const Mat& w, Eigen::Index j0, Eigen::Index j1);
  void MarkFresh() { fresh_ = true; }

  // For nn/gemm: the panels of W and W's columns.
  const uint32_t* forward() const { return forward_.data(); }
  const uint32_t* backward() const { return backward_.data(); }

 private:
  void Size(const Mat& w);
  std::vector<uint32_t> forward_, backward_;
  Eigen::Index rows_ = -1, cols_ = -1;
  bool fresh_ = false, active_ = false;
};

// *c = a * b [+ bias, a column of a.rows(), added to every column]; *c is resized to
// (a.rows(), b.cols()). The own kernels start their accumulators from the bias. Under kBf16,
// a_bf16 (fresh copies of a, or nullptr) spares the bf16 kernel rounding a.
void MatMul(const Mat& a, const Mat& b, Mat* c, const Mat* bias = nullptr,
            const Bf16Weights* a_bf16 = nullptr);
// *c = a * b^T; *c is resized to (a.rows(), b.rows()).
void MatMulTransB(const Mat& a, const Mat& b, Mat* c);
// *c = a^T * b. *c is resized to (a.cols(), b.cols()); `scratch` holds the transposed copies
// (b and c, or a when it has few rows; sized on first use: no allocation once shapes are steady).
struct TransAScratch {
  Mat at, bt, ct;
};
// Under kBf16, a_bf16 (fresh copies of a, or nullptr) spares the bf16 kernel rounding a.
void MatMulTransA(const Mat& a, const Mat& b, Mat* c, TransAScratch* scratch,
                  const Bf16Weights* a_bf16 = nullptr);

// *out = in^T (resized), in 8 x 8 register tiles where AVX is built in.
void Transpose(const Mat& in, Mat* out);

// The implementations of the products: the best one built in is active. The others are for
// tests and benchmarks (every kernel built in is tested on the build machine; `copycat bench
// nn` compares them in one run).
enum class GemmKernel { kEigen, kAvx2, kAvx512 };
const char* Name(GemmKernel kernel);
// The kernel of that Name. Throws copycat::InvalidArgument naming the known ones.
GemmKernel GemmKernelNamed(const std::string& name);
std::vector<GemmKernel> AvailableGemmKernels();  // Eigen first, the best last
GemmKernel ActiveGemmKernel();
// Process-wide. Throws copycat::InvalidArgument for a kernel not built into this binary.
void SetGemmKernel(GemmKernel kernel);

// True if products of this shape (rows x cols of C, inner size) take the own kernel.
bool UsesOwnKernel(Eigen::Index rows, Eigen::Index cols, Eigen::Index inner);

}  // namespace copycat::nn
