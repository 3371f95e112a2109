#include "copycat/nn/layers.h"

#include <algorithm>
#include <cmath>

#include "copycat/common/check.h"
#include "copycat/nn/gemm.h"
#include "copycat/nn/profile.h"

namespace copycat::nn {

void LayerSpec::Validate() const {
  const std::string what = "layer '" + EnumToString(type) + "'";
  if (type == LayerType::kLinear) {
    COPYCAT_CHECK_ARG(out >= 1, what, ": out is ", out, "; expected >= 1");
  }
  if (type == LayerType::kLeakyReLU) {
    COPYCAT_CHECK_ARG(slope >= 0 && slope < 1, what, ": slope is ", slope, "; expected in [0, 1)");
  }
  if (type == LayerType::kBatchNorm) {
    COPYCAT_CHECK_ARG(momentum > 0 && momentum <= 1, what, ": momentum is ", momentum,
                      "; expected in (0, 1]");
    COPYCAT_CHECK_ARG(eps > 0, what, ": eps is ", eps, "; expected > 0");
  }
  if (type == LayerType::kDropout) {
    COPYCAT_CHECK_ARG(p >= 0 && p < 1, what, ": p is ", p, "; expected in [0, 1)");
    COPYCAT_CHECK_ARG(slice_begin >= 0 && (slice_end < 0 || slice_end > slice_begin), what, ": slice [",
                      slice_begin, ", ", slice_end, ") is empty or negative");
  }
}

void Layer::Jvp(const Mat&, const std::vector<const Mat*>*, size_t*, Mat*) const {
  throw FailedPrecondition(StrCat("layer '", EnumToString(spec_.type),
                                  "' has no forward-mode derivative (not supported in TRPO policies)"));
}

// ---------------------------------------------------------------------------- Linear
Linear::Linear(const LayerSpec& spec, int in_dim, Rng& rng) : Layer(spec, in_dim) {
  w_.resize(spec.out, in_dim);
  const double bound = std::sqrt(6.0 / (in_dim + spec.out));  // Xavier uniform
  for (Eigen::Index i = 0; i < w_.size(); ++i) w_.data()[i] = static_cast<Scalar>(rng.Uniform(-bound, bound));
  dw_.setZero(spec.out, in_dim);
  if (spec.bias) {
    b_.setZero(spec.out, 1);
    db_.setZero(spec.out, 1);
  }
}

// uses_kernel: the product takes the own kernel (the bf16 kernel under kBf16).
const Bf16Weights* Linear::Copies(bool uses_kernel) {
  const bool bf16 = !fp32_products_ && ThreadPrecision() == Precision::kBf16;
  w_bf16_.set_active(bf16);
  if (!bf16 || !uses_kernel) return nullptr;
  if (!w_bf16_.fresh()) w_bf16_.Rebuild(w_);
  return &w_bf16_;
}

const Mat& Linear::Forward(const Mat& x, Mode) {
  const ScopedPrecision precision(fp32_products_ ? Precision::kFp32 : ThreadPrecision());
  x_ = &x;
  MatMul(w_, x, &y_, spec_.bias ? &b_ : nullptr, Copies(UsesOwnKernel(w_.rows(), x.cols(), w_.cols())));
  return y_;
}

const Mat& Linear::Backward(const Mat& dy, bool need_input_grad, bool need_param_grads) {
  const ScopedPrecision precision(fp32_products_ ? Precision::kFp32 : ThreadPrecision());
  if (need_param_grads) {
    MatMulTransB(dy, *x_, &dw_);
    if (spec_.bias) {
      const profile::Scope scope("bias gradient");
      db_.noalias() = dy.rowwise().sum();
    }
  }
  if (need_input_grad)
    MatMulTransA(w_, dy, &dx_, &scratch_, Copies(UsesOwnKernel(dy.cols(), w_.cols(), w_.rows())));
  return dx_;
}

void Linear::Jvp(const Mat& dx, const std::vector<const Mat*>* dparams, size_t* index, Mat* dy) const {
  EnsureShape(*dy, spec_.out, dx.cols());
  dy->noalias() = w_ * dx;
  if (dparams != nullptr) {
    dy->noalias() += *(*dparams)[(*index)++] * *x_;
    if (spec_.bias) dy->colwise() += (*dparams)[(*index)++]->col(0);
  } else {
    *index += spec_.bias ? 2 : 1;
  }
}

void Linear::CollectParams(const std::string& prefix, std::vector<Param>* out) {
  out->push_back({prefix + "weight", &w_, &dw_, &w_bf16_});
  w_bf16_.MarkStale();  // handed out for writing
  if (spec_.bias) out->push_back({prefix + "bias", &b_, &db_});
}

// ---------------------------------------------------------------------------- Activation
namespace {

// out = x > 0 ? d : slope * d, elementwise: the (leaky) ReLU's derivative applied to d.
// Written as m d + (1 - m) slope d with m = [x > 0] in {0, 1}, which is exact and which GCC
// vectorises. Eigen 3.4's select() and a plain ternary both run one scalar at a time and
// branch on the sign, mispredicting on about half the entries (16% of an FCA iteration).
void Gate(const Mat& x, const Mat& d, Scalar slope, Mat* out) {
  const Scalar* __restrict xp = x.data();
  const Scalar* __restrict dp = d.data();
  Scalar* __restrict op = out->data();
  const Eigen::Index n = d.size();
  for (Eigen::Index i = 0; i < n; ++i) {
    const Scalar m = static_cast<Scalar>(xp[i] > Scalar(0));
    op[i] = m * dp[i] + (Scalar(1) - m) * (slope * dp[i]);
  }
}

}  // namespace

const Mat& Activation::Forward(const Mat& x, Mode) {
  const profile::Scope scope("activation forward");
  x_ = &x;
  EnsureShape(y_, x.rows(), x.cols());
  switch (spec_.type) {
    case LayerType::kReLU:
      y_ = x.cwiseMax(Scalar(0));
      break;
    case LayerType::kLeakyReLU:
      y_ = x.cwiseMax(static_cast<Scalar>(spec_.slope) * x);
      break;
    default:
      y_ = x.array().tanh().matrix();
      break;
  }
  return y_;
}

const Mat& Activation::Backward(const Mat& dy, bool need_input_grad, bool) {
  if (!need_input_grad) return dx_;
  const profile::Scope scope("activation backward");
  EnsureShape(dx_, dy.rows(), dy.cols());
  switch (spec_.type) {
    case LayerType::kReLU:
      Gate(*x_, dy, Scalar(0), &dx_);
      break;
    case LayerType::kLeakyReLU:
      Gate(*x_, dy, static_cast<Scalar>(spec_.slope), &dx_);
      break;
    default:
      dx_ = (dy.array() * (Scalar(1) - y_.array().square())).matrix();
      break;
  }
  return dx_;
}

void Activation::Jvp(const Mat& dx, const std::vector<const Mat*>*, size_t*, Mat* dy) const {
  EnsureShape(*dy, dx.rows(), dx.cols());
  switch (spec_.type) {
    case LayerType::kReLU:
      Gate(*x_, dx, Scalar(0), dy);
      break;
    case LayerType::kLeakyReLU:
      Gate(*x_, dx, static_cast<Scalar>(spec_.slope), dy);
      break;
    default:
      *dy = (dx.array() * (Scalar(1) - y_.array().square())).matrix();
      break;
  }
}

// ---------------------------------------------------------------------------- BatchNorm
BatchNorm::BatchNorm(const LayerSpec& spec, int in_dim) : Layer(spec, in_dim) {
  gamma_.setOnes(in_dim, 1);
  beta_.setZero(in_dim, 1);
  dgamma_.setZero(in_dim, 1);
  dbeta_.setZero(in_dim, 1);
  running_mean_.setZero(in_dim, 1);
  running_var_.setOnes(in_dim, 1);
  mean_.setZero(in_dim);
  inv_std_.setOnes(in_dim);
}

// The batch statistics and the normalisation run as plain loops over the features x batch
// matrix, one column (a sample) at a time, each a contiguous run of features that GCC
// vectorises: three passes forward (mean, variance, output), two backward, where Eigen's
// expressions made seven and six (docs/performance.md).
const Mat& BatchNorm::Forward(const Mat& x, Mode mode) {
  const profile::Scope scope("batch norm forward");
  x_ = &x;
  last_mode_ = mode;
  const Eigen::Index n = x.cols(), f = x.rows();
  EnsureShape(y_, f, n);
  EnsureShape(xhat_, f, n);
  const Scalar eps = static_cast<Scalar>(spec_.eps);
  if (scale_.size() != f) scale_.resize(f);
  Scalar* __restrict mean = mean_.data();
  Scalar* __restrict inv_std = inv_std_.data();
  if (mode == Mode::kTrain) {
    COPYCAT_CHECK_ARG(n >= 2, "batch_norm: training needs a batch of at least 2, got ", n);
    Scalar* __restrict var = scale_.data();
    std::fill(mean, mean + f, Scalar(0));
    std::fill(var, var + f, Scalar(0));
    for (Eigen::Index j = 0; j < n; ++j) {
      const Scalar* __restrict xj = x.data() + j * f;
      for (Eigen::Index i = 0; i < f; ++i) mean[i] += xj[i];
    }
    const Scalar inv_n = Scalar(1) / static_cast<Scalar>(n);
    for (Eigen::Index i = 0; i < f; ++i) mean[i] *= inv_n;
    for (Eigen::Index j = 0; j < n; ++j) {
      const Scalar* __restrict xj = x.data() + j * f;
      for (Eigen::Index i = 0; i < f; ++i) {
        const Scalar d = xj[i] - mean[i];
        var[i] += d * d;
      }
    }
    const Scalar m = static_cast<Scalar>(spec_.momentum);
    const Scalar unbiased = m * static_cast<Scalar>(n) / static_cast<Scalar>(n - 1);
    Scalar* __restrict rm = running_mean_.data();
    Scalar* __restrict rv = running_var_.data();
    for (Eigen::Index i = 0; i < f; ++i) {
      const Scalar v = var[i] * inv_n;
      rm[i] = (Scalar(1) - m) * rm[i] + m * mean[i];
      rv[i] = (Scalar(1) - m) * rv[i] + unbiased * v;
      inv_std[i] = Scalar(1) / std::sqrt(v + eps);
    }
  } else {
    for (Eigen::Index i = 0; i < f; ++i) {
      mean[i] = running_mean_(i, 0);
      inv_std[i] = Scalar(1) / std::sqrt(running_var_(i, 0) + eps);
    }
  }
  const auto mean_a = mean_.array(), inv_std_a = inv_std_.array();
  const auto gamma_a = gamma_.col(0).array(), beta_a = beta_.col(0).array();
  for (Eigen::Index j = 0; j < n; ++j) {
    xhat_.col(j).array() = (x.col(j).array() - mean_a) * inv_std_a;
    y_.col(j).array() = xhat_.col(j).array() * gamma_a + beta_a;
  }
  return y_;
}

const Mat& BatchNorm::Backward(const Mat& dy, bool need_input_grad, bool need_param_grads) {
  const profile::Scope scope("batch norm backward");
  const Eigen::Index n = dy.cols(), f = dy.rows();
  // dgamma/dbeta are needed for dx in training mode anyway.
  Scalar* __restrict dbeta = dbeta_.data();
  Scalar* __restrict dgamma = dgamma_.data();
  for (Eigen::Index i = 0; i < f; ++i) dbeta[i] = 0, dgamma[i] = 0;
  for (Eigen::Index j = 0; j < n; ++j) {
    const Scalar* __restrict dj = dy.data() + j * f;
    const Scalar* __restrict hj = xhat_.data() + j * f;
    for (Eigen::Index i = 0; i < f; ++i) {
      dbeta[i] += dj[i];
      dgamma[i] += dj[i] * hj[i];
    }
  }
  if (need_input_grad) {
    EnsureShape(dx_, f, n);
    if (scale_.size() != f) scale_.resize(f);
    const bool train = last_mode_ == Mode::kTrain;
    Scalar* __restrict scale = scale_.data();
    for (Eigen::Index i = 0; i < f; ++i) {
      scale[i] = gamma_(i, 0) * inv_std_[i] / (train ? static_cast<Scalar>(n) : Scalar(1));
    }
    const Scalar nn = static_cast<Scalar>(n);
    for (Eigen::Index j = 0; j < n; ++j) {
      const Scalar* __restrict dj = dy.data() + j * f;
      const Scalar* __restrict hj = xhat_.data() + j * f;
      Scalar* __restrict oj = dx_.data() + j * f;
      if (train) {
        // dx = gamma * inv_std / n * (n dy - sum(dy) - xhat * sum(dy xhat))
        for (Eigen::Index i = 0; i < f; ++i) oj[i] = scale[i] * (nn * dj[i] - dbeta[i] - hj[i] * dgamma[i]);
      } else {
        for (Eigen::Index i = 0; i < f; ++i) oj[i] = scale[i] * dj[i];
      }
    }
  }
  (void)need_param_grads;
  return dx_;
}

void BatchNorm::CollectParams(const std::string& prefix, std::vector<Param>* out) {
  out->push_back({prefix + "weight", &gamma_, &dgamma_});
  out->push_back({prefix + "bias", &beta_, &dbeta_});
}

void BatchNorm::CollectBuffers(const std::string& prefix, std::vector<Param>* out) {
  out->push_back({prefix + "running_mean", &running_mean_, nullptr});
  out->push_back({prefix + "running_var", &running_var_, nullptr});
}

// ---------------------------------------------------------------------------- Dropout
Dropout::Dropout(const LayerSpec& spec, int in_dim, Rng& rng)
    : Layer(spec, in_dim),
      rng_(rng),
      begin_(spec.slice_begin),
      end_(spec.slice_end < 0 ? in_dim : spec.slice_end) {
  COPYCAT_CHECK_ARG(end_ <= in_dim, "dropout: slice end ", end_, " exceeds the input size ", in_dim);
}

const Mat& Dropout::Forward(const Mat& x, Mode mode) {
  x_ = &x;
  y_ = x;  // same shape as x: no allocation once sized
  if (mode == Mode::kEval || spec_.p == 0.0) {
    mask_.resize(0, 0);
    return y_;
  }
  const int rows = end_ - begin_;
  EnsureShape(mask_, rows, x.cols());
  const double keep = 1.0 - spec_.p;
  const Scalar scale = static_cast<Scalar>(1.0 / keep);
  for (Eigen::Index i = 0; i < mask_.size(); ++i) {
    mask_.data()[i] = rng_.Uniform01() < keep ? scale : Scalar(0);
  }
  y_.middleRows(begin_, rows).array() *= mask_.array();
  return y_;
}

const Mat& Dropout::Backward(const Mat& dy, bool need_input_grad, bool) {
  if (!need_input_grad) return dx_;
  dx_ = dy;
  if (mask_.size() > 0) dx_.middleRows(begin_, end_ - begin_).array() *= mask_.array();
  return dx_;
}

// ---------------------------------------------------------------------------- factory
std::unique_ptr<Layer> MakeLayer(const LayerSpec& spec, int in_dim, Rng& rng) {
  spec.Validate();
  switch (spec.type) {
    case LayerType::kLinear:
      return std::make_unique<Linear>(spec, in_dim, rng);
    case LayerType::kReLU:
    case LayerType::kLeakyReLU:
    case LayerType::kTanh:
      return std::make_unique<Activation>(spec, in_dim);
    case LayerType::kBatchNorm:
      return std::make_unique<BatchNorm>(spec, in_dim);
    case LayerType::kDropout:
      return std::make_unique<Dropout>(spec, in_dim, rng);
    case LayerType::kGru:
      return std::make_unique<Gru>(spec, in_dim, rng);
  }
  throw InvalidArgument("unknown layer type");
}

}  // namespace copycat::nn

// ---------------------------------------------------------------------------- Gru
namespace copycat::nn {

Gru::Gru(const LayerSpec& spec, int in_dim, Rng& rng) : Layer(spec, in_dim) {
  COPYCAT_CHECK_ARG(spec.steps >= 1 && in_dim % spec.steps == 0, "gru: input size ", in_dim,
                    " is not divisible into ", spec.steps, " steps");
  COPYCAT_CHECK_ARG(spec.out >= 1, "gru: out (hidden size) is ", spec.out, "; expected >= 1");
  step_dim_ = in_dim / spec.steps;
  const int h = spec.out;
  const double bound = 1.0 / std::sqrt(static_cast<double>(h));
  auto init = [&](Mat& m, int rows, int cols) {
    m.resize(rows, cols);
    for (Eigen::Index i = 0; i < m.size(); ++i) m.data()[i] = static_cast<Scalar>(rng.Uniform(-bound, bound));
  };
  init(wi_, 3 * h, step_dim_);
  init(wh_, 3 * h, h);
  init(bi_, 3 * h, 1);
  init(bh_, 3 * h, 1);
  dwi_.setZero(3 * h, step_dim_);
  dwh_.setZero(3 * h, h);
  dbi_.setZero(3 * h, 1);
  dbh_.setZero(3 * h, 1);
  h_.resize(spec.steps + 1);
  r_.resize(spec.steps);
  z_.resize(spec.steps);
  n_.resize(spec.steps);
  ghn_.resize(spec.steps);
}

const Mat& Gru::Forward(const Mat& x, Mode) {
  x_ = &x;
  const int h = spec_.out;
  const Eigen::Index b = x.cols();
  EnsureShape(h_[0], h, b);
  h_[0].setZero();
  EnsureShape(gi_, 3 * h, b);
  EnsureShape(gh_, 3 * h, b);
  for (int t = 0; t < spec_.steps; ++t) {
    gi_.noalias() = wi_ * x.middleRows(t * step_dim_, step_dim_);
    gi_.colwise() += bi_.col(0);
    if (t == 0) {  // wh h_0 = 0
      gh_.colwise() = bh_.col(0);
    } else {
      MatMul(wh_, h_[t], &gh_);
      gh_.colwise() += bh_.col(0);
    }
    EnsureShape(r_[t], h, b);
    EnsureShape(z_[t], h, b);
    EnsureShape(n_[t], h, b);
    EnsureShape(ghn_[t], h, b);
    EnsureShape(h_[t + 1], h, b);
    r_[t] = (Scalar(1) / (Scalar(1) + (-(gi_.topRows(h) + gh_.topRows(h))).array().exp())).matrix();
    z_[t] =
        (Scalar(1) / (Scalar(1) + (-(gi_.middleRows(h, h) + gh_.middleRows(h, h))).array().exp())).matrix();
    ghn_[t] = gh_.bottomRows(h);
    n_[t] = (gi_.bottomRows(h).array() + r_[t].array() * ghn_[t].array()).tanh().matrix();
    h_[t + 1] = ((Scalar(1) - z_[t].array()) * n_[t].array() + z_[t].array() * h_[t].array()).matrix();
  }
  y_ = h_[spec_.steps];
  return y_;
}

const Mat& Gru::Backward(const Mat& dy, bool need_input_grad, bool need_param_grads) {
  const int h = spec_.out;
  const Eigen::Index b = dy.cols();
  EnsureShape(dh_, h, b);
  EnsureShape(dgi_, 3 * h, b);
  EnsureShape(dgh_, 3 * h, b);
  EnsureShape(tmp_, h, b);
  if (need_input_grad) EnsureShape(dx_, in_dim_, b);
  if (need_param_grads) {
    dwi_.setZero();
    dwh_.setZero();
    dbi_.setZero();
    dbh_.setZero();
  }
  dh_ = dy;
  for (int t = spec_.steps - 1; t >= 0; --t) {
    const auto r = r_[t].array(), z = z_[t].array(), n = n_[t].array();
    // d a_n = dh (1 - z) (1 - n^2); d a_z = dh (h_prev - n) z (1 - z); d a_r = d a_n ghn r (1 - r)
    auto da_n = dgi_.bottomRows(h).array();
    da_n = dh_.array() * (Scalar(1) - z) * (Scalar(1) - n * n);
    dgi_.middleRows(h, h).array() = dh_.array() * (h_[t].array() - n) * z * (Scalar(1) - z);
    dgi_.topRows(h).array() = da_n * ghn_[t].array() * r * (Scalar(1) - r);
    dgh_.topRows(2 * h) = dgi_.topRows(2 * h);
    dgh_.bottomRows(h).array() = da_n * r;
    if (need_param_grads) {
      dwi_.noalias() += dgi_ * x_->middleRows(t * step_dim_, step_dim_).transpose();
      dbi_.noalias() += dgi_.rowwise().sum();
      if (t > 0) {  // dgh h_0' = 0
        MatMulTransB(dgh_, h_[t], &dwh_step_);
        dwh_ += dwh_step_;
      }
      dbh_.noalias() += dgh_.rowwise().sum();
    }
    if (need_input_grad) dx_.middleRows(t * step_dim_, step_dim_).noalias() = wi_.transpose() * dgi_;
    if (t == 0) break;  // the gradient of the zero initial state is not needed
    MatMulTransA(wh_, dgh_, &prod_, &scratch_);
    tmp_ = (dh_.array() * z).matrix() + prod_;
    dh_ = tmp_;
  }
  return dx_;
}

void Gru::CollectParams(const std::string& prefix, std::vector<Param>* out) {
  out->push_back({prefix + "weight_ih", &wi_, &dwi_});
  out->push_back({prefix + "weight_hh", &wh_, &dwh_});
  out->push_back({prefix + "bias_ih", &bi_, &dbi_});
  out->push_back({prefix + "bias_hh", &bh_, &dbh_});
}

}  // namespace copycat::nn
