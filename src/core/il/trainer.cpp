#include "copycat/il/trainer.h"

#include <unistd.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <memory>
#include <sstream>
#include <vector>

#include "copycat/common/check.h"
#include "copycat/common/paths.h"
#include "copycat/common/table.h"
#include "copycat/common/yaml_text.h"
#include "copycat/data/windows.h"
#include "copycat/nn/loss.h"

namespace copycat::il {
namespace {
double Now() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}
}  // namespace

TrainOptions ResolveTrainOptions(const std::string& method, const std::string& config,
                                 const std::string& robot, int64_t iterations) {
  const std::string path = config.empty() ? FindDataFile("config/methods/" + method + ".yaml") : config;
  TrainOptions o = LoadOptionsFile<TrainOptions>(path, "train");
  COPYCAT_CHECK_ARG(o.method == method || !config.empty(), "config '", path, "' is for method '", o.method,
                    "', not '", method, "'");
  o.method = method;
  const std::string robot_file = DataRoot() + "/config/methods/robots/" + robot + ".yaml";
  if (config.empty() && FileExists(robot_file)) {
    const FcaOptions r = LoadOptionsFile<FcaOptions>(robot_file, "model");
    o.model.adam_d = r.adam_d;
    o.model.d_noise_std = r.d_noise_std;
  }
  if (iterations > 0) {
    COPYCAT_CHECK_ARG(iterations <= kMaxIterations, "train: ", iterations, " iterations; expected at most ",
                      kMaxIterations);
    o.Validate();  // the config's own counts are bounded too
    // In 128 bits: both factors are bounded, their product is not in 64.
    const auto scale = [&](int64_t x) {
      return static_cast<int64_t>(static_cast<__int128>(x) * iterations / o.iterations);
    };
    o.keep_from = scale(o.keep_from);
    o.report_every = std::max<int64_t>(1, scale(o.report_every));
    o.iterations = iterations;
  }
  o.Validate();
  return o;
}

void TrainOptions::CheckBatchFits(int64_t training_windows, const std::string& what) const {
  COPYCAT_CHECK_ARG(allow_batch_over_data || training_windows >= batch, what, ": only ", training_windows,
                    " training windows for a batch of ", batch,
                    " (record more demonstrations, or set train.allow_batch_over_data: batches are drawn "
                    "with replacement)");
}

void TrainOptions::Validate() const {
  FcaOptions probe = model;
  ApplyMethod(method, &probe);
  probe.Validate();
  COPYCAT_CHECK_ARG(history >= 1, "train.history is ", history, "; expected >= 1");
  COPYCAT_CHECK_ARG(iterations >= 1 && iterations <= kMaxIterations, "train.iterations is ", iterations,
                    "; expected 1..", kMaxIterations);
  COPYCAT_CHECK_ARG(keep_from >= 0, "train.keep_from is ", keep_from, "; expected >= 0");
  COPYCAT_CHECK_ARG(batch >= 2 && batch <= 1 << 20, "train.batch is ", batch,
                    "; expected 2..1048576 (>= 2 for BatchNorm)");
  COPYCAT_CHECK_ARG(history <= 1000, "train.history is ", history, "; expected <= 1000");
  COPYCAT_CHECK_ARG(report_every >= 1, "train.report_every is ", report_every, "; expected >= 1");
  COPYCAT_CHECK_ARG(lr_gamma > 0, "train.lr_gamma is ", lr_gamma, "; expected > 0");
  COPYCAT_CHECK_ARG(train_windows >= 0 && test_windows >= 0,
                    "train.train_windows and train.test_windows must be >= 0");
  keyframe.Validate();  // every section, whichever method reads it: the defaults are valid
  ccil.Validate();
  COPYCAT_CHECK_ARG(!probe.two_stage() || iterations >= 2, "train.iterations is ", iterations,
                    "; the two-stage method '", method, "' needs >= 2 (one per stage)");
}

void MakeTrainTestWindows(const data::DemoSet& demos, const TrainOptions& o, data::Windows* train,
                          data::Windows* test) {
  const int n_episodes = static_cast<int>(demos.episodes.size());
  if (o.split == data::DataSplit::kTrajectory) {
    const data::Split split = data::SplitByTrajectory(n_episodes, o.test_fraction, o.seed);
    *train = data::MakeWindows(demos, split.train, o.history);
    *test = data::MakeWindows(demos, split.test, o.history);
    return;
  }
  std::vector<int> every(n_episodes);
  for (int e = 0; e < n_episodes; ++e) every[e] = e;
  const data::Windows all = data::MakeWindows(demos, every, o.history);
  int64_t n_train = o.train_windows, n_test = o.test_windows;
  if (n_train > 0 && n_test == 0) n_test = std::max<int64_t>(640, std::llround(o.test_fraction * n_train));
  if (n_train == 0) {
    if (n_test == 0) n_test = std::max<int64_t>(640, std::llround(o.test_fraction * all.size()));
    n_test = std::min<int64_t>(n_test, all.size() / 2);
    n_train = all.size() - n_test;
  }
  data::SplitWindows(all, static_cast<int>(n_train), static_cast<int>(n_test), o.split_seed, train, test);
}

std::string TestLossText(const TrainResult& result) {
  return result.test_windows > 0 ? Format("test loss %.4f", result.final_test_bc)
                                 : std::string("no test loss");
}

std::string CheckpointStem(const std::string& out) {
  return out.size() > 5 && out.substr(out.size() - 5) == ".ckpt" ? out.substr(0, out.size() - 5) : out;
}

std::vector<std::string> NumberedCheckpoints(const std::string& out) {
  namespace fs = std::filesystem;
  const std::string ext = ".ckpt";
  const bool has_ext = out.size() > ext.size() && out.substr(out.size() - ext.size()) == ext;
  const fs::path stem = has_ext ? out.substr(0, out.size() - ext.size()) : out;
  const fs::path dir = stem.has_parent_path() ? stem.parent_path() : fs::path(".");
  const std::string base = stem.filename().string();
  std::vector<std::pair<long long, std::string>> kept;
  std::error_code ec;
  for (const auto& entry : fs::directory_iterator(dir, ec)) {
    const std::string name = entry.path().filename().string();
    if (name.size() <= base.size() + 1 + ext.size() || name.compare(0, base.size() + 1, base + ".") != 0 ||
        name.substr(name.size() - ext.size()) != ext) {
      continue;
    }
    const std::string middle = name.substr(base.size() + 1, name.size() - base.size() - 1 - ext.size());
    if (middle.empty() || middle.size() > 18 ||
        !std::all_of(middle.begin(), middle.end(), [](char c) { return c >= '0' && c <= '9'; })) {
      continue;
    }
    kept.emplace_back(std::stoll(middle), (stem.has_parent_path() ? dir / name : fs::path(name)).string());
  }
  std::sort(kept.begin(), kept.end());
  std::vector<std::string> paths;
  for (auto& k : kept) paths.push_back(k.second);
  return paths;
}

std::string CheckpointRunId(const std::string& path) {
  const nn::Checkpoint c = nn::Checkpoint::Load(path);
  try {
    const YAML::Node meta = YAML::Load(c.metadata);
    if (meta["extra"] && meta["extra"]["run_id"]) return meta["extra"]["run_id"].as<std::string>();
  } catch (const YAML::Exception&) {
  }
  return "";
}


namespace {

const char kCurveHeader[] =
    "iteration,bc,kl,adversary,d,penalty,total,test_bc,lr_factor,its_per_s,elapsed_s\n";

std::vector<std::string> SplitCsvLine(const std::string& line) {
  std::vector<std::string> fields;
  std::stringstream ss(line);
  std::string f;
  while (std::getline(ss, f, ',')) fields.push_back(f);
  return fields;
}

// The curve file up to and including `iteration` (a resumed run rewrites what follows). A
// curve written by an older build may lack columns added since (penalty): its lines are
// rewritten under today's header, with 0 in those columns, which is what they were.
void TruncateCurve(const std::string& path, int64_t iteration) {
  std::ifstream in(path);
  std::string kept = kCurveHeader, line;
  std::string header_line(kCurveHeader);
  header_line.pop_back();
  const std::vector<std::string> header = SplitCsvLine(header_line);
  std::getline(in, line);
  const std::vector<std::string> old_header = SplitCsvLine(line);
  std::vector<int> from(header.size(), -1);  // today's column -> the old file's column
  for (size_t c = 0; c < header.size(); ++c) {
    const auto at = std::find(old_header.begin(), old_header.end(), header[c]);
    if (at != old_header.end()) from[c] = static_cast<int>(at - old_header.begin());
  }
  while (std::getline(in, line)) {
    const std::vector<std::string> fields = SplitCsvLine(line);
    if (fields.size() != old_header.size() || from[0] != 0) continue;
    try {
      if (std::stoll(fields[0]) > iteration) continue;
    } catch (const std::exception&) {
      continue;
    }
    for (size_t c = 0; c < header.size(); ++c) {
      kept += (c > 0 ? "," : "") + (from[c] >= 0 ? fields[static_cast<size_t>(from[c])] : std::string("0"));
    }
    kept += "\n";
  }
  WriteFileAtomic(path, kept, "training curve");
}

}  // namespace

std::vector<TrainPhase> TrainPhases(const TrainOptions& options, const FcaModel& model, bool staged,
                                    bool warm_start) {
  const int64_t n = options.iterations;
  TrainPhase one;
  one.first = 1;
  one.last = n;
  if (warm_start) one.enter = [](FcaModel& m) { m.ResetOptimizer(); };
  const bool explicit_milestones = !options.lr_milestones.empty();
  if (explicit_milestones) {
    one.schedule.milestones = options.lr_milestones;
    one.schedule.gamma = options.lr_gamma;
  }
  if (!staged) {
    if (!explicit_milestones) {
      one.schedule = nn::StepSchedule::ThreeDecays(n);
      one.schedule.gamma = options.lr_gamma;
    }
    one.schedule.Validate();
    return {one};
  }
  // The two-stage recipe switches to stage 2 after stage1_end iterations; without explicit
  // lr_milestones each stage has its own three decays (each stage is a whole training), with
  // them both stages follow the run's milestones.
  const int64_t stage1_end =
      std::clamp<int64_t>(std::llround(model.options().stage1_fraction * static_cast<double>(n)), 1, n - 1);
  TrainPhase two;
  one.last = stage1_end;
  two.first = stage1_end + 1;
  two.last = n;
  two.enter = [](FcaModel& m) { m.BeginStage2(); };
  if (explicit_milestones) {
    two.schedule = one.schedule;
  } else {
    one.schedule = nn::StepSchedule::ThreeDecays(stage1_end);
    two.schedule = nn::StepSchedule::ThreeDecays(n - stage1_end);
    one.schedule.gamma = two.schedule.gamma = options.lr_gamma;
    two.origin = stage1_end;
  }
  one.schedule.Validate();
  two.schedule.Validate();
  return {one, two};
}

std::string TrainStatePath(const std::string& out) { return CheckpointStem(out) + ".state.ckpt"; }
std::string TrainCurvePath(const std::string& out) { return CheckpointStem(out) + ".curve.csv"; }

TrainResult Train(const data::DemoSet& demos, const TrainOptions& options, const std::string& out,
                  const std::function<void(const TrainProgress&)>& progress, Policy* warm_start,
                  bool resume) {
  options.Validate();
  TrainResult result;
  COPYCAT_CHECK_ARG(!(resume && warm_start != nullptr), "train: a resumed run cannot also be warm-started");
  FcaOptions model_options = options.model;
  ApplyMethod(options.method, &model_options);
  const std::unique_ptr<MethodHooks> hooks = MethodHooksFor(options);
  hooks->Check(demos);  // before hours of training
  data::Windows train, test;
  MakeTrainTestWindows(demos, options, &train, &test);
  options.CheckBatchFits(train.size(), "train");
  // The products' precision, settled before anything is written (a refusal names the fallback).
  result.precision = options.precision;
  if (options.precision == nn::Precision::kBf16 && !nn::Bf16Available()) {
    try {
      const nn::ScopedPrecision probe(nn::Precision::kBf16);  // throws, saying what is missing
    } catch (const FailedPrecondition& e) {
      if (!options.allow_precision_fallback) {
        throw FailedPrecondition(StrCat("train: ", e.what(),
                                        " (or set train.allow_precision_fallback: true to train in fp32)"));
      }
      result.precision = nn::Precision::kFp32;  // the caller sees it in the result
    }
  }
  PolicyInfo info;
  info.method = options.method;
  info.robot = demos.env.robot;
  if (!demos.env.robot_file.empty()) SetRobotFileNames(sim::LoadRobotFile(demos.env.robot_file), &info);
  info.obs_mode = sim::ObsMode::kPositions;
  info.history = options.history;
  info.obs_dim = static_cast<int>(demos.episodes[0].positions.rows());
  info.act_dim = static_cast<int>(demos.episodes[0].actions.rows());
  const std::string state_path = TrainStatePath(out), curve_path = TrainCurvePath(out);
  YAML::Node extra;
  extra["train"] = SaveOptions(options);
  extra["demos_seed"] = demos.seed;
  extra["expert_checksum"] = demos.expert_checksum;
  extra["demos_hash"] = demos.ContentHash();

  std::unique_ptr<Policy> own;
  Rng rng(MixSeed(options.seed, 17));
  int64_t first = 1;
  bool resumed_staged = false;
  nn::Checkpoint state;
  YAML::Node saved;
  if (resume) {
    COPYCAT_CHECK_ARG(FileExists(state_path), "train: nothing to resume: '", state_path,
                      "' does not exist (a run writes it at every report)");
    state = nn::Checkpoint::Load(state_path);
    own = Policy::FromCheckpoint(state);
    try {
      saved = YAML::Load(state.metadata)["extra"];
    } catch (const YAML::Exception& e) {
      throw InvalidArgument(StrCat("train: '", state_path, "': metadata is not valid YAML: ", e.what()));
    }
    COPYCAT_CHECK_ARG(saved && saved["resume"] && saved["train"], "train: '", state_path,
                      "' is not a training state (no resume block)");
    // Compared as options (the saved text went through YAML once more).
    const std::string saved_options =
        EmitYaml(SaveOptions(LoadOptions<TrainOptions>(saved["train"], state_path + ": extra.train")));
    COPYCAT_CHECK_ARG(saved_options == EmitYaml(extra["train"]), "train: '", state_path,
                      "' is the state of a run with other options; resume with the same method, --config, "
                      "--iterations and --seed (its options:\n",
                      saved_options, ")");
    COPYCAT_CHECK_ARG(saved["demos_seed"].as<uint64_t>() == demos.seed &&
                          saved["expert_checksum"].as<std::string>() == demos.expert_checksum,
                      "train: '", state_path,
                      "' was trained on other demonstrations; resume with the same bag");
    // States written before the hash was saved are taken on the seed and expert alone.
    COPYCAT_CHECK_ARG(!saved["demos_hash"] ||
                          saved["demos_hash"].as<std::string>() == extra["demos_hash"].as<std::string>(),
                      "train: '", state_path,
                      "' was trained on demonstrations of the same seed and expert but "
                      "other contents (hash ",
                      saved["demos_hash"].as<std::string>(""), ", these ",
                      extra["demos_hash"].as<std::string>(),
                      "; a recording on another machine can round "
                      "differently); resume with the same bag");
    const PolicyInfo& w = own->info();
    COPYCAT_CHECK_ARG(w.method == info.method && w.robot == info.robot && w.history == info.history &&
                          w.obs_dim == info.obs_dim && w.act_dim == info.act_dim,
                      "train: '", state_path, "' does not fit these demonstrations");
  } else if (warm_start == nullptr) {
    own = std::make_unique<Policy>(info, model_options, options.seed);
    if (options.normalization == data::InputNorm::kScalar) {
      data::ScalarStatistics(train.obs, 640, MixSeed(options.seed, 23), &own->normalizer().mean,
                             &own->normalizer().std);
    } else {
      data::RowStatistics(train.obs, &own->normalizer().mean, &own->normalizer().std);
    }
  } else {
    const PolicyInfo& w = warm_start->info();
    COPYCAT_CHECK_ARG(w.method == info.method && w.robot == info.robot && w.history == info.history &&
                          w.obs_dim == info.obs_dim && w.act_dim == info.act_dim,
                      "train: the warm-start policy (", w.method, ", ", w.robot, ", history ", w.history,
                      ", ", w.obs_dim, " obs, ", w.act_dim, " act) does not fit this run (", info.method,
                      ", ", info.robot, ", history ", info.history, ", ", info.obs_dim, " obs, ",
                      info.act_dim, " act)");
  }
  Policy& policy = warm_start != nullptr ? *warm_start : *own;
  FcaModel& model = policy.model();
  if (resume) {
    const YAML::Node r = saved["resume"];
    try {
      model.LoadOptimizer(state,
                          {r["adam_steps"].as<std::vector<int64_t>>(), r["model_rng"].as<std::string>()});
      COPYCAT_CHECK_ARG(rng.RestoreState(r["trainer_rng"].as<std::string>()), "train: '", state_path,
                        "': bad trainer random state");
      first = r["iteration"].as<int64_t>() + 1;
      result.final_test_bc = r["test_bc"] ? r["test_bc"].as<double>() : std::nan("");
      resumed_staged = r["staged"].as<bool>();
      result.run_id = saved["run_id"].as<std::string>();
      result.resumed_seconds = r["seconds"] ? r["seconds"].as<double>() : std::nan("");
      for (const auto& k : r["kept"]) result.kept.push_back(k.as<std::string>());
    } catch (const YAML::Exception& e) {
      throw InvalidArgument(StrCat("train: '", state_path, "': bad resume block (", e.what(), ")"));
    }
  }
  if (model.options().hscic_weight > 0) {  // PALR standardises the actions it conditions on
    nn::Mat act_mean, act_std;
    data::RowStatistics(train.act, &act_mean, &act_std);
    model.SetActionStatistics(act_mean, act_std);
  }
  nn::Mat train_x, test_x;
  policy.normalizer().Apply(train.obs, &train_x);
  policy.normalizer().Apply(test.obs, &test_x);

  const std::vector<TrainPhase> phases =
      TrainPhases(options, model, resume ? resumed_staged : model.options().two_stage() && model.stage() == 1,
                  /*warm_start=*/warm_start != nullptr);
  const bool staged = phases.size() == 2;

  CheckWritableFile(out, "train: --out");
  if (resume) {
    TruncateCurve(curve_path, first - 1);
  } else {
    for (const auto& stale : NumberedCheckpoints(out)) {
      std::error_code ec;
      if (std::filesystem::remove(stale, ec)) result.removed.push_back(stale);
    }
    result.run_id = Format(
        "%016llx",
        static_cast<unsigned long long>(MixSeed(
            options.seed, static_cast<uint64_t>(std::chrono::steady_clock::now().time_since_epoch().count()) ^
                              static_cast<uint64_t>(::getpid()))));
    WriteFileAtomic(curve_path, kCurveHeader, "training curve");
  }
  extra["run_id"] = result.run_id;
  const std::string extra_yaml = EmitYaml(extra);
  const std::string stem = CheckpointStem(out);

  hooks->Prepare(demos, train);
  const int b = options.batch;
  nn::Mat bx(train_x.rows(), b), ba(info.act_dim, b), bp(info.act_dim, b), bw(1, b);
  std::vector<int64_t> picked(static_cast<size_t>(b));
  result.train_windows = train.size();
  result.test_windows = test.size();
  result.first_iteration = first;
  const double start = Now();
  // Every phase sets its schedule's factor at its first iteration, and so does every run at its
  // first, whatever state the model is in (a resumed run: the factor of the iteration it
  // continues at; a warm start: the previous run left its final, decayed factor).
  double last_factor = std::nan(""), last_report = start;
  int64_t last_report_it = first - 1;
  size_t phase = 0;
  while (phase + 1 < phases.size() && phases[phase].last < first) ++phase;
  for (int64_t it = first; it <= options.iterations; ++it) {
    if (it > phases[phase].last) ++phase;
    const TrainPhase& ph = phases[phase];
    if (it == ph.first) {
      if (ph.enter) ph.enter(model);
      last_factor = std::nan("");
    }
    const double factor = ph.schedule.Factor(it - 1 - ph.origin);
    if (!(factor == last_factor)) {
      model.SetLearningRateFactor(factor);
      last_factor = factor;
    }
    for (int j = 0; j < b; ++j) {
      const auto k = static_cast<Eigen::Index>(rng.Below(static_cast<uint64_t>(train.size())));
      bx.col(j) = train_x.col(k);
      ba.col(j) = train.act.col(k);
      bp.col(j) = train.prev_act.col(k);
      picked[static_cast<size_t>(j)] = k;
    }
    const bool weighted = hooks->BatchWeights(picked, &bw);
    FcaLosses losses;
    {
      const nn::ScopedPrecision precision(result.precision);  // the step's products; the test loss is fp32
      losses = model.TrainStep(bx, ba, bp, weighted ? &bw : nullptr);
    }
    if (!std::isfinite(losses.total) || !std::isfinite(losses.d)) {
      throw FailedPrecondition(StrCat("train: the loss is not finite at iteration ", it, " (bc ", losses.bc,
                                      ", kl ", losses.kl, ", adversary ", losses.adversary, ", D ", losses.d,
                                      "); nothing was written to '", out, "' at this iteration"));
    }
    if (it % options.report_every == 0 || it == options.iterations) {
      TrainProgress p;
      p.iteration = it;
      p.train = losses;
      p.test_bc = test.size() > 0 ? nn::SquaredErrorLoss(model.Act(test_x), test.act) : std::nan("");
      p.elapsed_s = (std::isfinite(result.resumed_seconds) ? result.resumed_seconds : 0.0) + Now() - start;
      result.final_test_bc = p.test_bc;
      if (it >= options.keep_from && it != options.iterations) {
        const std::string path = stem + "." + std::to_string(it) + ".ckpt";
        policy.Save(path, extra_yaml);
        result.kept.push_back(path);
      }
      // The training state, then the curve line: a run stopped after this point resumes here.
      {
        YAML::Node with = YAML::Load(extra_yaml);
        nn::Checkpoint c = policy.ToCheckpoint();
        const FcaModel::OptimizerSteps steps = model.SaveOptimizer(&c);
        YAML::Node r;
        r["iteration"] = it;
        r["trainer_rng"] = rng.SaveState();
        r["model_rng"] = steps.rng;
        r["adam_steps"] = steps.adam_steps;
        r["staged"] = staged;
        r["test_bc"] = p.test_bc;
        // Kept only while known: a state from before it was kept leaves its run's time unknown.
        if (std::isfinite(result.resumed_seconds)) r["seconds"] = p.elapsed_s;
        for (const auto& k : result.kept) r["kept"].push_back(k);
        with["resume"] = r;
        YAML::Node meta = YAML::Load(c.metadata);
        meta["extra"] = with;
        c.metadata = EmitYaml(meta);
        c.Save(state_path);
      }
      const double now = Now();
      const double rate = static_cast<double>(it - last_report_it) / std::max(now - last_report, 1e-9);
      last_report = now;
      last_report_it = it;
      {
        std::ofstream curve(curve_path, std::ios::app);
        curve << Format("%lld,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.1f,%.3f\n",
                        static_cast<long long>(it), losses.bc, losses.kl, losses.adversary, losses.d,
                        losses.penalty, losses.total, p.test_bc, model.LearningRateFactor(), rate,
                        p.elapsed_s);
        COPYCAT_CHECK_ARG(curve.good(), "train: cannot append to the curve '", curve_path, "'");
      }
      if (progress) progress(p);
    }
  }
  policy.Save(out, extra_yaml);
  if (result.kept.empty() || result.kept.back() != out) result.kept.push_back(out);
  result.iterations_per_s =
      static_cast<double>(options.iterations - first + 1) / std::max(Now() - start, 1e-9);
  result.seconds = result.resumed_seconds + (Now() - start);
  hooks->Finish(demos, policy, &result);  // after the training rate: what it does is not iterations
  return result;
}

TrainResult TrainOrResume(const data::DemoSet& demos, const TrainOptions& options, const std::string& out,
                          std::string* not_resumed) {
  if (FileExists(TrainStatePath(out))) {
    try {
      return Train(demos, options, out, nullptr, nullptr, /*resume=*/true);
    } catch (const InvalidArgument& e) {
      if (not_resumed != nullptr) *not_resumed = e.what();
    }
  }
  return Train(demos, options, out);
}

}  // namespace copycat::il
