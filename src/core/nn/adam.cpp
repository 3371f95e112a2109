#include "copycat/nn/adam.h"

#include <algorithm>
#include <cmath>

#include "copycat/common/check.h"
#include "copycat/nn/gemm.h"
#include "copycat/nn/profile.h"

namespace copycat::nn {

void AdamOptions::Validate() const {
  COPYCAT_CHECK_ARG(lr > 0, "adam.lr is ", lr, "; expected > 0");
  COPYCAT_CHECK_ARG(beta1 >= 0 && beta1 < 1, "adam.beta1 is ", beta1, "; expected in [0, 1)");
  COPYCAT_CHECK_ARG(beta2 >= 0 && beta2 < 1, "adam.beta2 is ", beta2, "; expected in [0, 1)");
  COPYCAT_CHECK_ARG(eps > 0, "adam.eps is ", eps, "; expected > 0");
}

Adam::Adam(std::vector<Param> params, const AdamOptions& options)
    : params_(std::move(params)), options_(options), lr_(options.lr) {
  options_.Validate();
  for (const auto& p : params_) {
    m_.push_back(Mat::Zero(p.value->rows(), p.value->cols()));
    v_.push_back(Mat::Zero(p.value->rows(), p.value->cols()));
  }
}

namespace {
struct Update {
  Scalar step, inv_sqrt_bc2, b1, b2, eps, one_minus_b1, one_minus_b2;
  // One fused pass over value, gradient and both moments, entries [begin, end).
  void operator()(Scalar* __restrict p, const Scalar* __restrict g, Scalar* __restrict m,
                  Scalar* __restrict v, Eigen::Index begin, Eigen::Index end) const {
    for (Eigen::Index k = begin; k < end; ++k) {
      const Scalar gk = g[k];
      const Scalar mk = b1 * m[k] + one_minus_b1 * gk;
      const Scalar vk = b2 * v[k] + one_minus_b2 * gk * gk;
      m[k] = mk;
      v[k] = vk;
      p[k] -= step * mk / (std::sqrt(vk) * inv_sqrt_bc2 + eps);
    }
  }
};
}  // namespace

void Adam::Step() {
  const bool copies = std::any_of(params_.begin(), params_.end(),
                                  [](const Param& p) { return p.bf16 != nullptr && p.bf16->active(); });
  const profile::Scope scope(copies ? "adam, with the bf16 weight copies" : "adam");
  ++t_;
  const double b1 = options_.beta1, b2 = options_.beta2;
  Update update;
  update.step = static_cast<Scalar>(lr_ / (1.0 - std::pow(b1, static_cast<double>(t_))));
  update.inv_sqrt_bc2 = static_cast<Scalar>(1.0 / std::sqrt(1.0 - std::pow(b2, static_cast<double>(t_))));
  update.b1 = static_cast<Scalar>(b1), update.b2 = static_cast<Scalar>(b2);
  update.eps = static_cast<Scalar>(options_.eps);
  update.one_minus_b1 = Scalar(1) - update.b1, update.one_minus_b2 = Scalar(1) - update.b2;
  for (size_t i = 0; i < params_.size(); ++i) {
    Mat& value = *params_[i].value;
    Scalar* p = value.data();
    const Scalar* g = params_[i].grad->data();
    Scalar* m = m_[i].data();
    Scalar* v = v_[i].data();
    Bf16Weights* bf16 = params_[i].bf16;
    if (bf16 == nullptr || !bf16->active()) {
      update(p, g, m, v, 0, value.size());
      if (bf16 != nullptr) bf16->MarkStale();
      continue;
    }
    // A weight whose products run in bf16: its copies rewritten a block of columns at a time,
    // right after the block's update, while it is in L1.
    const Eigen::Index rows = value.rows(), cols = value.cols();
    for (Eigen::Index j0 = 0; j0 < cols; j0 += Bf16Weights::kRefreshColumns) {
      const Eigen::Index j1 = std::min(cols, j0 + Bf16Weights::kRefreshColumns);
      update(p, g, m, v, j0 * rows, j1 * rows);
      bf16->Refresh(value, j0, j1);
    }
    bf16->MarkFresh();
  }
}

std::vector<Param> Adam::State(const std::string& prefix) {
  std::vector<Param> out;
  for (size_t i = 0; i < params_.size(); ++i) {
    out.push_back({prefix + params_[i].name + ".adam_m", &m_[i], nullptr});
    out.push_back({prefix + params_[i].name + ".adam_v", &v_[i], nullptr});
  }
  return out;
}

void StepSchedule::Validate() const {
  COPYCAT_CHECK_ARG(gamma > 0, "schedule.gamma is ", gamma, "; expected > 0");
  for (size_t i = 1; i < milestones.size(); ++i) {
    COPYCAT_CHECK_ARG(milestones[i] > milestones[i - 1], "schedule.milestones must increase; got ",
                      milestones[i - 1], " then ", milestones[i]);
  }
}

double StepSchedule::Factor(int64_t iteration) const {
  double f = 1.0;
  for (int64_t m : milestones) {
    if (iteration >= m) f *= gamma;
  }
  return f;
}

StepSchedule StepSchedule::ThreeDecays(int64_t iterations) {
  StepSchedule s;
  // Under 3 iterations there is no room for three distinct decay points: no decay in the run.
  s.milestones = iterations < 3 ? std::vector<int64_t>{std::max<int64_t>(iterations, 1)}
                                : std::vector<int64_t>{iterations / 3, 2 * iterations / 3, iterations};
  return s;
}

}  // namespace copycat::nn
