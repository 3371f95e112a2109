// `copycat record`: expert demonstrations into a bag (the same bag the recorder node writes).
#include <algorithm>
#include <chrono>
#include <filesystem>
#include <iostream>
#include <memory>
#include <optional>
#include <sstream>
#include <thread>

#include "cli_args.h"
#include "commands.h"
#include "copycat/common/check.h"
#include "copycat/common/options.h"
#include "copycat/common/paths.h"
#include "copycat/common/progress.h"
#include "copycat/common/subprocess.h"
#include "copycat/common/table.h"
#include "copycat/common/thread_pool.h"
#include "copycat/experiment/experiment.h"
#include "copycat/experiment/source.h"
#include "copycat/hdf5/robomimic.h"
#include "copycat/il/dagger.h"
#include "copycat/il/trainer.h"
#include "copycat/rl/trpo.h"
#include "copycat/data/recording.h"
#include "copycat/sim/robot_file.h"
#include "copycat_ros/demo_bag.h"
#include "copycat_ros/recording.h"
#include "demo_source.h"
#include "env_flags.h"

namespace copycat::cli {
namespace {

// The offline methods, comma-separated, for --help (il::MethodNames is the one list).
std::string MethodList() { return Join(il::MethodNames()); }

}  // namespace

std::string DefaultExpertPath(const std::string& robot) {
  sim::EnvOptions env;
  env.robot = robot;
  env.Validate();  // an unknown robot is named as such, with the known ones
  return FindDataFile("experts/" + robot + "/expert.ckpt");
}

data::DemoSet RecordExpertDemos(const std::string& robot, const std::string& expert_path,
                                sim::Protocol protocol, int64_t transitions, uint64_t seed) {
  sim::EnvOptions env;
  env.robot = robot;
  env.protocol = protocol;
  env.clip_actions = true;
  return RecordExpertDemos(env, expert_path, transitions, seed);
}

data::DemoSet RecordExpertDemos(const sim::EnvOptions& env, const std::string& expert_path, int64_t transitions,
                                uint64_t seed) {
  auto expert = rl::Expert::Load(expert_path);
  const std::string robot = sim::Env(env).options().robot;
  COPYCAT_CHECK_ARG(expert->robot() == robot, "expert '", expert_path, "' is for '", expert->robot(),
                    "', not '", robot, "'");
  Progress progress("record " + robot, static_cast<double>(transitions), "transitions");
  data::DemoSet set = data::Record(env, *expert, transitions, seed,
                                   [&](int64_t done) { progress.Set(static_cast<double>(done)); });
  progress.Finish();
  set.expert_checksum = expert->checksum();
  set.expert_path = expert_path;
  return set;
}

int RunRecord(const std::vector<std::string>& argv) {
  Args args("record",
            "Rolls a TRPO expert out (deterministic, full state) and writes a demonstration bag:\n"
            "per step the positions-only observation, the full state, the action and the\n"
            "step outcome, plus metadata (see include/copycat_ros/demo_bag.h). Whole episodes\n"
            "until at least --transitions steps; episode e is seeded MixSeed(seed, e).",
            {EnvFlag(), RobotFileFlag(),
             {"expert", "expert checkpoint (for that robot)", true, "experts/<robot>/expert.ckpt"},
             {"transitions", "minimum number of recorded steps", true, "20000"},
             ProtocolFlag(),
             {"seed", "random seed", true, "0"},
             {"out", "bag to write", true, "demos.bag"}});
  if (!args.ParseOrPrintHelp(argv)) return 0;
  const sim::EnvOptions env = EnvFromFlags(args, "record");
  const std::string robot = env.robot;
  COPYCAT_CHECK_ARG(args.Has("expert") || env.robot_file.empty(),
                    "copycat record: --robot needs --expert (copycat train-expert --robot trains one)");
  const std::string expert_path = args.Has("expert") ? args.Get("expert") : DefaultExpertPath(robot);
  MakeParentDirs(args.Get("out"));
  CheckWritableFile(args.Get("out"), "copycat record: --out");  // before the recording, not after
  const data::DemoSet set =
      RecordExpertDemos(env, expert_path, args.GetInt("transitions"), static_cast<uint64_t>(args.GetInt("seed")));
  MakeParentDirs(args.Get("out"));
  copycat_ros::WriteDemoBag(args.Get("out"), set);
  std::cout << Format("recorded %s: %zu episodes, %lld transitions, mean return %.1f -> %s\n", robot.c_str(),
                      set.episodes.size(), static_cast<long long>(set.transitions()), set.mean_return(),
                      args.Get("out").c_str());
  return 0;
}

namespace {

// `copycat train --method dagger`: il::RunDagger in-process; the aggregated data goes into
// <out>.dagger/aggregated.bag after every round, the rounds' policies next to it.
int TrainDagger(const Args& args, const data::DemoSet& demos) {
  il::DaggerOptions o = LoadOptionsFile<il::DaggerOptions>(
      args.Has("config") ? args.Get("config") : FindDataFile("config/online/dagger.yaml"), "dagger");
  if (args.Has("queries")) o.queries = args.GetInt("queries");
  if (args.Has("learner")) o.learner = args.Get("learner");
  if (args.Has("iterations")) o.initial_iterations = args.GetInt("iterations");
  if (args.Has("seed")) o.seed = static_cast<uint64_t>(args.GetInt("seed"));
  const std::string robot = demos.env.robot;
  const std::string expert_path = args.Has("expert") ? args.Get("expert") : DefaultExpertPath(robot);
  auto expert = rl::Expert::Load(expert_path);
  COPYCAT_CHECK_ARG(expert->robot() == robot, "copycat train: expert '", expert_path, "' is for '",
                    expert->robot(), "', the demonstrations for '", robot, "'");
  const std::string out = args.Get("out");
  const std::string dir = out + ".dagger";
  const auto rounds =
      il::RunDagger(demos, *expert, o, dir, [&](const il::DaggerRound& r, const data::DemoSet& agg) {
        copycat_ros::WriteDemoBag(dir + "/aggregated.bag", agg);
        std::cerr << Format(
            "dagger: round %d (beta %.3f): %lld queries (%lld so far), %lld transitions -> %s\n", r.round,
            r.beta, static_cast<long long>(r.queries), static_cast<long long>(r.total_queries),
            static_cast<long long>(r.dataset_transitions), r.checkpoint.c_str());
      });
  il::Policy::Load(dir + "/policy.ckpt")->Save(out);
  // The run's curve beside `out`, as every method's (with a round column).
  std::filesystem::copy_file(il::DaggerCurvePath(dir), il::TrainCurvePath(out),
                             std::filesystem::copy_options::overwrite_existing);
  std::cout << Format("trained dagger (%s learner) on %s: %lld expert queries in %d rounds -> %s (curve %s)\n",
                      o.learner.c_str(), robot.c_str(), static_cast<long long>(rounds.back().total_queries),
                      o.rounds, out.c_str(), il::TrainCurvePath(out).c_str());
  return 0;
}

}  // namespace

namespace {

// import-bag --robot: a plain recording of a robot file's standard topics.
int ImportStandardRecording(const Args& args) {
  data::ImportOptions o;
  o.state_topic = args.Get("state-topic");
  o.command_topic = args.Get("command-topic");
  o.marker_topic = args.Get("marker-topic");
  o.align.mode = EnumFromString<data::AlignMode>(args.Get("align"), "--align");
  o.command_delay_s = args.GetDouble("command-delay-s");
  o.align.min_ticks = static_cast<int>(args.GetInt("history"));
  // The limits default to multiples of the control period, which the robot file gives.
  const sim::RobotFile robot = sim::LoadRobotFile(args.Get("robot"));
  sim::EnvOptions env;
  env.robot_file = args.Get("robot");
  const double period = sim::Env(env).timing().dt_s;
  o.align.period_s = period;
  o.align.max_gap_s = args.Has("max-gap-s") ? args.GetDouble("max-gap-s") : 5 * period;
  o.align.max_jitter_s = args.Has("max-jitter-s") ? args.GetDouble("max-jitter-s") : period;
  const copycat_ros::RecordingImport got = copycat_ros::ImportRecording(args.Get("in"), args.Get("robot"), o);
  const data::AlignReport& r = got.report;
  Table t({"episode", "start s", "duration s", "ticks", "state holds", "command holds", "largest gap s", "on"});
  for (size_t e = 0; e < r.episodes.size(); ++e) {
    const data::EpisodeReport& x = r.episodes[e];
    t.AddRow({std::to_string(e), Format("%.3f", x.start_s), Format("%.3f", x.duration_s), std::to_string(x.ticks),
              std::to_string(x.state_holds), std::to_string(x.command_holds), Format("%.4f", x.largest_gap_s),
              x.largest_gap_topic});
  }
  std::cout << t.ToMarkdown();
  constexpr size_t kShown = 20;
  for (size_t i = 0; i < r.gap_records.size() && i < kShown; ++i) {
    const data::GapRecord& g = r.gap_records[i];
    std::cerr << Format("copycat import-bag: gap on %s from %.6f s to %.6f s (%.3f s): a new episode\n",
                        g.topic.c_str(), g.from_s, g.to_s, g.to_s - g.from_s);
  }
  if (r.gap_records.size() > kShown) {
    std::cerr << Format("copycat import-bag: ... and %zu more gaps (all in the output's metadata)\n",
                        r.gap_records.size() - kShown);
  }
  for (size_t i = 0; i < r.drops.size() && i < kShown; ++i) {
    std::cerr << Format("copycat import-bag: dropped %s at %.6f s: %s\n", r.drops[i].topic.c_str(),
                        r.drops[i].time_s, r.drops[i].why.c_str());
  }
  if (r.drops.size() > kShown) {
    std::cerr << Format("copycat import-bag: ... and %zu more drops (all in the output's metadata, "
                        "provenance.drops)\n",
                        r.drops.size() - kShown);
  }
  copycat_ros::WriteDemoBag(args.Get("out"), got.set);
  std::cout << Format(
      "imported %s from %s (%s %lld messages, %s %s %lld messages): %zu episodes, %lld ticks at %.4f s (%s); "
      "%zu samples dropped, %lld episodes shorter than %d ticks dropped (%lld ticks), %lld gaps over %.3f s, "
      "%lld jittered samples reordered, %lld restarts, %lld state messages naming no observed joint; %lld "
      "command values outside the robot file's limits (kept); state delay %.4f s, commands %.4f s after "
      "the latest state (median) -> %s\n",
      robot.name.c_str(), args.Get("in").c_str(), got.options.state_topic.c_str(),
      static_cast<long long>(got.state_messages), got.options.command_topic.c_str(), got.command_type.c_str(), static_cast<long long>(got.command_messages),
      got.set.episodes.size(), static_cast<long long>(got.set.transitions()), period,
      EnumToString(o.align.mode).c_str(), r.drops.size(), static_cast<long long>(r.short_episodes),
      o.align.min_ticks, static_cast<long long>(r.short_ticks), static_cast<long long>(r.gaps), o.align.max_gap_s,
      static_cast<long long>(r.reordered), static_cast<long long>(r.restarts),
      static_cast<long long>(got.ignored_state_messages), static_cast<long long>(got.out_of_limits),
      r.state_delay_s, r.command_after_state_s, args.Get("out").c_str());
  return 0;
}

}  // namespace

int RunImportBag(const std::vector<std::string>& argv) {
  Args args(
      "import-bag",
      "Turns a recording into a demonstration bag that `copycat train` takes.\n"
      "\n"
      "With --robot: a plain `rosbag record` of a robot's standard topics (sensor_msgs/JointState,\n"
      "and std_msgs/Float64MultiArray or trajectory_msgs/JointTrajectory commands) at any rates.\n"
      "The states are resampled at the robot file's control period on their header stamps, the\n"
      "commands held; episodes start at gaps, restarts of the clock and markers; drops are named\n"
      "(docs/your_robot.md, \"Record, import, train, evaluate\").\n"
      "\n"
      "With --env: a `rosbag record` of the package's own topics (observation, full_state, action,\n"
      "step_info, under any namespace). Episodes the recording joined late or left early are\n"
      "dropped and counted; so is an episode that lost a step or a message inside it.",
      {{"in", "the rosbag record bag", true, ""},
       {"robot", "robot file (sim/robot_file.h): the recording is of its standard topics", true, ""},
       {"state-topic", "--robot: the sensor_msgs/JointState topic", true, "/joint_states"},
       {"command-topic", "--robot: the Float64MultiArray or JointTrajectory command topic", true, "/command"},
       {"marker-topic", "--robot: std_msgs/Bool or Empty; each message starts a new episode", true, ""},
       {"align", "--robot: hold (the latest state at or before each tick) or linear", true, "hold"},
       {"max-gap-s", "--robot: a longer gap in either stream starts a new episode", true, "5 control periods"},
       {"max-jitter-s", "--robot: stamps going back by at most this are reordered, further: a restart", true,
        "1 control period"},
       {"command-delay-s", "--robot: subtracted from the receive time of commands without a stamp", true, "0"},
       {"history", "--robot: episodes of fewer ticks are dropped (the policy's history window)", true, "2"},
       {"env", "robot the package's topics came from", true, ""},
       {"protocol", "--env: paper or gym, the protocol the sim ran", true, "paper"},
       {"expert", "--env: the expert that acted (provenance: its path and checksum go into the metadata)", true,
        ""},
       {"out", "demonstration bag to write", true, "demos.bag"}});
  if (!args.ParseOrPrintHelp(argv)) return 0;
  COPYCAT_CHECK_ARG(args.Has("in") && (args.Has("env") != args.Has("robot")),
                    "copycat import-bag: --in and one of --robot (a recording of standard topics) or --env (of the "
                    "package's topics) are required");
  // Each source's options only: the other's would be ignored.
  if (args.Has("robot")) {
    args.OnlyThese("--robot", {"in", "robot", "state-topic", "command-topic", "marker-topic", "align",
                               "max-gap-s", "max-jitter-s", "command-delay-s", "history", "out"});
    return ImportStandardRecording(args);
  }
  args.OnlyThese("--env", {"in", "env", "protocol", "expert", "out"});
  const sim::EnvOptions env = EnvFromFlags(args, "import-bag");  // an unknown robot is named here
  copycat_ros::BagReadReport report;
  data::DemoSet set = copycat_ros::ReadDemoBag(args.Get("in"), &report, &env);
  COPYCAT_CHECK_ARG(!set.episodes.empty(), "copycat import-bag: '", args.Get("in"),
                    "' holds no complete episode (", report.dropped_unfinished_episodes, " unfinished, ",
                    report.dropped_late_episodes, " joined late, ", report.dropped_incomplete_episodes,
                    " with lost messages)");
  for (const std::string& d : report.dropped) std::cerr << "copycat import-bag: dropped " << d << "\n";
  if (args.Has("expert")) {
    auto expert = rl::Expert::Load(args.Get("expert"));
    COPYCAT_CHECK_ARG(expert->robot() == env.robot, "copycat import-bag: expert '", args.Get("expert"),
                      "' is for '", expert->robot(), "', the topics for '", env.robot, "'");
    set.expert_checksum = expert->checksum();
    set.expert_path = args.Get("expert");
  }
  copycat_ros::WriteDemoBag(args.Get("out"), set);
  std::cout << Format(
      "imported %s: %zu episodes, %lld transitions (dropped %d unfinished, %d joined late, %d with lost "
      "messages; %lld messages read) -> %s\n",
      env.robot.c_str(), set.episodes.size(), static_cast<long long>(set.transitions()),
      report.dropped_unfinished_episodes, report.dropped_late_episodes, report.dropped_incomplete_episodes,
      static_cast<long long>(report.messages), args.Get("out").c_str());
  return 0;
}

int RunExport(const std::vector<std::string>& argv) {
  Args args("export",
            "Writes a demonstration bag as robomimic's HDF5 layout (copycat/hdf5/robomimic.h): one\n"
            "data/demo_<i> per episode with obs/<key> per observed joint group, actions, states,\n"
            "rewards where known and dones, every number as float64 (a round trip is bit for bit).",
            {{"demos", "demonstration bag", true, ""},
             {"format", "robomimic", true, "robomimic"},
             {"out", "the HDF5 file to write", true, "demos.hdf5"}});
  if (!args.ParseOrPrintHelp(argv)) return 0;
  COPYCAT_CHECK_ARG(args.Has("demos"), "copycat export: --demos is required");
  COPYCAT_CHECK_ARG(args.Get("format") == "robomimic", "copycat export: --format is '", args.Get("format"),
                    "'; expected robomimic");
  const data::DemoSet set = copycat_ros::ReadDemoBag(args.Get("demos"));
  hdf5::WriteRobomimic(set, args.Get("out"));
  std::string keys;
  for (const auto& k : hdf5::ObsKeysOf(set.env)) keys += Format("%s%s (%d)", keys.empty() ? "" : ", ", k.name.c_str(), k.dim);
  std::cout << Format("exported %zu demos, %lld samples of %s (obs keys: %s) -> %s\n", set.episodes.size(),
                      static_cast<long long>(set.transitions()), set.env.robot.c_str(), keys.c_str(),
                      args.Get("out").c_str());
  return 0;
}

int RunImportDataset(const std::vector<std::string>& argv) {
  Args args("import-dataset",
            "Reads a robomimic HDF5 file into a demonstration bag that `copycat train` takes, choosing\n"
            "the observation's keys by name (concatenated in the order given; together they must\n"
            "give the robot's observation).",
            {{"in", "the HDF5 file", true, ""},
             {"format", "robomimic", true, "robomimic"},
             RobotFileFlag(), EnvFlag(), ProtocolFlag(),
             {"obs-keys", "comma-separated obs keys", true, "joint_positions[,joint_velocities]"},
             {"out", "demonstration bag to write", true, "demos.bag"}});
  if (!args.ParseOrPrintHelp(argv)) return 0;
  COPYCAT_CHECK_ARG(args.Has("in"), "copycat import-dataset: --in is required");
  COPYCAT_CHECK_ARG(args.Get("format") == "robomimic", "copycat import-dataset: --format is '", args.Get("format"),
                    "'; expected robomimic");
  const sim::EnvOptions env = EnvFromFlags(args, "import-dataset");
  std::vector<std::string> keys;
  if (args.Has("obs-keys")) {
    std::stringstream ss(args.Get("obs-keys"));
    for (std::string k; std::getline(ss, k, ',');) {
      if (!k.empty()) keys.push_back(k);
    }
  }
  const data::DemoSet set = hdf5::ReadRobomimic(args.Get("in"), env, keys);
  copycat_ros::WriteDemoBag(args.Get("out"), set);
  std::cout << Format("imported %zu demos, %lld samples of %s%s -> %s\n", set.episodes.size(),
                      static_cast<long long>(set.transitions()), set.env.robot.c_str(),
                      set.rewards_known ? "" : " (no rewards)", args.Get("out").c_str());
  return 0;
}

int RunTrain(const std::vector<std::string>& argv) {
  Args args(
      "train",
      "Trains an offline imitation method from a demonstration bag. Reads\n"
      "config/methods/<method>.yaml (section `train`) unless --config is given; the\n"
      "per-robot D learning rate and embedding noise of the paper's Table 6 come from\n"
      "config/methods/robots/<robot>.yaml when present. Writes --out and, from\n"
      "train.keep_from on, <out>.<iteration>.ckpt at every report (for averaging).",
      {{"method", MethodList() + " (docs/methods.md), dagger", true, "fca"},
       {"demos", "demonstration bag", true, ""},
       {"config", "YAML with a `train:` section (dagger: a `dagger:` section)", true, ""},
       {"out", "policy checkpoint to write", true, "policy.ckpt"},
       {"iterations", "override train.iterations (keep_from and decays scale with it); dagger: round 0's",
        true, ""},
       {"seed", "override train.seed", true, ""},
       {"precision", "override train.precision: fp32 or bf16 (bf16 needs AVX512_BF16)", true, ""},
       {"queries", "dagger: expert queries (labelled states), exactly", true, "config/online/dagger.yaml"},
       {"learner", "dagger: the offline method it trains", true, "bc_oh"},
       {"expert", "dagger: expert checkpoint", true, "experts/<robot>/expert.ckpt"},
       {"resume", "continue the run whose state <out minus .ckpt>.state.ckpt holds (same options and bag)",
        false, ""},
       {"no-plot", "skip the curve PNG (scripts/plot_curve.py)", false, ""}});
  if (!args.ParseOrPrintHelp(argv)) return 0;
  COPYCAT_CHECK_ARG(args.Has("demos"), "copycat train: --demos is required");
  const std::string method = args.Get("method");
  std::optional<nn::Precision> precision;  // checked before the bag is read
  if (args.Has("precision")) precision = EnumFromString<nn::Precision>(args.Get("precision"), "--precision");
  // Options the method would ignore: DAgger's for an offline method, and the offline trainer's
  // for DAgger (its learner's training comes from its config).
  if (method == "dagger") {
    args.OnlyThese("--method dagger", {"method", "demos", "config", "out", "iterations", "seed", "queries",
                                       "learner", "expert"});
  } else {
    args.GoesWith({"queries", "learner", "expert"}, "--method dagger");
  }
  if (method != "dagger") {  // the method and --out before the bag is read
    il::FcaOptions probe;
    il::ApplyMethod(method, &probe);
    MakeParentDirs(args.Get("out"));
    CheckWritableFile(args.Get("out"), "copycat train: --out");
  }
  const data::DemoSet demos = copycat_ros::ReadDemoBag(args.Get("demos"));
  COPYCAT_CHECK_ARG(!demos.episodes.empty(), "copycat train: bag '", args.Get("demos"),
                    "' holds no finished episode");
  if (method == "dagger") return TrainDagger(args, demos);
  il::TrainOptions o = il::ResolveTrainOptions(method, args.Get("config"), demos.env.robot,
                                               args.Has("iterations") ? args.GetInt("iterations") : 0);
  if (args.Has("seed")) o.seed = static_cast<uint64_t>(args.GetInt("seed"));
  if (precision) o.precision = *precision;
  if (o.precision == nn::Precision::kBf16 && !nn::Bf16Available() && o.allow_precision_fallback) {
    std::cerr << "copycat train: warning: bf16 is not available here (no AVX512_BF16); training in fp32 "
                 "(train.allow_precision_fallback)\n";
  }
  {
    data::Windows train, test;
    il::MakeTrainTestWindows(demos, o, &train, &test);
    if (test.size() == 0 && o.test_fraction > 0) {
      std::cerr << "copycat train: warning: the test split is empty (" << demos.episodes.size()
                << " episode(s) in the bag); the test loss will not be measured\n";
    }
  }
  MakeParentDirs(args.Get("out"));
  // The progress line (iterations, rate, ETA); the losses are in the curve CSV.
  std::unique_ptr<Progress> progress;
  const auto result = il::Train(
      demos, o, args.Get("out"),
      [&](const il::TrainProgress& p) {
        if (!progress) {  // a resumed run counts from where it resumed
          progress =
              std::make_unique<Progress>("train " + method, static_cast<double>(o.iterations), "iterations");
          progress->Resume(static_cast<double>(p.iteration - std::min<int64_t>(p.iteration, o.report_every)));
        }
        progress->Set(static_cast<double>(p.iteration));
      },
      nullptr, args.Has("resume"));
  if (progress) progress->Finish();
  const std::string curve = il::TrainCurvePath(args.Get("out"));
  if (!args.Has("no-plot")) {
    const std::string script = DataRoot() + "/scripts/plot_curve.py";
    const std::string png = curve.substr(0, curve.size() - 4) + ".png";
    const std::vector<std::string> cmd = {"/usr/bin/python3", script, curve, png};
    if (FileExists(script) && RunProcess(cmd) != 0) {
      std::cerr << "copycat train: plotting the curve failed (run: " << QuoteCommand(cmd) << ")\n";
    }
  }
  std::cerr << "copycat train: curve " << curve << ", state " << il::TrainStatePath(args.Get("out")) << "\n";
  if (result.first_iteration > o.iterations) {
    std::cerr << "copycat train: the run had finished (" << o.iterations
              << " iterations); nothing left to resume\n";
  }
  std::cout << Format("trained %s on %s: %d train / %d test windows, %s, %.0f it/s -> %s\n", method.c_str(),
                      demos.env.robot.c_str(), result.train_windows, result.test_windows,
                      il::TestLossText(result).c_str(), result.iterations_per_s, args.Get("out").c_str());
  if (result.env_episodes > 0) {
    const il::CcilResult& c = result.ccil;
    std::string mask;
    for (Eigen::Index j = 0; j < c.mask.size(); ++j) mask += c.mask(j) > 0 ? '1' : '0';
    double mean = 0;
    for (double r : c.returns) mean += r / static_cast<double>(c.returns.size());
    std::cout << Format(
        "ccil intervention: %lld environment episodes (mean return %.1f); deployed mask %s "
        "(window dimensions, oldest observation first), set in every kept checkpoint\n",
        static_cast<long long>(result.env_episodes), mean, mask.c_str());
  }
  return 0;
}

int RunPipeline(const std::vector<std::string>& argv) {
  Args args("pipeline",
            "The default job, in-process: record expert demonstrations (paper protocol) from a\n"
            "demonstration source (config/sources/<name>.yaml: its expert, data split and\n"
            "normalisation), train offline methods on them, evaluate each and the expert, print\n"
            "the comparison and the paper's two claims. Everything goes under --out.",
            {{"env", "robot", true, "hopper"},
             {"source", "demonstration source (config/sources/)", true, "paper"},
             {"expert", "expert checkpoint (default: the source's, experts/<robot>/<name>.ckpt)", true, ""},
             {"transitions", "training size (windows or transitions; default: the paper's, 20000 for hopper)",
              true, ""},
             {"methods", "comma-separated methods", true, "bc_oh,fca"},
             {"iterations", "training iterations per method (the paper's 300000)", true, "300000"},
             {"jobs", "methods trained at once, one thread each (default: one per core)", true, ""},
             {"episodes", "evaluation episodes", true, "10"},
             {"seed", "random seed", true, "0"},
             {"out", "output directory", true, "runs/pipeline"}});
  if (!args.ParseOrPrintHelp(argv)) return 0;
  const std::string robot = args.Get("env"), out = args.Get("out");
  const experiment::DemoSource source = experiment::DemoSource::Load(args.Get("source"));
  const std::string expert_path = args.Has("expert") ? args.Get("expert") : source.ExpertPath(robot);
  const int64_t train_size =
      args.Has("transitions") ? args.GetInt("transitions") : experiment::DefaultTransitions(robot);
  const uint64_t seed = static_cast<uint64_t>(args.GetInt("seed"));
  const int episodes = static_cast<int>(args.GetInt("episodes"));
  const int64_t iterations = args.GetInt("iterations");  // checked before anything runs
  MakeDirs(out);

  const data::DemoSet recorded = RecordExpertDemos(robot, expert_path, sim::Protocol::kPaper,
                                                   source.RecordTransitions(train_size), seed);
  const std::string bag = out + "/demos.bag";
  copycat_ros::WriteDemoBag(bag, recorded);
  const data::DemoSet demos = copycat_ros::ReadDemoBag(bag);
  std::cerr << Format("pipeline: source '%s': recorded %lld transitions in %zu episodes of %s -> %s\n",
                      source.name.c_str(), static_cast<long long>(demos.transitions()), demos.episodes.size(),
                      expert_path.c_str(), bag.c_str());

  // Evaluation episodes are seeded apart from the demonstrations (seed + 1000).
  const uint64_t eval_seed = seed + 1000;
  experiment::ExpertComparison table(expert_path, episodes, eval_seed, /*predictability_seed=*/seed,
                                     {"test loss a_t", "train it/s"});
  std::vector<std::string> methods;
  std::stringstream list(args.Get("methods"));
  for (std::string m; std::getline(list, m, ',');) methods.push_back(m);
  std::vector<il::TrainOptions> options;
  for (const auto& m : methods) {  // every method's options checked before any training starts
    il::TrainOptions o = il::ResolveTrainOptions(m, "", robot, iterations);
    source.Apply(train_size, &o);
    o.seed = seed;
    options.push_back(o);
  }
  // The methods train at once, one thread each (a run's result does not depend on it).
  const int cores = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  const int jobs = std::min<int>(static_cast<int>(methods.size()),
                                 args.Has("jobs") ? static_cast<int>(args.GetInt("jobs")) : cores);
  std::vector<il::TrainResult> results(methods.size());
  const auto train_start = std::chrono::steady_clock::now();
  {
    ThreadPool pool(std::max(1, jobs));
    pool.ParallelFor(static_cast<int>(methods.size()), [&](int begin, int end) {
      for (int i = begin; i < end; ++i) {
        std::cerr << "pipeline: training " + methods[i] + " (" + std::to_string(options[i].iterations) +
                         " iterations) ...\n";
        results[i] = il::Train(demos, options[i], out + "/" + methods[i] + ".ckpt");
        std::cerr << Format("pipeline: %s trained in %.0f s (%.0f it/s)\n", methods[i].c_str(), results[i].seconds,
                            results[i].iterations_per_s);
      }
    });
  }
  const double train_seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - train_start).count();
  for (size_t i = 0; i < methods.size(); ++i) {
    const il::TrainResult& r = results[i];
    table.AddPolicy(methods[i], r.kept, {Format("%.4f", r.final_test_bc), Format("%.0f", r.iterations_per_s)});
  }
  std::cout << Format(
                   "## %s, source '%s': %lld recorded transitions, training size %lld, %lld iterations per "
                   "method%s, %d evaluation episodes, seed %llu\n\n"
                   "Schedule: %lld iterations per method, %d at once on %d core%s: training took %.0f s.\n\n",
                   robot.c_str(), source.name.c_str(), static_cast<long long>(demos.transitions()),
                   static_cast<long long>(train_size), static_cast<long long>(iterations),
                   iterations == 300000 ? " (the paper's schedule)" : " (the paper: 300000)", episodes,
                   static_cast<unsigned long long>(seed), static_cast<long long>(iterations), jobs, cores,
                   cores == 1 ? "" : "s", train_seconds)
            << table.ToMarkdown() << "\n"
            << table.ClaimsMarkdown();
  return 0;
}

}  // namespace copycat::cli
