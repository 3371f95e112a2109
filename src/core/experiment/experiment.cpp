#include "copycat/experiment/experiment.h"

#include <unistd.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <functional>
#include <map>
#include <mutex>
#include <set>
#include <sstream>
#include <thread>
#include <tuple>

#include "copycat/common/check.h"
#include "copycat/common/json.h"
#include "copycat/common/options.h"
#include "copycat/common/paths.h"
#include "copycat/common/rng.h"
#include "copycat/common/table.h"
#include "copycat/eval/evaluate.h"
#include "copycat/eval/predictability.h"
#include "copycat/eval/probe.h"
#include "copycat/experiment/claim.h"
#include "copycat/experiment/source.h"
#include "copycat/il/ccil.h"
#include "copycat/il/dagger.h"
#include "copycat/il/trainer.h"
#include "copycat/nn/gemm.h"
#include "copycat/rl/trpo.h"

namespace copycat::experiment {
namespace {

double Now() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

std::string ReadFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  COPYCAT_CHECK_ARG(in.good(), "cannot read '", path, "'");
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

class JsonReader {
 public:
  JsonReader(const std::string& text, const std::string& what) : what_(what) {
    try {
      node_ = YAML::Load(text);
    } catch (const YAML::Exception& e) {
      throw InvalidArgument(StrCat(what, ": not valid JSON (", e.what(), ")"));
    }
    COPYCAT_CHECK_ARG(node_.IsMap(), what, ": expected a JSON object");
  }
  template <typename T>
  void operator()(const char* key, T& v) {
    const YAML::Node n = node_[key];
    // Keys added after cells were recorded: an older record keeps the default (env_episodes:
    // no environment episodes, which holds for every method before ccil; gemm_kernel and
    // precision: unknown (such cells trained in fp32);
    // an expert reference's action_predictability_equal_repeats: one measurement; dagger_start:
    // see CellFromJson).
    if (!n.IsDefined() &&
        (std::string(key) == "env_episodes" || std::string(key) == "gemm_kernel" || std::string(key) == "precision" ||
         std::string(key) == "action_predictability_equal_repeats" || std::string(key) == "dagger_start" ||
         std::string(key) == "dagger_schedule")) {
      return;
    }
    COPYCAT_CHECK_ARG(n.IsDefined(), what_, ": missing key '", key, "'");
    if constexpr (std::is_same_v<T, double>) {
      if (n.IsNull()) {
        v = std::nan("");
        return;
      }
    }
    try {
      v = n.as<T>();
    } catch (const YAML::Exception&) {
      throw InvalidArgument(StrCat(what_, ": key '", key, "' has the wrong type"));
    }
  }

 private:
  std::string what_;
  YAML::Node node_;
};

template <typename T>
std::string Json(const T& r) {
  JsonObject w;
  T::Fields(r, w);
  return w.Finish();
}

template <typename T>
T FromJson(const std::string& text, const std::string& what) {
  T r;
  JsonReader reader(text, what);
  T::Fields(r, reader);
  return r;
}

ExpertReference EvaluateExpert(const ExperimentOptions& o, const DemoSource& source,
                               const std::string& robot) {
  const std::string path = source.ExpertPath(robot);
  const eval::Evaluation ev =
      eval::EvaluateCheckpoint(path, sim::Protocol::kPaper, o.expert_episodes, o.eval_seed, o.jobs, true);
  COPYCAT_CHECK_ARG(ev.robot == robot, "experiment: expert '", path, "' is for '", ev.robot, "', not '",
                    robot, "'");
  ExpertReference r;
  r.robot = robot;
  r.source = source.name;
  r.expert = "experts/" + robot + "/" + source.options.expert + ".ckpt";
  r.return_mean = ev.stats.mean;
  r.return_std = ev.stats.std;
  r.action_predictability_mse = eval::ActionPredictability(ev, o.predictability_epochs, o.eval_seed);
  r.action_predictability_equal_mse =
      eval::EqualSamplePredictability(ev, path, o.eval_seed, o.predictability_epochs, o.eval_seed);
  return r;
}

bool HasExpertRepeats(const ExperimentOptions& o, const ExpertReference& r) {
  return o.expert_repeats <= 1 ||
         static_cast<int>(r.action_predictability_equal_repeats.size()) >= o.expert_repeats;
}

// Adds the measurements `r` lacks up to o.expert_repeats; the first is the reference's own.
// Measurement k >= 1 rolls the expert out on episodes seeded MixSeed(eval_seed, k) and fits
// its regressor with that seed. The reference's value becomes their mean.
void MeasureExpertRepeats(const ExperimentOptions& o, const DemoSource& source, ExpertReference* r) {
  std::vector<double>& m = r->action_predictability_equal_repeats;
  if (HasExpertRepeats(o, *r)) return;
  if (m.empty()) m.push_back(r->action_predictability_equal_mse);
  const std::string path = source.ExpertPath(r->robot);
  for (int k = static_cast<int>(m.size()); k < o.expert_repeats; ++k) {
    const uint64_t seed = MixSeed(o.eval_seed, static_cast<uint64_t>(k));
    const eval::Evaluation ev =
        eval::EvaluateCheckpoint(path, sim::Protocol::kPaper, o.expert_episodes, seed, o.jobs, true);
    m.push_back(eval::EqualSamplePredictability(ev, path, seed, o.predictability_epochs, seed));
  }
  double sum = 0;
  for (double v : m) sum += v;
  r->action_predictability_equal_mse = sum / static_cast<double>(m.size());
}

// "dagger_<queries>": DAgger with that budget (config/online/dagger.yaml for the rest).
bool IsDagger(const std::string& method, int64_t* queries) {
  const std::string prefix = "dagger_";
  if (method.compare(0, prefix.size(), prefix) != 0 || method.size() == prefix.size()) return false;
  for (size_t i = prefix.size(); i < method.size(); ++i) {
    if (method[i] < '0' || method[i] > '9') return false;
  }
  if (queries != nullptr) *queries = std::stoll(method.substr(prefix.size()));
  return true;
}

struct Cell {
  std::string robot, method;
  int64_t seed;
  std::string dir;
};

// What a cell trains with, read from config/methods/ (and config/online/dagger.yaml) once, when
// the grid starts: a method config edited while a long grid runs does not reach its later
// cells (nor fail them, if the edit uses keys this binary does not know), and a bad config
// fails the grid before any demonstrations are recorded. DAgger's rounds still read their
// learner's config as they start (il::RunDagger).
struct CellConfig {
  il::TrainOptions train;    // the method's; for DAgger, its learner's
  il::DaggerOptions dagger;  // DAgger cells only
};

CellConfig ResolveCellConfig(const ExperimentOptions& o, const std::string& method,
                             const std::string& robot) {
  CellConfig c;
  if (!IsDagger(method, nullptr)) {
    c.train = il::ResolveTrainOptions(method, "", robot, o.iterations);
    c.train.precision = o.precision;
    return c;
  }
  c.dagger = LoadOptionsFile<il::DaggerOptions>(
      o.dagger_config.empty() ? FindDataFile("config/online/dagger.yaml") : o.dagger_config, "dagger");
  c.train = il::ResolveTrainOptions(c.dagger.learner, "", robot, o.iterations);
  c.train.precision = o.precision;
  return c;
}

// What the trainer refuses only as a cell starts, refused for the whole grid before any
// demonstrations are recorded: a method on a robot it does not run on (CCIL's), and, under the window split
// (where the size of the training set is known now), a batch larger than the training windows.
void CheckCellConfig(const ExperimentOptions& o, const DemoSource& source, const std::string& method,
                     const std::string& robot, const CellConfig& c) {
  il::TrainOptions t = c.train;
  source.Apply(o.TransitionsFor(robot), &t);
  if (const auto& check = il::FindMethod(t.method).check_robot) check(robot, t);
  if (t.split == data::DataSplit::kWindow)
    t.CheckBatchFits(t.train_windows, StrCat("experiment: ", method, " on ", robot));
  if (t.precision == nn::Precision::kBf16 && !nn::Bf16Available()) {
    try {
      const nn::ScopedPrecision probe(nn::Precision::kBf16);
    } catch (const FailedPrecondition& e) {
      throw FailedPrecondition(StrCat("experiment.precision: ", e.what()));
    }
  }
}

using LogFn = std::function<void(const std::string&)>;

// A cell's offline training, continued from the training state an interrupted process left
// (il::TrainOrResume), with a log line either way.
il::TrainResult TrainCell(const data::DemoSet& demos, const il::TrainOptions& t, const std::string& out,
                          const std::string& name, const LogFn& log) {
  std::string not_resumed;
  il::TrainResult tr = il::TrainOrResume(demos, t, out, &not_resumed);
  if (!not_resumed.empty()) log(StrCat("experiment: ", name, ": not resumed, started over: ", not_resumed));
  if (tr.first_iteration > 1) {
    log(StrCat("experiment: ", name, ": resumed its training after iteration ", tr.first_iteration - 1,
               " of ", t.iterations));
  }
  return tr;
}

// DAgger's round 0 is its learner trained on the offline demonstrations: it depends on the
// robot, the seed and the learner, not on the query budget. A cell of the grid's other budget
// with the same seed leaves (or is writing) its state in round0.state.ckpt, and this cell
// starts from a copy. il::RunDagger resumes from it only if its options and demonstrations
// are this cell's (the trainer's resume check) and otherwise trains round 0 itself, so the
// copy saves the round's time and never changes a result. The state is copied before the
// curve: the trainer cuts the curve back to the state's iteration.
void ShareDaggerRoundZero(const ExperimentOptions& o, const Cell& c, const std::string& name,
                          const LogFn& log) {
  namespace fs = std::filesystem;
  // The files the trainer keeps beside round 0's checkpoint (il::RunDagger names it round0.ckpt).
  const auto files = [](const fs::path& dir) {
    const std::string ckpt = (dir / "round0.ckpt").string();
    return std::vector<fs::path>{il::TrainStatePath(ckpt), il::TrainCurvePath(ckpt)};
  };
  const fs::path dir(c.dir);
  const std::vector<fs::path> mine = files(dir);
  if (fs::exists(mine[0])) return;  // its own, from an interrupted run
  for (const std::string& m : o.methods) {
    const fs::path sibling = dir.parent_path().parent_path() / m / dir.filename();
    const std::vector<fs::path> theirs = files(sibling);
    if (m == c.method || !IsDagger(m, nullptr) || !fs::exists(theirs[0])) continue;
    for (size_t k = 0; k < theirs.size(); ++k) {  // the state first
      if (!fs::exists(theirs[k])) continue;
      const fs::path part = mine[k].string() + ".partial";
      fs::copy_file(theirs[k], part, fs::copy_options::overwrite_existing);
      fs::rename(part, mine[k]);
    }
    log(StrCat("experiment: ", name, ": round 0 starts from the state of ", m, " ", dir.filename().string(),
               " (the same learner, seed and demonstrations)"));
    return;
  }
}

CellResult RunCell(const ExperimentOptions& o, const DemoSource& source, const Cell& c,
                   const CellConfig& config, const data::DemoSet& demos, const ExpertReference& expert,
                   const std::string& name, const LogFn& log) {
  const double start = Now();
  int64_t queries = 0;
  const bool dagger = IsDagger(c.method, &queries);
  const int64_t train_size = o.TransitionsFor(c.robot);
  il::TrainOptions t = config.train;
  t.seed = static_cast<uint64_t>(c.seed);
  MakeDirs(c.dir);
  il::TrainResult tr;
  if (dagger) {
    il::DaggerOptions d = config.dagger;
    d.queries = queries;
    d.seed = t.seed;
    d.initial_iterations = o.iterations;
    auto expert_policy = rl::Expert::Load(source.ExpertPath(c.robot));
    ShareDaggerRoundZero(o, c, name, log);
    if (o.dagger_start == DaggerStart::kWindows) {
      il::TrainOptions t0 = t;  // the learner's offline cell, as the branch below trains it
      source.Apply(train_size, &t0);
      il::RunDagger(demos, t0, *expert_policy, d, c.dir);
    } else {
      d.learner_normalization = source.options.normalization;  // as the source's offline cells
      il::RunDagger(data::FirstEpisodes(demos, train_size), *expert_policy, d, c.dir);
    }
    tr.kept = {c.dir + "/policy.ckpt"};
    tr.final_test_bc = std::nan("");
    tr.seconds = Now() - start;
    t.iterations = t.iterations + d.rounds * d.round_iterations;
    tr.iterations_per_s = t.iterations / tr.seconds;
  } else {
    source.Apply(train_size, &t);
    tr = TrainCell(demos, t, c.dir + "/policy.ckpt", name, log);
  }
  CellResult r;
  r.robot = c.robot;
  r.method = c.method;
  r.seed = c.seed;
  r.iterations = t.iterations;
  r.checkpoints = static_cast<int64_t>(tr.kept.size());
  r.demo_transitions = demos.transitions();
  // Over the whole training, the earlier processes of a resumed cell included (NaN if a
  // resumed state predates the record of its seconds).
  r.train_seconds = tr.seconds;
  r.train_iterations_per_s = t.iterations / tr.seconds;
  r.test_bc = tr.final_test_bc;
  r.env_episodes = tr.env_episodes;
  r.gemm_kernel = nn::Name(nn::ActiveGemmKernel());
  r.precision = EnumToString(tr.precision);
  if (dagger) {
    r.dagger_start = EnumToString(o.dagger_start);
    r.dagger_schedule = "per_round";
  }

  const eval::AveragedEvaluation av =
      eval::EvaluateAveraged(tr.kept, sim::Protocol::kPaper, o.episodes, o.eval_seed, 1, true);
  r.return_mean = av.mean_return;
  r.return_std_checkpoints = av.std_over_checkpoints;
  r.normalized_return = NormalizedReturn(av.mean_return, expert.return_mean);
  r.action_predictability_mse = eval::ActionPredictability(av.per_checkpoint.back(), o.predictability_epochs,
                                                           static_cast<uint64_t>(c.seed));
  int used = 0;
  r.action_predictability_equal_mse = eval::EqualSamplePredictability(
      av, o.eval_seed, o.predictability_epochs, static_cast<uint64_t>(c.seed), &used);
  r.predictability_episodes = used;
  r.source = source.name;

  r.probe_prev_from_embedding_and_action = r.probe_prev_from_action = std::nan("");
  if (o.probe && demos.episodes.size() >= 2) {
    auto policy = il::Policy::Load(tr.kept.back());
    nn::RegressorOptions ro;
    ro.epochs = o.probe_epochs;
    ro.seed = static_cast<uint64_t>(c.seed);
    const eval::ProbeResult p = eval::ProbeAdversary(*policy, demos, eval::kProbeTestFraction, t.seed, ro);
    r.probe_prev_from_embedding_and_action = p.prev_from_embedding_and_action;
    r.probe_prev_from_action = p.prev_from_action;
    if (!std::isfinite(r.test_bc)) r.test_bc = p.test_bc;
  }
  r.cell_seconds = Now() - start + (std::isfinite(tr.resumed_seconds) ? tr.resumed_seconds : 0.0);
  return r;
}

}  // namespace

double NormalizedReturn(double policy_return, double expert_return) {
  if (expert_return < 0 && policy_return < 0) return expert_return / policy_return;
  return policy_return / expert_return;
}

ExpertComparison::ExpertComparison(const std::string& expert_path, int episodes, uint64_t eval_seed,
                                   uint64_t predictability_seed, std::vector<std::string> extra_columns)
    : episodes_(episodes), eval_seed_(eval_seed), predictability_seed_(predictability_seed) {
  const eval::Evaluation expert =
      eval::EvaluateCheckpoint(expert_path, sim::Protocol::kPaper, episodes, eval_seed, 2, true);
  expert_mean_ = expert.stats.mean;
  expert_predictability_equal_ =
      eval::EqualSamplePredictability(expert, expert_path, eval_seed, 300, predictability_seed);
  extra_ = extra_columns.size();
  header_ = {"policy", "return (paper protocol)", "normalized return", "action predictability MSE",
             "equal-sample predictability MSE"};
  for (auto& c : extra_columns) header_.push_back(std::move(c));
  std::vector<std::string> row = {
      "expert", Format("%.1f ± %.1f", expert.stats.mean, expert.stats.std), "1.000",
      Format("%.2e", eval::ActionPredictability(expert, 300, predictability_seed)),
      Format("%.2e", expert_predictability_equal_)};
  row.resize(header_.size(), "-");
  rows_.push_back(std::move(row));
}

void ExpertComparison::AddPolicy(const std::string& name, const std::vector<std::string>& kept,
                                 const std::vector<std::string>& extra) {
  COPYCAT_CHECK_ARG(extra.size() == extra_, "comparison row '", name, "' has ", extra.size(),
                    " extra cells; the table has ", extra_);
  const eval::AveragedEvaluation ev =
      eval::EvaluateAveraged(kept, sim::Protocol::kPaper, episodes_, eval_seed_, 2, true);
  const Numbers n{NormalizedReturn(ev.mean_return, expert_mean_),
                  eval::EqualSamplePredictability(ev, eval_seed_, 300, predictability_seed_)};
  numbers_[name] = n;
  std::vector<std::string> row = {
      name, Format("%.1f (mean of %zu checkpoints)", ev.mean_return, kept.size()),
      Format("%.3f", n.normalized_return),
      Format("%.2e", eval::ActionPredictability(ev.per_checkpoint.back(), 300, predictability_seed_)),
      Format("%.2e", n.predictability_equal)};
  row.insert(row.end(), extra.begin(), extra.end());
  rows_.push_back(std::move(row));
}

std::string ExpertComparison::ToMarkdown() const {
  Table t(header_);
  for (const auto& r : rows_) t.AddRow(r);
  return t.ToMarkdown();
}

std::string ExpertComparison::ClaimsMarkdown(const std::string& bc_oh, const std::string& fca) const {
  Table t({"the paper's claim", "holds here?"});
  const auto b = numbers_.find(bc_oh), f = numbers_.find(fca);
  if (b != numbers_.end()) {
    t.AddRow({"1. " + bc_oh + " is more predictable than the expert (equal-sample MSE lower)",
              Format("%s (%.2e vs %.2e)",
                     b->second.predictability_equal < expert_predictability_equal_ ? "yes" : "no",
                     b->second.predictability_equal, expert_predictability_equal_)});
  }
  if (b != numbers_.end() && f != numbers_.end()) {
    t.AddRow(
        {"2. " + fca + " has a higher normalized return than " + bc_oh,
         Format("%s (%.3f vs %.3f)", f->second.normalized_return > b->second.normalized_return ? "yes" : "no",
                f->second.normalized_return, b->second.normalized_return)});
    t.AddRow({"3. " + fca + "'s actions are less predictable than " + bc_oh +
                  "'s (equal-sample MSE higher; Table 5)",
              Format("%s (%.2e vs %.2e)",
                     f->second.predictability_equal > b->second.predictability_equal ? "yes" : "no",
                     f->second.predictability_equal, b->second.predictability_equal)});
  }
  return t.ToMarkdown();
}

int64_t DefaultTransitions(const std::string& robot) {
  if (robot == "hopper" || robot == "walker2d") return 20000;
  if (robot == "humanoid") return 200000;
  return 1000;  // half_cheetah, ant, reacher
}

void ExperimentOptions::Validate() const {
  COPYCAT_CHECK_ARG(!robots.empty() && !methods.empty() && !seeds.empty(),
                    "experiment: robots, methods and seeds must not be empty");
  COPYCAT_CHECK_ARG(transitions.empty() || transitions.size() == robots.size(), "experiment.transitions has ",
                    transitions.size(), " entries; expected none or one per robot (", robots.size(), ")");
  for (int64_t t : transitions) COPYCAT_CHECK_ARG(t >= 1, "experiment.transitions: ", t, " is not >= 1");
  for (const auto& m : methods) {
    if (IsDagger(m, nullptr)) continue;
    il::FcaOptions probe;
    il::ApplyMethod(m, &probe);  // throws for an unknown method, naming the valid ones (or dagger_<queries>)
  }
  COPYCAT_CHECK_ARG(iterations >= 0, "experiment.iterations is ", iterations, "; expected >= 0");
  COPYCAT_CHECK_ARG(episodes >= 1, "experiment.episodes is ", episodes, "; expected >= 1");
  COPYCAT_CHECK_ARG(expert_episodes >= 1, "experiment.expert_episodes is ", expert_episodes,
                    "; expected >= 1");
  COPYCAT_CHECK_ARG(expert_repeats >= 1, "experiment.expert_repeats is ", expert_repeats, "; expected >= 1");
  COPYCAT_CHECK_ARG(jobs >= 1, "experiment.jobs is ", jobs, "; expected >= 1");
  COPYCAT_CHECK_ARG(probe_epochs >= 1 && predictability_epochs >= 1,
                    "experiment: probe_epochs and predictability_epochs must be >= 1");
}

int64_t ExperimentOptions::TransitionsFor(const std::string& robot) const {
  for (size_t i = 0; i < robots.size(); ++i) {
    if (robots[i] == robot && !transitions.empty()) return transitions[i];
  }
  return DefaultTransitions(robot);
}

std::string ToJson(const CellResult& r) { return Json(r); }
std::string ToJson(const ExpertReference& r) { return Json(r); }
CellResult CellFromJson(const std::string& text, const std::string& what) {
  CellResult r = FromJson<CellResult>(text, what);
  // Every DAgger cell recorded before dagger_start was kept started from whole episodes.
  if (r.dagger_start.empty() && IsDagger(r.method, nullptr))
    r.dagger_start = EnumToString(DaggerStart::kEpisodes);
  // Every DAgger cell recorded before dagger_schedule was kept ran its rounds on the carried
  // learning-rate factor.
  if (r.dagger_schedule.empty() && IsDagger(r.method, nullptr)) r.dagger_schedule = "carried";
  return r;
}
ExpertReference ExpertFromJson(const std::string& text, const std::string& what) {
  return FromJson<ExpertReference>(text, what);
}

bool ExpertReferenceComplete(const ExperimentOptions& o, const std::string& out, const std::string& robot) {
  const std::string path = out + "/" + robot + "/expert.json";
  if (!FileExists(path)) return false;
  // With one measurement any reference will do, and the file need not be read.
  return o.expert_repeats <= 1 || HasExpertRepeats(o, ExpertFromJson(ReadFile(path), path));
}

namespace {

// The subdirectories of `dir` in name order, seed<k> ones in the order of k.
std::vector<std::string> SubdirsInOrder(const std::string& dir) {
  std::vector<std::string> names;
  std::error_code ec;
  for (const auto& e : std::filesystem::directory_iterator(dir, ec)) {
    if (e.is_directory(ec)) names.push_back(e.path().filename().string());
  }
  auto key = [](const std::string& n) {
    const bool seed = n.rfind("seed", 0) == 0 && n.size() > 4 &&
                      std::all_of(n.begin() + 4, n.end(), [](char c) { return c >= '0' && c <= '9'; });
    return std::make_tuple(!seed, seed ? std::stoll(n.substr(4)) : 0LL, n);
  };
  std::sort(names.begin(), names.end(), [&](const auto& a, const auto& b) { return key(a) < key(b); });
  return names;
}

// Adds the finished cells (and expert references) under `out` that lie outside the options'
// grid: what other grids wrote into the same directory (Table 1's DAgger rows beside its
// offline ones), so that whichever grid reports last leaves the directory's tables whole.
void AppendOtherCells(const ExperimentOptions& o, const std::string& out, ExperimentSummary* summary) {
  auto listed = [](const std::vector<std::string>& v, const std::string& x) {
    return std::find(v.begin(), v.end(), x) != v.end();
  };
  for (const auto& robot : SubdirsInOrder(out)) {
    const std::string expert = out + "/" + robot + "/expert.json";
    if (!listed(o.robots, robot) && FileExists(expert)) {
      summary->experts.push_back(ExpertFromJson(ReadFile(expert), expert));
    }
    for (const auto& method : SubdirsInOrder(out + "/" + robot)) {
      for (const auto& seed : SubdirsInOrder(out + "/" + robot + "/" + method)) {
        const std::string cell = StrCat(out, "/", robot, "/", method, "/", seed, "/result.json");
        if (!FileExists(cell)) continue;
        const bool in_grid =
            listed(o.robots, robot) && listed(o.methods, method) &&
            std::any_of(o.seeds.begin(), o.seeds.end(), [&](int64_t k) { return seed == StrCat("seed", k); });
        if (!in_grid) summary->cells.push_back(CellFromJson(ReadFile(cell), cell));
      }
    }
  }
}

}  // namespace

ExperimentSummary CollectExperiment(const ExperimentOptions& o, const std::string& out) {
  o.Validate();
  // One process at a time reads the cells and writes the results, so that the last to do it
  // (after every process's own cells are written) leaves them complete.
  MakeDirs(out);
  const auto lock = ClaimLock::Acquire(out + "/results.lock", o.claim_timeout);
  ExperimentSummary summary;
  for (const auto& robot : o.robots) {
    const std::string path = out + "/" + robot + "/expert.json";
    if (FileExists(path)) summary.experts.push_back(ExpertFromJson(ReadFile(path), path));
    for (const auto& method : o.methods) {
      for (int64_t seed : o.seeds) {
        const std::string cell = StrCat(out, "/", robot, "/", method, "/seed", seed, "/result.json");
        if (FileExists(cell)) summary.cells.push_back(CellFromJson(ReadFile(cell), cell));
      }
    }
  }
  AppendOtherCells(o, out, &summary);
  WriteFileAtomic(out + "/results.csv", ResultsCsv(summary), "results");
  std::string json = "{\"experts\": [";
  for (size_t i = 0; i < summary.experts.size(); ++i) json += (i ? ", " : "") + ToJson(summary.experts[i]);
  json += "],\n \"cells\": [";
  for (size_t i = 0; i < summary.cells.size(); ++i) json += (i ? ",\n  " : "\n  ") + ToJson(summary.cells[i]);
  json += "]}\n";
  WriteFileAtomic(out + "/results.json", json, "results");
  WriteFileAtomic(out + "/results.md", ResultsMarkdown(summary), "results");
  WriteFileAtomic(out + "/claims.csv", ClaimsCsv(summary), "results");
  WriteFileAtomic(out + "/paper_comparison.csv", PaperComparisonCsv(summary), "results");
  return summary;
}

void CellSelection::Validate(size_t grid_size) const {
  COPYCAT_CHECK_ARG(shards >= 1 && shard >= 0 && shard < shards, "experiment: shard ", shard, "/", shards,
                    " is out of range; expected K/N with 0 <= K < N");
  COPYCAT_CHECK_ARG(cell < static_cast<int64_t>(grid_size), "experiment: --cell ", cell,
                    " is out of range; the grid has ", grid_size, " cells (0..", grid_size - 1, ")");
}

CellSelection ParseShard(const std::string& text) {
  CellSelection s;
  const auto slash = text.find('/');
  bool ok = slash != std::string::npos && slash > 0 && slash + 1 < text.size();
  for (size_t i = 0; ok && i < text.size(); ++i) ok = i == slash || (text[i] >= '0' && text[i] <= '9');
  COPYCAT_CHECK_ARG(ok && text.size() < 19, "experiment: --shard '", text, "': expected K/N, e.g. 0/4");
  s.shard = std::stoll(text.substr(0, slash));
  s.shards = std::stoll(text.substr(slash + 1));
  COPYCAT_CHECK_ARG(s.shards >= 1 && s.shard < s.shards, "experiment: --shard ", text,
                    ": expected K/N with 0 <= K < N");
  return s;
}

std::vector<GridCell> GridCells(const ExperimentOptions& o, const std::string& out) {
  std::vector<GridCell> grid;
  for (const auto& robot : o.robots) {
    for (const auto& method : o.methods) {
      for (int64_t seed : o.seeds) {
        grid.push_back({static_cast<int64_t>(grid.size()), robot, method, seed,
                        StrCat(out, "/", robot, "/", method, "/seed", seed)});
      }
    }
  }
  return grid;
}

int64_t CellIterations(const ExperimentOptions& o, const GridCell& c) {
  const CellConfig config = ResolveCellConfig(o, c.method, c.robot);
  if (!IsDagger(c.method, nullptr)) return config.train.iterations;
  return config.train.iterations + config.dagger.rounds * config.dagger.round_iterations;
}

namespace {

// A cell is finished when its result is there.
bool Finished(const GridCell& c) { return FileExists(c.dir + "/result.json"); }

std::string LastLine(const std::string& text) {
  std::string t = text;
  while (!t.empty() && (t.back() == '\n' || t.back() == '\r')) t.pop_back();
  const auto nl = t.find_last_of('\n');
  return nl == std::string::npos ? t : t.substr(nl + 1);
}

// The iteration of the last report in a cell's training curve (0 if none). The training
// state is written just before each curve line, so a later run continues from at least there.
int64_t LastReportedIteration(const std::string& dir) {
  const std::string curve = dir + "/policy.curve.csv";
  if (!FileExists(curve)) return 0;
  const std::string last = LastLine(ReadFile(curve));
  try {
    return std::stoll(last.substr(0, last.find(',')));
  } catch (const std::exception&) {
    return 0;  // only the header
  }
}

}  // namespace

std::vector<CellStatus> GridStatus(const ExperimentOptions& o, const std::string& out) {
  o.Validate();
  std::vector<CellStatus> status;
  for (const GridCell& c : GridCells(o, out)) {
    CellStatus st;
    st.cell = c;
    ClaimHolder h;
    if (Finished(c)) {
      st.state = CellState::kFinished;
      const std::string path = c.dir + "/result.json";
      st.result = CellFromJson(ReadFile(path), path);
    } else if (ReadClaim(c.dir + "/claim.lock", &h) && !IsStale(h, o.claim_timeout)) {
      st.state = CellState::kRunning;
      st.detail = h.Describe();
    } else if (FileExists(c.dir + "/failed.txt")) {
      st.state = CellState::kFailed;
      st.detail = LastLine(ReadFile(c.dir + "/failed.txt"));
    } else if (FileExists(c.dir + "/claim.lock")) {
      st.detail = "stale claim: " + h.Describe();
    }
    if (st.state != CellState::kFinished) {
      const int64_t reported = LastReportedIteration(c.dir);
      if (reported > 0 && st.state == CellState::kRunning) {
        st.detail += StrCat(", trained to iteration ", reported);
      } else if (reported > 0 && FileExists(il::TrainStatePath(c.dir + "/policy.ckpt"))) {
        st.detail += StrCat(st.detail.empty() ? "" : "; ", "training state at iteration ", reported,
                            " (a run continues from it)");
      }
    }
    status.push_back(st);
  }
  return status;
}

const char* CellStateName(CellState s) {
  switch (s) {
    case CellState::kFinished:
      return "finished";
    case CellState::kRunning:
      return "running";
    case CellState::kFailed:
      return "failed";
    case CellState::kLeft:
      return "left";
  }
  return "?";
}

std::string GridListText(const std::vector<CellStatus>& status) {
  std::string text;
  for (const auto& s : status) {
    text += Format("%4lld  %-13s %-17s seed %-3lld %s", static_cast<long long>(s.cell.index),
                   s.cell.robot.c_str(), s.cell.method.c_str(), static_cast<long long>(s.cell.seed),
                   CellStateName(s.state));
    if (s.state == CellState::kFinished) text += Format(" (%.0f s)", s.result.cell_seconds);
    if (!s.detail.empty()) text += ": " + s.detail;
    text += "\n";
  }
  return text;
}

double EstimatedCellSeconds(const std::vector<CellStatus>& status, const std::string& robot,
                            const std::string& method) {
  // Sum and count of the finished cells' seconds per (robot, method).
  std::map<std::pair<std::string, std::string>, std::pair<double, int>> pair;
  double all = 0;
  int finished = 0;
  for (const auto& s : status) {
    if (s.state != CellState::kFinished) continue;
    auto& p = pair[{s.cell.robot, s.cell.method}];
    p.first += s.result.cell_seconds;
    ++p.second;
    all += s.result.cell_seconds;
    ++finished;
  }
  if (finished == 0) return 0;
  const auto mean = [](const std::pair<double, int>& p) { return p.first / p.second; };
  if (const auto it = pair.find({robot, method}); it != pair.end()) return mean(it->second);
  // The mean of `m` on the robots other than `robot`, or -1 without any.
  const auto elsewhere = [&](const std::string& m) {
    std::pair<double, int> sum{0, 0};
    for (const auto& [key, p] : pair) {
      if (key.second != m || key.first == robot) continue;
      sum.first += p.first;
      sum.second += p.second;
    }
    return sum.second > 0 ? mean(sum) : -1.0;
  };
  const double base = elsewhere(method);
  if (base < 0) return all / finished;
  double log_factor = 0;
  int methods = 0;
  for (const auto& [key, p] : pair) {
    if (key.first != robot) continue;
    const double other = elsewhere(key.second);
    if (other <= 0 || mean(p) <= 0) continue;
    log_factor += std::log(mean(p) / other);
    ++methods;
  }
  return base * (methods > 0 ? std::exp(log_factor / methods) : 1.0);
}

namespace {

// Finished cells over all cells, one row per method and one column per robot, in grid order.
std::string FinishedPerMethodAndRobot(const std::vector<CellStatus>& status) {
  std::vector<std::string> robots, methods;
  std::map<std::pair<std::string, std::string>, std::pair<int, int>> count;  // finished, all
  for (const auto& s : status) {
    if (std::find(robots.begin(), robots.end(), s.cell.robot) == robots.end()) robots.push_back(s.cell.robot);
    if (std::find(methods.begin(), methods.end(), s.cell.method) == methods.end())
      methods.push_back(s.cell.method);
    auto& c = count[{s.cell.method, s.cell.robot}];
    c.first += s.state == CellState::kFinished;
    ++c.second;
  }
  std::vector<std::string> header = {"finished"};
  header.insert(header.end(), robots.begin(), robots.end());
  Table t(header);
  for (const auto& m : methods) {
    std::vector<std::string> row = {m};
    for (const auto& r : robots) {
      const auto it = count.find({m, r});
      row.push_back(it == count.end() ? "-" : Format("%d/%d", it->second.first, it->second.second));
    }
    t.AddRow(row);
  }
  return t.ToMarkdown();
}

}  // namespace

std::string GridStatusText(const std::vector<CellStatus>& status) {
  int count[4] = {0, 0, 0, 0};
  for (const auto& s : status) ++count[static_cast<int>(s.state)];
  const int finished = count[0], running = count[1], failed = count[2], left = count[3];
  std::string text = Format("%zu cells: %d finished, %d running, %d failed, %d left\n", status.size(),
                            finished, running, failed, left);
  if (!status.empty()) text += FinishedPerMethodAndRobot(status);
  for (const auto& s : status) {
    if (s.state != CellState::kRunning && s.state != CellState::kFailed) continue;
    text += Format("  %s [%lld] %s %s seed %lld: %s\n", CellStateName(s.state),
                   static_cast<long long>(s.cell.index), s.cell.robot.c_str(), s.cell.method.c_str(),
                   static_cast<long long>(s.cell.seed), s.detail.c_str());
  }
  if (finished == 0) {
    text += "ETA: unknown (no cell has finished yet)\n";
  } else if (finished < static_cast<int>(status.size())) {
    double seconds = 0;
    std::set<std::string> timed, listed;  // methods with a finished cell; those in `untimed`
    for (const auto& s : status) {
      if (s.state == CellState::kFinished) timed.insert(s.cell.method);
    }
    std::string untimed;  // those without, in grid order
    int untimed_cells = 0;
    for (const auto& s : status) {
      if (s.state == CellState::kFinished) continue;
      seconds += EstimatedCellSeconds(status, s.cell.robot, s.cell.method);
      if (timed.count(s.cell.method) > 0) continue;
      ++untimed_cells;
      if (listed.insert(s.cell.method).second) untimed += (untimed.empty() ? "" : ", ") + s.cell.method;
    }
    const int parallel = std::max(1, running);
    text += Format(
        "ETA: %.1f h for the %zu unfinished cells at %d at once (from the finished cells' times per "
        "robot and method)\n",
        seconds / parallel / 3600, status.size() - finished, parallel);
    if (untimed_cells > 0) {
      text +=
          Format("  a guess for %d of them: no cell of %s has finished, so these count at the mean of all\n",
                 untimed_cells, untimed.c_str());
    }
  }
  return text;
}

ExperimentSummary RunExperiment(const ExperimentOptions& o, const std::string& out,
                                const ExperimentHooks& hooks, const CellSelection& selection) {
  o.Validate();
  COPYCAT_CHECK_ARG(hooks.demos, "experiment: the demos hook is required");
  const DemoSource source = DemoSource::Load(o.source);
  std::mutex log_mutex;
  auto log = [&](const std::string& line) {
    if (!hooks.log) return;
    std::lock_guard<std::mutex> lock(log_mutex);
    hooks.log(line);
  };
  MakeDirs(out);
  ExperimentSummary summary;

  // An output directory belongs to one demonstration source.
  for (const auto& robot : o.robots) {
    const std::string path = out + "/" + robot + "/expert.json";
    if (!FileExists(path)) continue;
    const ExpertReference e = ExpertFromJson(ReadFile(path), path);
    COPYCAT_CHECK_ARG(e.source == source.name, "experiment: '", path, "' is the expert of source '", e.source,
                      "', but this grid runs source '", source.name, "' (use another --out)");
  }

  // The selected cells, and those of them still to run.
  const std::vector<GridCell> grid = GridCells(o, out);
  selection.Validate(grid.size());
  std::vector<GridCell> todo;
  std::vector<std::string> robots;  // those with a cell to run (or all, to prepare them)
  for (const GridCell& c : grid) {
    if (!selection.Selects(c.index)) continue;
    if (Finished(c)) {
      ++summary.skipped;
      continue;
    }
    if (!selection.prepare_only) todo.push_back(c);
    if (std::find(robots.begin(), robots.end(), c.robot) == robots.end()) robots.push_back(c.robot);
  }
  if (selection.prepare_only) {
    robots = o.robots;
    summary.skipped = 0;
  }
  // Every configuration the cells to run need, read now (CellConfig).
  std::map<std::string, CellConfig> configs;
  for (const GridCell& c : todo) {
    const std::string key = c.method + "/" + c.robot;
    if (configs.count(key) == 0) {
      configs[key] = ResolveCellConfig(o, c.method, c.robot);
      CheckCellConfig(o, source, c.method, c.robot, configs[key]);
    }
  }

  // Per robot: the demonstrations (shared read-only by its cells) and the expert reference,
  // prepared by one process at a time; the others wait for it and then read its files.
  std::map<std::string, data::DemoSet> demos;
  std::map<std::string, ExpertReference> experts;
  for (const auto& robot : robots) {
    MakeDirs(out + "/" + robot);
    const std::string path = out + "/" + robot + "/expert.json";
    const std::string expert_path = source.ExpertPath(robot);
    const int64_t transitions = source.RecordTransitions(o.TransitionsFor(robot));
    const bool ready = ExpertReferenceComplete(o, out, robot) && hooks.demos_ready &&
                       hooks.demos_ready(robot, expert_path, transitions, o.demo_seed);
    if (ready && selection.prepare_only) continue;
    std::unique_ptr<ClaimLock> lock;
    if (!ready) {
      lock = ClaimLock::Acquire(
          out + "/" + robot + "/prepare.lock", o.claim_timeout, selection.label,
          [&](const std::string& line) { log(StrCat("experiment: ", robot, ": ", line)); });
    }
    const bool known = FileExists(path);
    if (known) experts[robot] = ExpertFromJson(ReadFile(path), path);
    demos[robot] = hooks.demos(robot, expert_path, transitions, o.demo_seed);
    COPYCAT_CHECK_ARG(!demos[robot].episodes.empty() && demos[robot].env.robot == robot,
                      "experiment: the demonstrations of '", robot, "' are empty or of another robot");
    if (!known) {
      log(StrCat("experiment: evaluating the ", robot, " expert of source '", source.name, "' (",
                 o.expert_episodes, " episodes)"));
      experts[robot] = EvaluateExpert(o, source, robot);
    }
    const bool repeats_missing = !HasExpertRepeats(o, experts[robot]);
    if (repeats_missing) {
      const int have =
          std::max<int>(1, static_cast<int>(experts[robot].action_predictability_equal_repeats.size()));
      log(StrCat("experiment: measuring the ", robot, " expert's predictability ", o.expert_repeats - have,
                 " more time(s) (expert_repeats ", o.expert_repeats, ")"));
      MeasureExpertRepeats(o, source, &experts[robot]);
    }
    if (!known || repeats_missing) {
      WriteFileAtomic(path, ToJson(experts[robot]) + "\n", "expert reference");
      // The cells use the reference as the file holds it (ten digits), as every later process,
      // Slurm task or resumed run reads it: otherwise the cells of the process that measured
      // it would differ from the others' in the last digits of their normalized return.
      experts[robot] = ExpertFromJson(ToJson(experts[robot]), path);
    }
    if (selection.prepare_only) demos.erase(robot);
  }

  const int threads_used = std::max(1, std::min<int>(o.jobs, static_cast<int>(todo.size())));
  log(StrCat("experiment: ", grid.size(), " cells, ", summary.skipped, " of the selected already finished, ",
             todo.size(), " to run on ", threads_used, " thread(s)"));
  std::atomic<size_t> next{0};
  std::atomic<int> ran{0}, failed{0}, busy{0}, late{0}, ended{0};
  const double started = Now();
  auto worker = [&] {
    for (size_t i = next++; i < todo.size(); i = next++) {
      const GridCell& c = todo[i];
      const std::string name = StrCat(c.robot, " ", c.method, " seed ", c.seed, " [", c.index, "]");
      try {
        MakeDirs(c.dir);
        ClaimHolder holder;
        std::string took_over;
        auto claim = ClaimLock::TryAcquire(c.dir + "/claim.lock", o.claim_timeout, selection.label, &holder,
                                           &took_over);
        if (!took_over.empty())
          log(StrCat("experiment: ", name, ": took over a stale claim (", took_over, ")"));
        if (!claim) {
          ++busy;
          log(StrCat("experiment: ", name, ": left alone, held by ", holder.Describe()));
          continue;
        }
        if (Finished(c)) {  // finished by another process since the grid was read
          ++late;
          continue;
        }
        const CellResult r =
            RunCell(o, source, {c.robot, c.method, c.seed, c.dir}, configs.at(c.method + "/" + c.robot),
                    demos.at(c.robot), experts.at(c.robot), name, log);
        WriteFileAtomic(c.dir + "/result.json", ToJson(r) + "\n", "cell result");
        std::remove((c.dir + "/failed.txt").c_str());
        ++ran;
        const int done = ++ended;
        const double eta =
            (Now() - started) / done * static_cast<double>(todo.size() - static_cast<size_t>(done));
        log(Format(
            "experiment: %s: return %.1f (normalized %.3f), predictability %.2e, %.0f s [%d/%zu, ETA %.1f h]",
            name.c_str(), r.return_mean, r.normalized_return, r.action_predictability_mse, r.cell_seconds,
            done, todo.size(), eta / 3600));
      } catch (const std::exception& e) {
        ++failed;
        ++ended;
        log(StrCat("experiment: ", name, " FAILED: ", e.what()));
        try {
          WriteFileAtomic(c.dir + "/failed.txt",
                          StrCat("host ", HostName(), " pid ", ::getpid(), " at ", std::time(nullptr), "\n",
                                 e.what(), "\n"),
                          "cell failure record");
        } catch (const std::exception&) {
        }
      }
    }
  };
  std::vector<std::thread> threads;
  for (int j = 1; j < threads_used; ++j) threads.emplace_back(worker);
  worker();
  for (auto& t : threads) t.join();
  summary.ran = ran;
  summary.failed = failed;
  summary.busy = busy;
  summary.skipped += late;

  ExperimentSummary collected = CollectExperiment(o, out);
  collected.ran = summary.ran;
  collected.skipped = summary.skipped;
  collected.failed = summary.failed;
  collected.busy = summary.busy;
  return collected;
}

}  // namespace copycat::experiment
