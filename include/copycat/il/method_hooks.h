// What a method adds to the one training loop of il::Train, owned by the method's own file:
// keyframe's per-sample weights (il/keyframe.h), CCIL's intervention after training
// (il/ccil.h), registered with the method (il/methods.h). il::Train asks MethodHooksFor(options)
// once per run; a method without an extra phase gets these defaults, which add nothing. The
// learning-rate schedule and the warm-start rule are not hooks: they live in il::Train alone
// (il/trainer.h, "Warm starts").
#pragma once

#include <cstdint>
#include <vector>

#include "copycat/data/demonstrations.h"
#include "copycat/data/windows.h"
#include "copycat/nn/types.h"

namespace copycat::il {

class Policy;
struct TrainResult;

class MethodHooks {
 public:
  virtual ~MethodHooks() = default;
  // Before anything is trained: refuse, saying why, what the method cannot run on.
  virtual void Check(const data::DemoSet& /*demos*/) {}
  // Once the run's training windows are known.
  virtual void Prepare(const data::DemoSet& /*demos*/, const data::Windows& /*train*/) {}
  // The per-sample loss weights (1 x batch) of a batch of the training windows `picked`
  // (their indices, in batch order); false: every sample weighs the same.
  virtual bool BatchWeights(const std::vector<int64_t>& /*picked*/, nn::Mat* /*weights*/) { return false; }
  // After the final checkpoint is written (result->kept ends with it); `policy` is the trained
  // model in memory, which the caller keeps (a warm start).
  virtual void Finish(const data::DemoSet& /*demos*/, Policy& /*policy*/, TrainResult* /*result*/) {}
};

}  // namespace copycat::il
