#include "copycat/il/trainer.h"

#include <chrono>
#include <memory>

#include "copycat/common/check.h"
#include "copycat/common/paths.h"
#include "copycat/common/yaml_text.h"
#include "copycat/data/windows.h"
#include "copycat/nn/loss.h"

namespace copycat::il {
namespace {
double Now() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}
}  // namespace

const std::vector<std::string>& MethodNames() {
  static const std::vector<std::string> kNames = {
      "bc_so", "bc_oh", "bc_oh_rnn", "dropout_bc", "fca", "fca_no_adversary", "fca_no_tca", "fca_no_ib"};
  return kNames;
}

void ApplyMethod(const std::string& m, FcaOptions* o) {
  const bool bc = m == "bc_so" || m == "bc_oh" || m == "bc_oh_rnn" || m == "dropout_bc";
  if (bc) {
    o->bottleneck = false;
    o->adversary = false;
  }
  if (m == "bc_so") o->mask_history = true;
  if (m == "bc_oh_rnn") o->encoder = EncoderType::kGru;
  if (m == "dropout_bc" && o->input_dropout == 0) o->input_dropout = 0.5;
  if (m == "fca_no_adversary") o->adversary = false;
  if (m == "fca_no_tca") o->target_conditioned = false;
  if (m == "fca_no_ib") o->bottleneck = false;
  if (bc || m.rfind("fca", 0) == 0) return;
  std::string names;
  for (const auto& n : MethodNames()) names += (names.empty() ? "" : ", ") + n;
  throw InvalidArgument(StrCat("unknown method '", m, "'; expected one of: ", names));
}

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
    o.keep_from = o.keep_from * iterations / o.iterations;
    o.report_every = std::max<int64_t>(1, o.report_every * iterations / o.iterations);
    o.iterations = iterations;
  }
  o.Validate();
  return o;
}

void TrainOptions::Validate() const {
  FcaOptions probe = model;
  ApplyMethod(method, &probe);
  probe.Validate();
  COPYCAT_CHECK_ARG(history >= 1, "train.history is ", history, "; expected >= 1");
  COPYCAT_CHECK_ARG(iterations >= 1, "train.iterations is ", iterations, "; expected >= 1");
  COPYCAT_CHECK_ARG(batch >= 2, "train.batch is ", batch, "; expected >= 2 (BatchNorm)");
  COPYCAT_CHECK_ARG(report_every >= 1, "train.report_every is ", report_every, "; expected >= 1");
  COPYCAT_CHECK_ARG(lr_gamma > 0, "train.lr_gamma is ", lr_gamma, "; expected > 0");
}

TrainResult Train(const data::DemoSet& demos, const TrainOptions& options, const std::string& out,
                  const std::function<void(const TrainProgress&)>& progress, Policy* warm_start) {
  options.Validate();
  FcaOptions model_options = options.model;
  ApplyMethod(options.method, &model_options);
  const data::Split split =
      data::SplitByTrajectory(static_cast<int>(demos.episodes.size()), options.test_fraction, options.seed);
  const data::Windows train = data::MakeWindows(demos, split.train, options.history);
  const data::Windows test = data::MakeWindows(demos, split.test, options.history);
  COPYCAT_CHECK_ARG(train.size() >= options.batch, "train: only ", train.size(),
                    " training windows for a batch of ", options.batch, " (record more demonstrations)");

  PolicyInfo info;
  info.method = options.method;
  info.robot = demos.env.robot;
  info.obs_mode = sim::ObsMode::kPositions;
  info.history = options.history;
  info.obs_dim = static_cast<int>(demos.episodes[0].positions.rows());
  info.act_dim = static_cast<int>(demos.episodes[0].actions.rows());
  std::unique_ptr<Policy> own;
  if (warm_start == nullptr) {
    own = std::make_unique<Policy>(info, model_options, options.seed);
    data::RowStatistics(train.obs, &own->normalizer().mean, &own->normalizer().std);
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
  nn::Mat train_x, test_x;
  policy.normalizer().Apply(train.obs, &train_x);
  policy.normalizer().Apply(test.obs, &test_x);

  nn::StepSchedule schedule;
  schedule.milestones = options.lr_milestones;
  schedule.gamma = options.lr_gamma;
  if (schedule.milestones.empty()) schedule = nn::StepSchedule::ThreeDecays(options.iterations);
  schedule.Validate();

  YAML::Node extra;
  extra["train"] = SaveOptions(options);
  extra["demos_seed"] = demos.seed;
  extra["expert_checksum"] = demos.expert_checksum;
  const std::string extra_yaml = EmitYaml(extra);
  const std::string stem =
      out.size() > 5 && out.substr(out.size() - 5) == ".ckpt" ? out.substr(0, out.size() - 5) : out;

  Rng rng(MixSeed(options.seed, 17));
  const int b = options.batch;
  nn::Mat bx(train_x.rows(), b), ba(info.act_dim, b), bp(info.act_dim, b);
  FcaModel& model = policy.model();
  TrainResult result;
  result.train_windows = train.size();
  result.test_windows = test.size();
  const double start = Now();
  double last_factor = 1.0;
  for (int64_t it = 1; it <= options.iterations; ++it) {
    const double factor = schedule.Factor(it - 1);
    if (factor != last_factor) {
      model.SetLearningRateFactor(factor);
      last_factor = factor;
    }
    for (int j = 0; j < b; ++j) {
      const auto k = static_cast<Eigen::Index>(rng.Below(static_cast<uint64_t>(train.size())));
      bx.col(j) = train_x.col(k);
      ba.col(j) = train.act.col(k);
      bp.col(j) = train.prev_act.col(k);
    }
    const FcaLosses losses = model.TrainStep(bx, ba, bp);
    if (it % options.report_every == 0 || it == options.iterations) {
      TrainProgress p;
      p.iteration = it;
      p.train = losses;
      p.test_bc = test.size() > 0 ? nn::SquaredErrorLoss(model.Act(test_x), test.act) : std::nan("");
      p.elapsed_s = Now() - start;
      result.final_test_bc = p.test_bc;
      if (progress) progress(p);
      if (it >= options.keep_from && it != options.iterations) {
        const std::string path = stem + "." + std::to_string(it) + ".ckpt";
        policy.Save(path, extra_yaml);
        result.kept.push_back(path);
      }
    }
  }
  policy.Save(out, extra_yaml);
  result.kept.push_back(out);
  result.iterations_per_s = options.iterations / (Now() - start);
  return result;
}

}  // namespace copycat::il
