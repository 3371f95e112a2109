// Layers with analytic backward passes (and forward-mode JVPs where TRPO needs them).
//
// Contract: Forward(x) returns a reference to the layer's own output buffer, valid until the
// next Forward; the layer keeps a pointer to x for Backward, so x must stay alive and
// unchanged until then. Backward(dy) returns the input gradient (empty when not asked for)
// and overwrites the parameter gradients when asked. Buffers are sized on the first call
// with a given batch size; later calls with that size do not allocate.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "copycat/common/options.h"
#include "copycat/common/rng.h"
#include "copycat/nn/gemm.h"
#include "copycat/nn/types.h"

namespace copycat::nn {

enum class LayerType { kLinear, kReLU, kLeakyReLU, kTanh, kBatchNorm, kDropout, kGru };

}  // namespace copycat::nn

namespace copycat {
template <>
struct EnumNames<nn::LayerType> {
  static constexpr std::pair<nn::LayerType, const char*> kValues[] = {
      {nn::LayerType::kLinear, "linear"},
      {nn::LayerType::kReLU, "relu"},
      {nn::LayerType::kLeakyReLU, "leaky_relu"},
      {nn::LayerType::kTanh, "tanh"},
      {nn::LayerType::kBatchNorm, "batch_norm"},
      {nn::LayerType::kDropout, "dropout"},
      {nn::LayerType::kGru, "gru"}};
};
}  // namespace copycat

namespace copycat::nn {

// One layer of an MLP, as written in configs and checkpoints.
struct LayerSpec {
  LayerType type = LayerType::kLinear;
  int out = 0;            // linear: output features; gru: hidden size
  int steps = 1;          // gru: the input is `steps` equal chunks, oldest first
  bool bias = true;       // linear
  double slope = 0.2;     // leaky_relu
  double momentum = 0.1;  // batch_norm (PyTorch convention)
  double eps = 1e-5;      // batch_norm
  double p = 0.5;         // dropout: drop probability
  int slice_begin = 0;    // dropout acts on input rows [slice_begin, slice_end)
  int slice_end = -1;     // -1: to the end

  template <typename Self, typename V>
  static void Fields(Self& self, V& v) {
    v("type", self.type);
    v("out", self.out);
    v("steps", self.steps);
    v("bias", self.bias);
    v("slope", self.slope);
    v("momentum", self.momentum);
    v("eps", self.eps);
    v("p", self.p);
    v("slice_begin", self.slice_begin);
    v("slice_end", self.slice_end);
  }
  void Validate() const;
};

class Layer {
 public:
  virtual ~Layer() = default;
  virtual int in_dim() const { return in_dim_; }
  virtual int out_dim() const = 0;
  virtual const Mat& Forward(const Mat& x, Mode mode) = 0;
  virtual const Mat& Backward(const Mat& dy, bool need_input_grad, bool need_param_grads) = 0;
  // Forward-mode derivative at the last Forward input: dy = J dx (dparams = tangent of the
  // parameters, in CollectParams order, or nullptr for zero). Only for layers TRPO uses.
  virtual void Jvp(const Mat& dx, const std::vector<const Mat*>* dparams, size_t* param_index, Mat* dy) const;
  virtual void CollectParams(const std::string& prefix, std::vector<Param>* out) {
    (void)prefix;
    (void)out;
  }
  // Non-trainable state saved with checkpoints (BatchNorm running statistics).
  virtual void CollectBuffers(const std::string& prefix, std::vector<Param>* out) {
    (void)prefix;
    (void)out;
  }
  const LayerSpec& spec() const { return spec_; }

 protected:
  Layer(LayerSpec spec, int in_dim) : spec_(spec), in_dim_(in_dim) {}
  LayerSpec spec_;
  int in_dim_;
  const Mat* x_ = nullptr;  // last Forward input
  Mat y_, dx_;
};

// y = W x + b. Xavier-uniform W, zero b.
class Linear : public Layer {
 public:
  Linear(const LayerSpec& spec, int in_dim, Rng& rng);
  int out_dim() const override { return spec_.out; }
  const Mat& Forward(const Mat& x, Mode mode) override;
  const Mat& Backward(const Mat& dy, bool need_input_grad, bool need_param_grads) override;
  void Jvp(const Mat& dx, const std::vector<const Mat*>* dparams, size_t* param_index,
           Mat* dy) const override;
  void CollectParams(const std::string& prefix, std::vector<Param>* out) override;
  Mat& weight() { return w_; }
  Mat& bias() { return b_; }
  // This layer's products stay fp32 whatever the thread's precision (nn/gemm.h): set on the
  // layer that reads the observation window (Mlp::KeepInputProductsFp32).
  void set_fp32_products(bool on) { fp32_products_ = on; }

 private:
  // Under kBf16, the fresh bf16 copies of W (rebuilt if stale); else nullptr.
  const Bf16Weights* Copies(bool uses_kernel);
  bool fp32_products_ = false;
  Mat w_, b_, dw_, db_;
  TransAScratch scratch_;
  Bf16Weights w_bf16_;
};

// ReLU, LeakyReLU(slope) and Tanh.
class Activation : public Layer {
 public:
  Activation(const LayerSpec& spec, int in_dim) : Layer(spec, in_dim) {}
  int out_dim() const override { return in_dim_; }
  const Mat& Forward(const Mat& x, Mode mode) override;
  const Mat& Backward(const Mat& dy, bool need_input_grad, bool need_param_grads) override;
  void Jvp(const Mat& dx, const std::vector<const Mat*>* dparams, size_t* param_index,
           Mat* dy) const override;
};

// Batch statistics in training (biased variance to normalise, unbiased for the running
// estimate, as PyTorch), running statistics in evaluation. Affine gamma/beta.
class BatchNorm : public Layer {
 public:
  BatchNorm(const LayerSpec& spec, int in_dim);
  int out_dim() const override { return in_dim_; }
  const Mat& Forward(const Mat& x, Mode mode) override;
  const Mat& Backward(const Mat& dy, bool need_input_grad, bool need_param_grads) override;
  void CollectParams(const std::string& prefix, std::vector<Param>* out) override;
  void CollectBuffers(const std::string& prefix, std::vector<Param>* out) override;
  const Mat& running_mean() const { return running_mean_; }
  const Mat& running_var() const { return running_var_; }

 private:
  Mat gamma_, beta_, dgamma_, dbeta_, running_mean_, running_var_;
  Vec mean_, inv_std_, scale_;
  Mat xhat_;
  Mode last_mode_ = Mode::kEval;
};

// Inverted dropout on input rows [slice_begin, slice_end): kept entries are scaled by
// 1 / (1 - p) in training; identity in evaluation.
class Dropout : public Layer {
 public:
  Dropout(const LayerSpec& spec, int in_dim, Rng& rng);
  int out_dim() const override { return in_dim_; }
  const Mat& Forward(const Mat& x, Mode mode) override;
  const Mat& Backward(const Mat& dy, bool need_input_grad, bool need_param_grads) override;
  const Mat& mask() const { return mask_; }

 private:
  Rng& rng_;
  int begin_, end_;
  Mat mask_;  // scale per entry of the slice (0 or 1/(1-p)); empty in evaluation
};

// A GRU run over the input read as `steps` chunks of in_dim / steps features (the
// observation history, oldest first) from a zero state; outputs the last hidden state.
// Backpropagation through time over all steps. Gates stacked [reset; update; new] as in
// PyTorch; weights and biases ~ U(-1/sqrt(hidden), 1/sqrt(hidden)). The hidden-to-hidden
// products run on nn/gemm.h's kernel and are skipped at the first step, whose state is zero.
class Gru : public Layer {
 public:
  Gru(const LayerSpec& spec, int in_dim, Rng& rng);
  int out_dim() const override { return spec_.out; }
  const Mat& Forward(const Mat& x, Mode mode) override;
  const Mat& Backward(const Mat& dy, bool need_input_grad, bool need_param_grads) override;
  void CollectParams(const std::string& prefix, std::vector<Param>* out) override;

 private:
  int step_dim_;
  Mat wi_, wh_, bi_, bh_, dwi_, dwh_, dbi_, dbh_;
  std::vector<Mat> h_;                // h_[0] = 0, h_[t+1] after step t
  std::vector<Mat> r_, z_, n_, ghn_;  // per step
  Mat gi_, gh_, dh_, dgi_, dgh_, tmp_, prod_;
  Mat dwh_step_;  // a step's share of dwh (its own buffer: prod_ has the shape of dh)
  TransAScratch scratch_;
};

std::unique_ptr<Layer> MakeLayer(const LayerSpec& spec, int in_dim, Rng& rng);

}  // namespace copycat::nn
