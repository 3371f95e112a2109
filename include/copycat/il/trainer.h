// Offline training of any method of the FCA family from demonstrations: windows, split by
// trajectory or by window, per-dimension or scalar normalisation, minibatch iterations with
// step learning-rate decays (per stage for the two-stage bottleneck recipe), test loss, and
// the checkpoints the paper averages (from `keep_from` on).
#pragma once

#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "copycat/data/demonstrations.h"
#include "copycat/data/windows.h"
#include "copycat/il/ccil.h"
#include "copycat/il/keyframe.h"
#include "copycat/il/method_hooks.h"
#include "copycat/nn/gemm.h"
#include "copycat/il/methods.h"
#include "copycat/il/policy.h"

namespace copycat::il {

// The most iterations a training run takes (about two weeks at 1000 it/s): larger counts are
// refused, so that nothing scaled by them (report intervals, kept checkpoints) can overflow.
constexpr int64_t kMaxIterations = 1000000000;

struct TrainOptions {
  std::string method = "fca";
  FcaOptions model;
  int history = 2;
  int64_t iterations = 300000;
  int batch = 64;
  // Every batch is drawn with replacement from the training windows. false: a batch larger
  // than the training set is refused (record more demonstrations); true: it is drawn all the
  // same (PALR's batch of 1024 on the paper's 1k training windows of HalfCheetah and Reacher).
  bool allow_batch_over_data = false;
  std::vector<int64_t> lr_milestones;  // empty: three decays, at 1/3, 2/3 and the end
  double lr_gamma = 0.1;
  double test_fraction = 0.2;
  // trajectory: split whole episodes (test_fraction of them held out). window: the authors'
  // code, one permutation of all windows seeded with split_seed (the same data for every
  // training seed): train_windows for training (0: all but the test windows), then
  // test_windows for testing (0: max(640, test_fraction x the training windows)).
  data::DataSplit split = data::DataSplit::kTrajectory;
  int64_t train_windows = 0;
  int64_t test_windows = 0;
  uint64_t split_seed = 0;
  data::InputNorm normalization = data::InputNorm::kPerDimension;
  int64_t report_every = 5000;  // test loss and progress
  int64_t keep_from = 280000;   // save a checkpoint every report_every from here on
  uint64_t seed = 0;
  // The training products' arithmetic (nn/gemm.h): fp32, the reproduction's, or bf16 (mixed
  // precision: bf16 operands, fp32 sums; the weights, Adam, the losses and the encoder's
  // observation layer stay fp32). bf16 needs AVX512_BF16: elsewhere the run is refused, or
  // with allow_precision_fallback it trains in fp32 and says so (TrainResult::precision).
  // Evaluation is fp32 either way. docs/performance.md has the study of what bf16 changes.
  nn::Precision precision = nn::Precision::kFp32;
  bool allow_precision_fallback = false;
  KeyframeOptions keyframe;  // method keyframe: the sample weights
  CcilOptions ccil;          // method ccil: the intervention after training (il/ccil.h)

  template <typename Self, typename V>
  static void Fields(Self& self, V& v) {
    v("method", self.method);
    v("model", self.model);
    v("history", self.history);
    v("iterations", self.iterations);
    v("batch", self.batch);
    v("allow_batch_over_data", self.allow_batch_over_data);
    v("lr_milestones", self.lr_milestones);
    v("lr_gamma", self.lr_gamma);
    v("test_fraction", self.test_fraction);
    v("split", self.split);
    v("train_windows", self.train_windows);
    v("test_windows", self.test_windows);
    v("split_seed", self.split_seed);
    v("normalization", self.normalization);
    v("report_every", self.report_every);
    v("keep_from", self.keep_from);
    v("seed", self.seed);
    v("precision", self.precision);
    v("allow_precision_fallback", self.allow_precision_fallback);
    v("keyframe", self.keyframe);
    v("ccil", self.ccil);
  }
  void Validate() const;
  // InvalidArgument("<what>: only N training windows for a batch of B ...") unless the batch
  // fits in `training_windows` or allow_batch_over_data is set.
  void CheckBatchFits(int64_t training_windows, const std::string& what) const;
};

struct TrainProgress {
  int64_t iteration = 0;
  FcaLosses train;       // of the last iteration
  double test_bc = 0;    // squared error of a_t on the held-out trajectories (eval mode)
  double elapsed_s = 0;  // seconds of training so far, the earlier runs of a resumed one included
};

struct TrainResult {
  std::vector<std::string> kept;     // checkpoint paths, in iteration order (the final one last)
  std::vector<std::string> removed;  // stale numbered checkpoints of an earlier run, deleted at the start
  std::string run_id;
  double final_test_bc = 0;
  int train_windows = 0, test_windows = 0;
  double iterations_per_s = 0;  // of this call's iterations
  nn::Precision precision = nn::Precision::kFp32;  // what the products ran in (after any fallback)
  int64_t first_iteration = 1;  // where this call started (a resumed run: after its state)
  // Wall seconds of the whole training, the earlier runs of a resumed one included, and of
  // those the seconds before this call (NaN for a state written before they were kept).
  double seconds = 0, resumed_seconds = 0;
  // ccil: its training ends with the intervention by policy execution (il/ccil.h) on the
  // final checkpoint, whose mask every kept checkpoint then acts with; env_episodes is its
  // environment-episode budget, used exactly.
  int64_t env_episodes = 0;
  CcilResult ccil;
};

// The phases of one training run: consecutive iteration ranges [first, last], each with its own
// learning-rate schedule, read at schedule iteration it - 1 - origin, and what the model does at
// its first iteration (`enter`). One phase for most runs; two for the two-stage bottleneck
// recipe (stage 2 enters with FcaModel::BeginStage2).
struct TrainPhase {
  int64_t first = 1, last = 0, origin = 0;
  nn::StepSchedule schedule;
  std::function<void(FcaModel&)> enter;
};

// Warm starts: what each way into il::Train starts with, in this one place.
//   a fresh run      a new model; its optimisers fresh; the schedule from its start (factor 1).
//   a warm start     (DAgger's rounds, in-process and through dagger_node's ~run_round) the
//                    weights and normaliser of the policy given; fresh optimiser moments and
//                    steps (ResetOptimizer: a round is a new training on other data, the
//                    aggregate, and round 1, which starts from round 0's saved checkpoint, has
//                    always had fresh ones); its own schedule from its start.
//   a resumed run    (--resume, a grid cell's or DAgger round 0's state) everything restored:
//                    weights, moments, steps, both random streams; the factor of the iteration
//                    it continues at. Bit-identical to a run that never stopped.
//   stage 2 of FCA   (two-stage methods, at stage1_end + 1) fresh moments for E, F and B
//                    (BeginStage2), D's carried (the adversary goes on with the same task); its
//                    own three decays from factor 1, or, with explicit lr_milestones, the run's.
//   CCIL's intervention (MethodHooks::Finish) trains nothing: masks and returns only.
// Every phase and every run sets its factor at its first iteration, whatever the model's state.
std::vector<TrainPhase> TrainPhases(const TrainOptions& options, const FcaModel& model, bool staged,
                                    bool warm_start);

// "test loss 0.0123", or "no test loss" when the test split was empty (final_test_bc is NaN).
std::string TestLossText(const TrainResult& result);

// The training and test windows of `demos` under the options' split (see TrainOptions).
void MakeTrainTestWindows(const data::DemoSet& demos, const TrainOptions& options, data::Windows* train,
                          data::Windows* test);

// Trains and writes `out` (the final policy) plus `<out minus .ckpt>.<iteration>.ckpt` for
// iterations >= keep_from at every report, each with the run's id. Before the first iteration
// it checks that `out` can be written (InvalidArgument naming the reason) and removes the
// numbered checkpoints an earlier run left beside `out` (listed in TrainResult::removed). `progress`
// (optional) is called at each report. With `warm_start`, that policy (its weights and
// normaliser, with a fresh optimiser: see "Warm starts" above) is trained further instead of a
// fresh one (DAgger's rounds); it must fit the demonstrations and the method.
//
// At every report it also writes the training state `<out minus .ckpt>.state.ckpt` (the
// policy, every optimiser's moments and steps, both random streams, the kept list) and
// appends a line to the curve `<out minus .ckpt>.curve.csv` (iteration, the train loss
// terms, test loss, learning-rate factor, it/s since the last report, elapsed s). With
// `resume`, the run continues from that state, bit-identically to one that never stopped;
// it must have the same options and demonstrations (InvalidArgument otherwise).
// Method ccil then runs its intervention in the demonstrations' environment (see TrainResult).
TrainResult Train(const data::DemoSet& demos, const TrainOptions& options, const std::string& out,
                  const std::function<void(const TrainProgress&)>& progress = nullptr,
                  Policy* warm_start = nullptr, bool resume = false);

// Train, or the continuation of the training whose state file `out` has (a run that died
// after a report) when that state fits these demonstrations and options. A state that is
// there but does not fit (other options or demonstrations, corrupt) is not used: the run
// starts over and `not_resumed` (optional) gets the reason. What a grid cell and DAgger's
// round 0 run, so that an interrupted one loses at most the iterations since its last report.
TrainResult TrainOrResume(const data::DemoSet& demos, const TrainOptions& options, const std::string& out,
                          std::string* not_resumed = nullptr);
std::string TrainStatePath(const std::string& out);
std::string TrainCurvePath(const std::string& out);
// `out` without its ".ckpt" (the stem of the numbered checkpoints, state and curve).
std::string CheckpointStem(const std::string& out);

// The trainer's kept checkpoints beside `out`: `<out minus .ckpt>.<iteration>.ckpt`, in
// iteration order (`out` itself not included), whichever run wrote them.
std::vector<std::string> NumberedCheckpoints(const std::string& out);
// The run id a training run writes into every checkpoint it keeps ("" for a checkpoint
// without one, from an older build).
std::string CheckpointRunId(const std::string& path);

// The options of `method` from `config`; with no config, config/methods/<method>.yaml with the
// robot's adversary settings (paper Table 6, config/methods/robots/<robot>.yaml). If
// iterations > 0, that budget (keep_from and report_every scale with it).
TrainOptions ResolveTrainOptions(const std::string& method, const std::string& config,
                                 const std::string& robot, int64_t iterations);

}  // namespace copycat::il
