// A sequence of layers built from a list of LayerSpecs (configs), plus flat views of its
// parameters for optimisers, checkpoints and TRPO.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "copycat/nn/layers.h"

namespace copycat::nn {

class Mlp {
 public:
  Mlp() = default;
  Mlp(const std::vector<LayerSpec>& specs, int in_dim, Rng& rng);

  const Mat& Forward(const Mat& x, Mode mode);
  // Returns the input gradient (empty unless need_input_grad).
  const Mat& Backward(const Mat& dy, bool need_input_grad, bool need_param_grads);
  // dy = d output along the parameter tangent `dparams` (CollectParams order) at the last
  // Forward input, with the input held fixed.
  void JvpParams(const std::vector<const Mat*>& dparams, Mat* dy);

  int in_dim() const { return in_dim_; }
  int out_dim() const;
  size_t num_layers() const { return layers_.size(); }
  Layer& layer(size_t i) { return *layers_[i]; }
  const std::vector<LayerSpec>& specs() const { return specs_; }

  // The first Linear layer (the one that reads the input, after any elementwise layer such as
  // Dropout) keeps its products in fp32 under Precision::kBf16. For networks that read the
  // observation window: the differences between its frames, where a history policy finds
  // velocities, are below bf16's 8-bit resolution (docs/performance.md, the bf16 study).
  void KeepInputProductsFp32();

  // Names are prefix + "<layer index>." + "weight"/"bias"/...
  std::vector<Param> Params(const std::string& prefix = "");
  std::vector<Param> Buffers(const std::string& prefix = "");
  size_t NumParams();

 private:
  std::vector<LayerSpec> specs_;
  int in_dim_ = 0;
  std::vector<std::unique_ptr<Layer>> layers_;
  Eigen::Index last_batch_ = 0;
  Mat jvp_zero_, jvp_a_, jvp_b_;
};

// The paper's networks (authors' code): encoder E = Linear(in, width, no bias)-BN-LReLU,
// then (depth - 1) x [Linear(width, width)-BN-LReLU], then Linear(width, out);
// head (F, D) = LReLU-Linear(in, width)-LReLU-Linear(width, out).
std::vector<LayerSpec> EncoderSpecs(int width, int depth, int out, double slope = 0.2);
std::vector<LayerSpec> HeadSpecs(int width, int out, double slope = 0.2);
// A plain MLP: [Linear(width)-act] x hidden_layers, then Linear(out).
std::vector<LayerSpec> PlainSpecs(const std::vector<int>& hidden, int out, LayerType activation);

// Flat parameter vectors (in Params order).
size_t TotalSize(const std::vector<Param>& params);
void FlattenValues(const std::vector<Param>& params, Vec* out);
void FlattenGrads(const std::vector<Param>& params, Vec* out);
void SetValues(const std::vector<Param>& params, const Vec& flat);

}  // namespace copycat::nn
