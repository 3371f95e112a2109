// Adam with bias correction (PyTorch's update rule), one instance per parameter group (E, F,
// D each get their own learning rate), and step learning-rate schedules.
#pragma once

#include <cstdint>
#include <vector>

#include "copycat/common/options.h"
#include "copycat/nn/types.h"

namespace copycat::nn {

struct AdamOptions {
  double lr = 2e-4;
  double beta1 = 0.5;
  double beta2 = 0.999;
  double eps = 1e-8;

  template <typename Self, typename V>
  static void Fields(Self& self, V& v) {
    v("lr", self.lr);
    v("beta1", self.beta1);
    v("beta2", self.beta2);
    v("eps", self.eps);
  }
  void Validate() const;
};

class Adam {
 public:
  Adam(std::vector<Param> params, const AdamOptions& options);

  // p -= lr / (1 - b1^t) * m / (sqrt(v) / sqrt(1 - b2^t) + eps). No allocation.
  void Step();
  void set_lr(double lr) { lr_ = lr; }
  double lr() const { return lr_; }
  int64_t steps() const { return t_; }
  const std::vector<Param>& params() const { return params_; }
  // Optimizer state, saved in checkpoints so training can resume exactly.
  std::vector<Param> State(const std::string& prefix);
  void set_steps(int64_t t) { t_ = t; }

 private:
  std::vector<Param> params_;
  AdamOptions options_;
  double lr_;
  int64_t t_ = 0;
  std::vector<Mat> m_, v_;
};

// lr(it) = base * gamma^(number of milestones <= it).
struct StepSchedule {
  std::vector<int64_t> milestones;
  double gamma = 0.1;

  template <typename Self, typename V>
  static void Fields(Self& self, V& v) {
    v("milestones", self.milestones);
    v("gamma", self.gamma);
  }
  void Validate() const;
  double Factor(int64_t iteration) const;
  // Three evenly spaced decays over `iterations` (the paper's "decay by 0.1 three times").
  static StepSchedule ThreeDecays(int64_t iterations);
};

}  // namespace copycat::nn
