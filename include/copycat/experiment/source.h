// Demonstration sources: which expert records the demonstrations and how they become
// training data, as a named config (config/sources/<name>.yaml, section `source`). Every
// result row names its source.
//
//   paper:  the authors' own CS294 experts (experts/<robot>/cs294.ckpt; they score the paper's
//           expert row at frame skip 1, docs/experts.md), the appendix's sizes as training
//           windows, and the authors' data protocol where the text is silent: record >= 50k
//           transitions, split by window at random (seed 0), one scalar mean/std.
//   smooth: this project's own TRPO experts (expert.ckpt), the appendix's sizes recorded as
//           whole episodes, split by trajectory, per-dimension normalisation.
//   others: the factor study's one-change-at-a-time variants of `paper` (docs/results.md).
#pragma once

#include <cstdint>
#include <string>

#include "copycat/data/windows.h"
#include "copycat/il/trainer.h"

namespace copycat::experiment {

struct DemoSourceOptions {
  std::string expert = "cs294";                      // experts/<robot>/<expert>.ckpt
  data::DataSplit split = data::DataSplit::kWindow;  // window: the authors' random window split
  int64_t record_transitions = 50000;                // window split: record at least this many
  data::InputNorm normalization = data::InputNorm::kScalar;

  template <typename Self, typename V>
  static void Fields(Self& self, V& v) {
    v("expert", self.expert);
    v("split", self.split);
    v("record_transitions", self.record_transitions);
    v("normalization", self.normalization);
  }
  void Validate() const;
};

struct DemoSource {
  std::string name;
  DemoSourceOptions options;

  // config/sources/<name>.yaml. Throws InvalidArgument naming the known sources.
  static DemoSource Load(const std::string& name);
  // The expert that records and is the reference (experts/<robot>/<expert>.ckpt).
  std::string ExpertPath(const std::string& robot) const;
  // Transitions to record for `train_size` training transitions/windows: the size itself
  // under the trajectory split; under the window split enough for train_size training
  // windows plus the authors' max(640, 0.2 x train_size) test windows (and one window lost
  // per episode), and at least record_transitions.
  int64_t RecordTransitions(int64_t train_size) const;
  // The training options this source implies (split, window counts, normalisation).
  void Apply(int64_t train_size, il::TrainOptions* train) const;
};

}  // namespace copycat::experiment
