#include "copycat/nn/mlp.h"

#include "copycat/common/check.h"

namespace copycat::nn {

Mlp::Mlp(const std::vector<LayerSpec>& specs, int in_dim, Rng& rng) : specs_(specs), in_dim_(in_dim) {
  COPYCAT_CHECK_ARG(in_dim >= 1, "mlp: input size is ", in_dim, "; expected >= 1");
  COPYCAT_CHECK_ARG(!specs.empty(), "mlp: no layers");
  int dim = in_dim;
  for (const auto& spec : specs) {
    layers_.push_back(MakeLayer(spec, dim, rng));
    dim = layers_.back()->out_dim();
  }
}

void Mlp::KeepInputProductsFp32() {
  for (auto& layer : layers_) {
    if (auto* linear = dynamic_cast<Linear*>(layer.get())) {
      linear->set_fp32_products(true);
      return;
    }
  }
}

int Mlp::out_dim() const { return layers_.empty() ? in_dim_ : layers_.back()->out_dim(); }

const Mat& Mlp::Forward(const Mat& x, Mode mode) {
  COPYCAT_CHECK_ARG(x.rows() == in_dim_, "mlp: input has ", x.rows(), " rows; expected ", in_dim_);
  last_batch_ = x.cols();
  const Mat* h = &x;
  for (auto& layer : layers_) h = &layer->Forward(*h, mode);
  return *h;
}

const Mat& Mlp::Backward(const Mat& dy, bool need_input_grad, bool need_param_grads) {
  const Mat* g = &dy;
  for (size_t i = layers_.size(); i-- > 0;) {
    g = &layers_[i]->Backward(*g, i > 0 || need_input_grad, need_param_grads);
  }
  return *g;
}

void Mlp::JvpParams(const std::vector<const Mat*>& dparams, Mat* dy) {
  // The input is held fixed: its tangent is zero.
  EnsureShape(jvp_zero_, in_dim_, last_batch_);
  jvp_zero_.setZero();
  size_t index = 0;
  const Mat* in = &jvp_zero_;
  Mat* bufs[2] = {&jvp_a_, &jvp_b_};
  for (size_t i = 0; i < layers_.size(); ++i) {
    Mat* out = bufs[i % 2];
    layers_[i]->Jvp(*in, &dparams, &index, out);
    in = out;
  }
  *dy = *in;
}

std::vector<Param> Mlp::Params(const std::string& prefix) {
  std::vector<Param> out;
  for (size_t i = 0; i < layers_.size(); ++i)
    layers_[i]->CollectParams(prefix + std::to_string(i) + ".", &out);
  return out;
}

std::vector<Param> Mlp::Buffers(const std::string& prefix) {
  std::vector<Param> out;
  for (size_t i = 0; i < layers_.size(); ++i)
    layers_[i]->CollectBuffers(prefix + std::to_string(i) + ".", &out);
  return out;
}

size_t Mlp::NumParams() { return TotalSize(Params()); }

std::vector<LayerSpec> EncoderSpecs(int width, int depth, int out, double slope) {
  std::vector<LayerSpec> specs;
  for (int i = 0; i < depth; ++i) {
    LayerSpec lin;
    lin.type = LayerType::kLinear;
    lin.out = width;
    lin.bias = i > 0;  // the first Linear has no bias (it is followed by BatchNorm)
    specs.push_back(lin);
    LayerSpec bn;
    bn.type = LayerType::kBatchNorm;
    specs.push_back(bn);
    LayerSpec act;
    act.type = LayerType::kLeakyReLU;
    act.slope = slope;
    specs.push_back(act);
  }
  LayerSpec last;
  last.type = LayerType::kLinear;
  last.out = out;
  specs.push_back(last);
  return specs;
}

std::vector<LayerSpec> HeadSpecs(int width, int out, double slope) {
  LayerSpec act;
  act.type = LayerType::kLeakyReLU;
  act.slope = slope;
  LayerSpec hidden;
  hidden.type = LayerType::kLinear;
  hidden.out = width;
  LayerSpec last;
  last.type = LayerType::kLinear;
  last.out = out;
  return {act, hidden, act, last};
}

std::vector<LayerSpec> PlainSpecs(const std::vector<int>& hidden, int out, LayerType activation) {
  std::vector<LayerSpec> specs;
  for (int width : hidden) {
    LayerSpec lin;
    lin.out = width;
    specs.push_back(lin);
    LayerSpec act;
    act.type = activation;
    specs.push_back(act);
  }
  LayerSpec last;
  last.out = out;
  specs.push_back(last);
  return specs;
}

size_t TotalSize(const std::vector<Param>& params) {
  size_t n = 0;
  for (const auto& p : params) n += static_cast<size_t>(p.value->size());
  return n;
}

void FlattenValues(const std::vector<Param>& params, Vec* out) {
  out->resize(static_cast<Eigen::Index>(TotalSize(params)));
  Eigen::Index k = 0;
  for (const auto& p : params) {
    out->segment(k, p.value->size()) = Eigen::Map<const Vec>(p.value->data(), p.value->size());
    k += p.value->size();
  }
}

void FlattenGrads(const std::vector<Param>& params, Vec* out) {
  out->resize(static_cast<Eigen::Index>(TotalSize(params)));
  Eigen::Index k = 0;
  for (const auto& p : params) {
    out->segment(k, p.grad->size()) = Eigen::Map<const Vec>(p.grad->data(), p.grad->size());
    k += p.grad->size();
  }
}

void SetValues(const std::vector<Param>& params, const Vec& flat) {
  COPYCAT_CHECK_ARG(static_cast<size_t>(flat.size()) == TotalSize(params), "parameter vector has ",
                    flat.size(), " entries; expected ", TotalSize(params));
  Eigen::Index k = 0;
  for (const auto& p : params) {
    Eigen::Map<Vec>(p.value->data(), p.value->size()) = flat.segment(k, p.value->size());
    k += p.value->size();
  }
}

}  // namespace copycat::nn
