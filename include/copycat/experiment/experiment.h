// The experiment runner: a grid robot x method x seed of offline imitation runs (train,
// evaluate with checkpoint averaging, action predictability, adversary probe), run on a
// few worker threads, resumable cell by cell, with the results as CSV/JSON and the paper's
// tables in markdown. Demonstrations come from a caller-supplied source (the CLI records and
// reads them as bags through the ROS glue), so this layer stays ROS-free.
//
// On disk, under the output directory:
//   <robot>/expert.json                     the expert's averaged return and predictability
//   <robot>/<method>/seed<k>/policy*.ckpt   the kept checkpoints of the run
//   <robot>/<method>/seed<k>/result.json    written last: a cell with it is finished
//   <robot>/<method>/seed<k>/claim.lock     while a process runs the cell (experiment/claim.h)
//   <robot>/<method>/seed<k>/failed.txt     the last failure's error, until the cell finishes
//   <robot>/prepare.lock                    while a process records the demonstrations / expert
//   results.csv, results.json, results.md   rebuilt from every finished cell
//
// Processes may share the output directory (shards, Slurm array tasks, a local run beside
// them): the claims keep any cell, and any robot's preparation, to one process at a time.
#pragma once

#include <cmath>
#include <cstdint>
#include <functional>
#include <map>
#include <string>
#include <vector>

#include "copycat/common/options.h"
#include "copycat/data/demonstrations.h"
#include "copycat/nn/gemm.h"

namespace copycat::experiment {

// What a dagger_<queries> cell's round 0 trains on (docs/methods.md, DAgger):
//   windows:  exactly the source's offline cell of its learner: the same recording, split,
//             training windows, normalisation and seed, so round 0 is that cell's training;
//             the later rounds aggregate onto its training windows (il::InitialAggregate).
//   episodes: the first whole episodes of the recording that hold the training size, split
//             and aggregated as whole episodes (the rows measured before 2026-12-20). The two
//             differ only under a window-split source (`paper`); under `smooth` they coincide.
enum class DaggerStart { kWindows, kEpisodes };

}  // namespace copycat::experiment

namespace copycat {
template <>
struct EnumNames<experiment::DaggerStart> {
  static constexpr std::pair<experiment::DaggerStart, const char*> kValues[] = {
      {experiment::DaggerStart::kWindows, "windows"}, {experiment::DaggerStart::kEpisodes, "episodes"}};
};
}  // namespace copycat

namespace copycat::experiment {

struct ExperimentOptions {
  std::string source = "paper";  // demonstration source, config/sources/<source>.yaml (experiment/source.h)
  std::vector<std::string> robots = {"hopper", "walker2d", "half_cheetah", "reacher"};
  std::vector<std::string> methods = {  // the eight offline rows of the paper's Table 1
      "bc_so", "bc_oh", "bc_oh_rnn", "dropout_bc", "fca", "fca_no_adversary", "fca_no_tca", "fca_no_ib"};
  std::vector<int64_t> seeds = {0, 1, 2, 3, 4};
  int64_t iterations = 0;            // per run; 0: each method config's own (the paper: 300000)
  std::vector<int64_t> transitions;  // training size per robot, in `robots` order; empty: DESIGN §5 sizes
  uint64_t demo_seed = 0;            // the demonstrations of every cell
  int episodes = 10;                 // evaluation episodes per kept checkpoint
  int expert_episodes = 50;          // evaluation episodes of the expert
  uint64_t eval_seed = 1000;         // episode seeds of every evaluation (expert included)
  int jobs = 2;                      // cells run at once (one thread each)
  bool probe = true;                 // adversary probe (needs >= 2 demonstration episodes)
  int probe_epochs = 100;
  int predictability_epochs = 300;
  // Independent measurements of the expert's equal-sample predictability (measurement k >= 1
  // on its own evaluation episodes, seeded MixSeed(eval_seed, k)). With 2 or more, claim 1's
  // interval resamples them as it resamples BC-OH's seeds; 1 treats the expert's value as exact.
  int expert_repeats = 1;
  std::string dagger_config;   // for dagger_<queries> cells ("": config/online/dagger.yaml)
  DaggerStart dagger_start = DaggerStart::kWindows;  // their round 0's data
  double claim_timeout = 900;  // s without a heartbeat after which another host's claim is stale
  // Every cell's train.precision (il/trainer.h): fp32 for the reproduction; bf16 only where
  // the CPU has AVX512_BF16 (refused before anything runs otherwise). docs/performance.md
  // holds the study that says which grids may use it.
  nn::Precision precision = nn::Precision::kFp32;

  template <typename Self, typename V>
  static void Fields(Self& self, V& v) {
    v("source", self.source);
    v("robots", self.robots);
    v("methods", self.methods);
    v("seeds", self.seeds);
    v("iterations", self.iterations);
    v("transitions", self.transitions);
    v("demo_seed", self.demo_seed);
    v("episodes", self.episodes);
    v("expert_episodes", self.expert_episodes);
    v("eval_seed", self.eval_seed);
    v("jobs", self.jobs);
    v("probe", self.probe);
    v("probe_epochs", self.probe_epochs);
    v("predictability_epochs", self.predictability_epochs);
    v("expert_repeats", self.expert_repeats);
    v("dagger_config", self.dagger_config);
    v("dagger_start", self.dagger_start);
    v("claim_timeout", self.claim_timeout);
    v("precision", self.precision);
  }
  void Validate() const;
  int64_t TransitionsFor(const std::string& robot) const;
};

// return / expert return (the paper's normalized reward). For a robot whose returns are
// costs (Reacher: both negative) the ratio is inverted, expert / return, so that 1 is the
// expert and a worse policy scores lower, as it does everywhere else.
double NormalizedReturn(double policy_return, double expert_return);

// The expert-vs-policies table `copycat pipeline` and trainer_node print: the expert's
// return over `episodes` paper-protocol episodes (seeds MixSeed(eval_seed, e)), then per
// trained policy the checkpoint-averaged return, normalized return and action
// predictability (today's form and the equal-sample one; probe seeded with
// predictability_seed), plus any extra columns. ClaimsMarkdown states the paper's two claims
// on these rows.
class ExpertComparison {
 public:
  ExpertComparison(const std::string& expert_path, int episodes, uint64_t eval_seed,
                   uint64_t predictability_seed, std::vector<std::string> extra_columns = {});
  // `kept`: the trainer's kept checkpoints (il::TrainResult::kept), averaged as the paper.
  void AddPolicy(const std::string& name, const std::vector<std::string>& kept,
                 const std::vector<std::string>& extra = {});
  std::string ToMarkdown() const;
  // "BC-OH more predictable than the expert", "<fca> above BC-OH" and "<fca> less predictable
  // than BC-OH" (the paper's Table 5) on the rows named `bc_oh` and `fca` (a claim whose rows
  // are missing is left out).
  std::string ClaimsMarkdown(const std::string& bc_oh = "bc_oh", const std::string& fca = "fca") const;

 private:
  struct Numbers {
    double normalized_return, predictability_equal;
  };
  int episodes_;
  uint64_t eval_seed_, predictability_seed_;
  double expert_mean_ = 0, expert_predictability_equal_ = 0;
  size_t extra_ = 0;
  std::vector<std::vector<std::string>> rows_;
  std::vector<std::string> header_;
  std::map<std::string, Numbers> numbers_;
};

// The demonstration sizes of DESIGN §5 (the paper's appendix).
int64_t DefaultTransitions(const std::string& robot);

struct ExpertReference {
  std::string robot;
  double return_mean = 0, return_std = 0;  // over the evaluation episodes
  double action_predictability_mse = 0;
  double action_predictability_equal_mse = 0;  // equal-sample form (eval::EqualSamplePredictability);
                                               // with repeats, their mean
  std::string source;                          // the demonstration source whose expert this is
  std::string expert;                          // its checkpoint (experts/<robot>/<name>.ckpt)
  // The equal-sample measurements, the first on the reference's own evaluation episodes
  // (ExperimentOptions::expert_repeats); empty in a reference made with one.
  std::vector<double> action_predictability_equal_repeats;

  template <typename Self, typename V>
  static void Fields(Self& self, V& v) {
    v("robot", self.robot);
    v("return_mean", self.return_mean);
    v("return_std", self.return_std);
    v("action_predictability_mse", self.action_predictability_mse);
    v("action_predictability_equal_mse", self.action_predictability_equal_mse);
    v("source", self.source);
    v("expert", self.expert);
    v("action_predictability_equal_repeats", self.action_predictability_equal_repeats);
  }
};

// One finished cell. NaN marks a metric that does not apply (e.g. no held-out episode).
struct CellResult {
  std::string robot, method;
  int64_t seed = 0;
  double return_mean = 0;  // averaged over the kept checkpoints (the paper's final reward)
  double return_std_checkpoints = 0;
  double normalized_return = 0;                     // NormalizedReturn(return_mean, expert return)
  double action_predictability_mse = 0;             // of the final policy's evaluation episodes
  double test_bc = 0;                               // test MSE of a_t (held-out trajectories)
  double probe_prev_from_embedding_and_action = 0;  // paper Table 3
  double probe_prev_from_action = 0;
  int64_t iterations = 0;
  int64_t checkpoints = 0;
  int64_t demo_transitions = 0;
  double train_iterations_per_s = 0;
  double train_seconds = 0;
  double cell_seconds = 0;
  std::string source;                          // the demonstration source (experiment/source.h)
  double action_predictability_equal_mse = 0;  // equal-sample form, over the averaged checkpoints' episodes
  int64_t predictability_episodes = 0;         // episodes behind it (padded with more if short)
  int64_t env_episodes = 0;                    // environment episodes the method used in training (ccil)
  // The GEMM kernel of the process that finished the cell (nn/gemm.h): the same seed gives the
  // same bits only on the same kernel. Empty in records from before it was kept.
  std::string gemm_kernel;
  // The precision the cell trained in ("fp32" or "bf16"); empty in records from before it was
  // kept (they trained in fp32).
  std::string precision;
  // dagger_<queries> cells: their round 0's data ("windows" or "episodes", DaggerStart); empty
  // for the other methods. A DAgger record from before it was kept reads as "episodes".
  std::string dagger_start;
  // dagger_<queries> cells: how the rounds after round 0 set their learning rate. "per_round":
  // each round runs its own schedule from its start with fresh optimiser moments;
  // "carried": a record from before that fix, whose rounds 2.. ran at the previous round's
  // final factor until their first milestone. Empty for the other methods.
  std::string dagger_schedule;

  template <typename Self, typename V>
  static void Fields(Self& self, V& v) {
    v("robot", self.robot);
    v("method", self.method);
    v("seed", self.seed);
    v("return", self.return_mean);
    v("normalized_return", self.normalized_return);
    v("action_predictability_mse", self.action_predictability_mse);
    v("return_std_checkpoints", self.return_std_checkpoints);
    v("test_bc", self.test_bc);
    v("probe_prev_from_embedding_and_action", self.probe_prev_from_embedding_and_action);
    v("probe_prev_from_action", self.probe_prev_from_action);
    v("iterations", self.iterations);
    v("checkpoints", self.checkpoints);
    v("demo_transitions", self.demo_transitions);
    v("train_iterations_per_s", self.train_iterations_per_s);
    v("train_seconds", self.train_seconds);
    v("cell_seconds", self.cell_seconds);
    v("source", self.source);
    v("action_predictability_equal_mse", self.action_predictability_equal_mse);
    v("predictability_episodes", self.predictability_episodes);
    v("env_episodes", self.env_episodes);
    v("gemm_kernel", self.gemm_kernel);
    v("precision", self.precision);
    v("dagger_start", self.dagger_start);
    v("dagger_schedule", self.dagger_schedule);
  }
};

struct ExperimentHooks {
  // The demonstrations of `robot`: `expert` rolled out under the paper protocol (episode
  // seeds from `seed`) for at least `transitions` steps.
  std::function<data::DemoSet(const std::string& robot, const std::string& expert, int64_t transitions,
                              uint64_t seed)>
      demos;
  // Whether those demonstrations are already recorded (optional; without it, every process
  // takes the robot's preparation claim before calling `demos`).
  std::function<bool(const std::string& robot, const std::string& expert, int64_t transitions, uint64_t seed)>
      demos_ready;
  // Progress lines (optional); called from worker threads under a lock.
  std::function<void(const std::string& line)> log;
};

struct ExperimentSummary {
  std::vector<ExpertReference> experts;
  std::vector<CellResult> cells;         // finished cells: the grid's in grid order, then others
  int ran = 0, skipped = 0, failed = 0;  // cells run now / found finished / failed (logged)
  int busy = 0;                          // cells left alone: another live process holds them
};

// One cell of the grid. Its index is its place in the canonical order (robots, then methods,
// then seeds, each in the options' order): the same on every machine for the same options.
struct GridCell {
  int64_t index = 0;
  std::string robot, method;
  int64_t seed = 0;
  std::string dir;  // <out>/<robot>/<method>/seed<k>
};
std::vector<GridCell> GridCells(const ExperimentOptions& options, const std::string& out_dir);
// The training iterations the cell runs (a DAgger cell: its offline round and every later
// round), for time estimates.
int64_t CellIterations(const ExperimentOptions& options, const GridCell& cell);

// Which cells of the grid a process runs.
struct CellSelection {
  int64_t shard = 0, shards = 1;  // the cells whose index is shard mod shards
  int64_t cell = -1;              // >= 0: exactly this cell
  bool prepare_only = false;      // record the demonstrations and evaluate the experts, run no cell
  std::string label;              // written into the claims (e.g. "slurm job 12_3")
  bool Selects(int64_t index) const { return cell >= 0 ? index == cell : index % shards == shard; }
  void Validate(size_t grid_size) const;  // throws naming the accepted range
};
// "K/N" with 0 <= K < N, as --shard takes it.
CellSelection ParseShard(const std::string& text);

// Runs the selected cells that are not finished (every cell by default) and rebuilds the
// results from every finished cell of the grid.
ExperimentSummary RunExperiment(const ExperimentOptions& options, const std::string& out_dir,
                                const ExperimentHooks& hooks, const CellSelection& selection = {});

// Where each cell stands, read from the output directory alone (any mix of machines).
enum class CellState { kFinished, kRunning, kFailed, kLeft };
struct CellStatus {
  GridCell cell;
  CellState state = CellState::kLeft;
  std::string detail;  // running: the claim's holder; failed: the last error line; left: a stale claim
  CellResult result;   // finished: its record
};
std::vector<CellStatus> GridStatus(const ExperimentOptions& options, const std::string& out_dir);
const char* CellStateName(CellState state);
// `--list`: one line per cell, "index robot method seed state [detail]".
std::string GridListText(const std::vector<CellStatus>& status);
// The seconds a cell of (robot, method) should take, from the finished cells' times: the mean
// of the pair's own finished cells; without any, the method's mean on the other robots times
// the robot's factor (the geometric mean, over the methods finished both on it and elsewhere,
// of its time over theirs; 1 without such a method); for a method with no finished cell, the
// mean of all. 0 when no cell has finished.
double EstimatedCellSeconds(const std::vector<CellStatus>& status, const std::string& robot,
                            const std::string& method);
// `--status`: the counts, the finished cells per method and robot, the running and failed
// cells, and an ETA (EstimatedCellSeconds of every unfinished cell) at the number of cells
// running now, naming the methods with no finished cell, whose cells it can only guess.
std::string GridStatusText(const std::vector<CellStatus>& status);

// Reads every finished cell (and expert reference) under `out` without running anything, and
// rewrites results.csv/json/md from them: the grid's own cells in grid order, then any that
// other grids wrote into the same directory (Table 1's DAgger rows beside its offline ones).
ExperimentSummary CollectExperiment(const ExperimentOptions& options, const std::string& out_dir);

// One flat JSON object per record (NaN as null), and back.
std::string ToJson(const CellResult& r);
std::string ToJson(const ExpertReference& r);
CellResult CellFromJson(const std::string& text, const std::string& what);
ExpertReference ExpertFromJson(const std::string& text, const std::string& what);
// Whether <out>/<robot>/expert.json exists with the options' expert_repeats measurements
// (otherwise the robot still needs its preparation).
bool ExpertReferenceComplete(const ExperimentOptions& o, const std::string& out, const std::string& robot);

// results.csv: one row per cell with the expert's numbers alongside.
std::string ResultsCsv(const ExperimentSummary& s);
// The paper's tables from the cells: Table 1 (return, mean ± std over seeds), normalized
// return, action predictability (Tables 2/4), adversary probe (Table 3), test loss (Tables
// 5/7), and the claims check (BC-OH more predictable than the expert; FCA above BC-OH).
std::string ResultsMarkdown(const ExperimentSummary& s);

// A 95% percentile-bootstrap interval of mean(a) - mean(b): each side resampled with
// replacement (seeded), `resamples` times. NaN estimate if a side is empty.
struct Interval {
  double estimate = std::nan(""), low = std::nan(""), high = std::nan("");
};
Interval BootstrapMeanDifference(const std::vector<double>& a, const std::vector<double>& b, uint64_t seed,
                                 int resamples = 10000);

// The paper's claims per robot, each a difference that is positive when the claim holds:
// "bc_oh more predictable than the expert" (expert minus bc_oh, equal-sample predictability),
// "<m> above bc_oh" (normalized return) for every method that is not a BC baseline, "fca less
// predictable than bc_oh" (its Table 5), and, once the grid has all eight of the paper's offline
// methods on a robot, "fca best or tied best among the paper's offline methods" (its §5):
// fca minus the runner-up, the other method with the highest mean normalized return.
struct Claim {
  std::string robot, claim, measure, a, b;
  int n_a = 0, n_b = 0;
  bool a_fixed = false;    // a is one reference value (the expert's), not a sample over seeds
  bool tie_holds = false;  // the claim is "a at least level with b": it holds unless reversed
  Interval difference;
  // "yes" (interval above 0), "no (reversed)" (below 0), "... (interval spans 0)", or "too few
  // seeds (n_a vs n_b)" while a side sampled over seeds has fewer than 2: the bootstrap of one
  // seed is a constant, so its interval would hold only the other side's spread. With
  // tie_holds: "yes (best)", "yes (tied)" or "no (below <b>)".
  std::string Verdict() const;
};
// The paper's offline methods of its Table 1 (top half), in its order.
const std::vector<std::string>& PaperOfflineMethods();
std::vector<Claim> Claims(const ExperimentSummary& s);
// claims.csv: source, robot, claim, measure, difference, ci95_low, ci95_high, n_a, n_b, verdict.
std::string ClaimsCsv(const ExperimentSummary& s);
// paper_comparison.csv: per robot and method, the mean normalized return over seeds with its
// 95% bootstrap interval, next to the paper's Table 1 return normalized by the paper's expert
// return (NormalizedReturn); empty where the paper has no value. scripts/plot_summary.py draws it.
std::string PaperComparisonCsv(const ExperimentSummary& s);

}  // namespace copycat::experiment
