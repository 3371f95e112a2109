// `copycat train-expert` and `copycat evaluate`.
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <sstream>

#include "cli_args.h"
#include "commands.h"
#include "copycat/common/check.h"
#include "copycat/common/json.h"
#include "copycat/common/paths.h"
#include "copycat/common/progress.h"
#include "copycat/common/rng.h"
#include "copycat/common/subprocess.h"
#include "copycat/common/table.h"
#include "copycat/eval/evaluate.h"
#include "copycat/eval/probe.h"
#include "copycat/eval/tracking.h"
#include "copycat/experiment/experiment.h"
#include "copycat/il/policy.h"
#include "copycat/rl/import_expert.h"
#include "copycat/rl/trpo.h"
#include "copycat/data/windows.h"
#include "copycat/sim/robot_file.h"
#include "copycat/sim/task.h"
#include "copycat_ros/demo_bag.h"

namespace copycat::cli {
namespace {

double WallSeconds() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

// Keeps the curve rows up to `iteration` (after a resume) and returns the file for appending.
void TrimCurve(const std::string& path, int64_t iteration) {
  std::ifstream in(path);
  if (!in.good()) return;
  std::string header, line, kept;
  std::getline(in, header);
  kept = header + "\n";
  while (std::getline(in, line)) {
    if (std::atoll(line.c_str()) <= iteration) kept += line + "\n";
  }
  in.close();
  std::ofstream(path, std::ios::trunc) << kept;
}

std::string Eta(double seconds) {
  if (!std::isfinite(seconds) || seconds < 0) return "?";
  const int s = static_cast<int>(seconds);
  return Format("%d:%02d:%02d", s / 3600, (s / 60) % 60, s % 60);
}

}  // namespace

namespace {

double PaperReturn(rl::Trpo& trpo) { return eval::SelectionReturn(trpo.policy(), trpo.options().env); }

double ReadBest(const std::string& path) {
  std::ifstream in(path);
  double v = -1e300;
  if (in >> v) return v;
  return -1e300;
}

}  // namespace

int RunTrainExpert(const std::vector<std::string>& argv) {
  Args args("train-expert",
            "Trains a TRPO expert on the full state of a robot. Reads config/experts/<robot>.yaml\n"
            "(or --config), writes <out>/state.ckpt every checkpoint_every iterations,\n"
            "<out>/last.ckpt (latest policy), <out>/expert.ckpt (the snapshot with the best\n"
            "5-episode paper-protocol return, checked at every checkpoint; at the end, the final\n"
            "policy instead if it does better over 20 episodes), <out>/curve.csv and\n"
            "<out>/curve.png (matplotlib).\n"
            "--resume continues from <out>/state.ckpt bit for bit.",
            {{"env", "robot name", true, ""},
             {"robot",
              "a robot file with a task (its reward terms): TRPO on it, config/experts/robot_file.yaml unless "
              "--config",
              true, ""},
             {"config", "YAML file with a `trpo:` section (default: config/experts/<robot>.yaml)", true, ""},
             {"out", "output directory", true, "experts/<robot>"},
             {"resume", "continue from <out>/state.ckpt", false, ""},
             {"init", "start from this expert's policy (fine-tuning)", true, ""},
             {"total-steps", "override trpo.total_env_steps", true, ""},
             {"seed", "override trpo.seed", true, ""}});
  if (!args.ParseOrPrintHelp(argv)) return 0;
  COPYCAT_CHECK_ARG(args.Has("env") || args.Has("config") || args.Has("robot"),
                    "copycat train-expert: --env, --robot or --config is required");
  COPYCAT_CHECK_ARG(!(args.Has("env") && args.Has("robot")), "copycat train-expert: --env or --robot, not both");
  const std::string config =
      args.Has("config")  ? args.Get("config")
      : args.Has("robot") ? FindDataFile("config/experts/robot_file.yaml")
                          : (sim::MakeTask(args.Get("env")),  // an unknown robot is named as such
                             FindDataFile("config/experts/" + args.Get("env") + ".yaml"));
  rl::TrpoOptions options = LoadOptionsFile<rl::TrpoOptions>(config, "trpo");
  if (args.Has("robot")) {
    const sim::RobotFile robot = sim::LoadRobotFile(args.Get("robot"));
    COPYCAT_CHECK_ARG(robot.has_task(), "copycat train-expert: robot file '", args.Get("robot"),
                      "' has no task: TRPO needs a reward (add robot.task: forward_velocity, site_distance, "
                      "control_cost, alive_bonus, terminate_outside; docs/your_robot.md)");
    options.env.robot_file = args.Get("robot");
    options.env.robot = robot.name;
  }
  if (args.Has("env")) {
    COPYCAT_CHECK_ARG(options.env.robot == args.Get("env"), "copycat train-expert: config '", config,
                      "' is for robot '", options.env.robot, "', not '", args.Get("env"), "'");
  }
  if (args.Has("total-steps")) options.total_env_steps = args.GetInt("total-steps");
  if (args.Has("seed")) options.seed = static_cast<uint64_t>(args.GetInt("seed"));
  options.Validate();
  const std::string out = args.Has("out") ? args.Get("out") : "experts/" + options.env.robot;
  MakeDirs(out);
  const std::string state = out + "/state.ckpt", curve = out + "/curve.csv";
  const std::string last = out + "/last.ckpt", expert = out + "/expert.ckpt";
  const std::string best_file = out + "/best_paper_return.txt";
  double best = ReadBest(best_file);

  std::unique_ptr<rl::Trpo> trpo;
  if (args.Has("resume") && FileExists(state)) {
    // The run continues with the saved options; --total-steps may extend the budget.
    trpo = rl::Trpo::Resume(state);
    TrimCurve(curve, trpo->iteration());
    std::cerr << "train-expert: resumed " << state << " at iteration " << trpo->iteration() << ", "
              << trpo->env_steps() << " env steps\n";
  } else {
    trpo = std::make_unique<rl::Trpo>(options);
    if (args.Has("init")) trpo->InitPolicyFrom(args.Get("init"));
    best = -1e300;
    std::remove(best_file.c_str());
    std::ofstream(curve, std::ios::trunc)
        << "iteration,env_steps,wall_s,episodes,mean_return,mean_length,kl,entropy,value_loss,accepted\n";
  }
  // expert.ckpt and the check score it was kept for.
  auto keep_as_expert = [&](double score) {
    best = score;
    trpo->SaveExpert(expert);
    std::ofstream(best_file, std::ios::trunc) << Format("%.17g\n", best);
  };
  const int64_t total = args.Has("total-steps") ? options.total_env_steps : trpo->options().total_env_steps;
  const bool tty = ::isatty(STDERR_FILENO) != 0;
  const double start = WallSeconds();
  double last_print = 0, recent_return = std::nan("");
  const int64_t start_steps = trpo->env_steps();
  while (trpo->env_steps() < total) {
    const rl::IterationStats s = trpo->Iterate();
    if (s.episodes > 0) recent_return = s.mean_return;
    const double wall = WallSeconds() - start;
    std::ofstream(curve, std::ios::app)
        << Format("%lld,%lld,%.2f,%d,%.4f,%.1f,%.6f,%.4f,%.4f,%d\n", static_cast<long long>(s.iteration),
                  static_cast<long long>(s.env_steps), wall, s.episodes, s.mean_return, s.mean_length, s.kl,
                  s.entropy, s.value_loss, s.step_accepted ? 1 : 0);
    if (s.iteration % trpo->options().checkpoint_every == 0) {
      trpo->SaveCheckpoint(state);
      trpo->SaveExpert(last);
      // Keep the best snapshot by the short paper-protocol check.
      const double score = PaperReturn(*trpo);
      if (score > best) keep_as_expert(score);
    }
    const double rate = (trpo->env_steps() - start_steps) / std::max(wall, 1e-9);
    const std::string line =
        Format("iter %lld  steps %lld/%lld  return %.1f  kl %.4f  entropy %.2f  %.0f steps/s  ETA %s",
               static_cast<long long>(s.iteration), static_cast<long long>(s.env_steps),
               static_cast<long long>(total), recent_return, s.kl, s.entropy, rate,
               Eta((total - trpo->env_steps()) / rate).c_str());
    if (tty) {
      std::cerr << "\r" << line << "   " << std::flush;
    } else if (wall - last_print >= 10.0) {
      std::cerr << line << "\n";
      last_print = wall;
    }
  }
  if (tty) std::cerr << "\n";
  trpo->SaveCheckpoint(state);
  trpo->SaveExpert(last);
  // The final choice between the best-checked snapshot and the final policy, on more episodes.
  const sim::EnvOptions& trained = trpo->options().env;
  if (!FileExists(expert)) {
    keep_as_expert(PaperReturn(*trpo));
  } else {
    const double snapshot = eval::FinalSelectionReturn(rl::Expert::Load(expert)->policy(), trained);
    const double final_policy = eval::FinalSelectionReturn(trpo->policy(), trained);
    const bool replace = final_policy > snapshot;
    if (replace) keep_as_expert(PaperReturn(*trpo));
    std::cerr << Format("train-expert: 20-episode check: best snapshot %.1f, final policy %.1f; %s kept\n",
                        snapshot, final_policy, replace ? "the final policy" : "the snapshot");
  }
  const std::string plot = DataRoot() + "/scripts/plot_curve.py";
  if (FileExists(plot)) {
    if (RunProcess({"/usr/bin/python3", plot, curve, out + "/curve.png"}) != 0) {
      std::cerr << "train-expert: plotting failed (curve.csv is intact)\n";
    }
  }
  std::cout << Format("trained %s: %lld iterations, %lld env steps, %.0f s; expert at %s\n", trained.robot.c_str(),
                      static_cast<long long>(trpo->iteration()), static_cast<long long>(trpo->env_steps()),
                      WallSeconds() - start, expert.c_str());
  return 0;
}

namespace {

// evaluate --robot --demos: closed-loop tracking of the demonstrations (eval/tracking.h).
int EvaluateTrackingCommand(const Args& args) {
  COPYCAT_CHECK_ARG(args.Has("policy") && args.Has("demos"),
                    "copycat evaluate: --robot needs --policy and --demos (the demonstrations to track)");
  const data::DemoSet demos = copycat_ros::ReadDemoBag(args.Get("demos"));
  const sim::RobotFile robot = sim::LoadRobotFile(args.Get("robot"));
  COPYCAT_CHECK_ARG(demos.env.robot == robot.name, "copycat evaluate: '", args.Get("demos"), "' holds demonstrations of '",
                    demos.env.robot, "', --robot is '", robot.name, "'");
  auto policy = il::Policy::Load(args.Get("policy"));
  const uint64_t seed = static_cast<uint64_t>(args.GetInt("seed"));
  std::vector<int> which;
  std::string chosen;
  if (args.Has("all-demos")) {
    for (int e = 0; e < static_cast<int>(demos.episodes.size()); ++e) which.push_back(e);
    chosen = "every demonstration";
  } else {
    // The held-out trajectories of the trainer's default split (train.test_fraction 0.2, the seed).
    const data::Split split = data::SplitByTrajectory(static_cast<int>(demos.episodes.size()), 0.2, seed);
    which = split.test;
    COPYCAT_CHECK_ARG(!which.empty(), "copycat evaluate: '", args.Get("demos"), "' has ", demos.episodes.size(),
                      " demonstration(s), too few to hold one out; give --all-demos to track the training ones");
    chosen = Format("the %zu held out by the trainer's split (test_fraction 0.2, seed %llu)", which.size(),
                    static_cast<unsigned long long>(seed));
  }
  // Our robot file, not the one the bag names, drives the sim: they must agree on the robot.
  data::DemoSet run = demos;
  run.env.robot_file = args.Get("robot");
  const eval::TrackingResult r = eval::EvaluateTracking(run, which, *policy, args.Has("trace"));
  if (args.Has("trace")) {
    MakeParentDirs(args.Get("trace"));
    WriteFileAtomic(args.Get("trace"), eval::TrackingTraceCsv(demos, r), "trace");
    std::cerr << "copycat evaluate: trace of " << r.episodes.size() << " rollouts -> " << args.Get("trace") << "\n";
  }
  // The held-out BC loss on the same demonstrations.
  const data::Windows w = data::MakeWindows(demos, which, policy->info().history);
  const double bc = w.size() > 0 ? static_cast<double>((policy->Act(w.obs) - w.act).colwise().squaredNorm().mean())
                                 : std::nan("");
  if (args.Has("json")) {
    JsonObject j;
    j.Add("policy", args.Get("policy")).Add("robot", robot.name).Add("demos", args.Get("demos"));
    j.Add("episodes", static_cast<int64_t>(r.episodes.size())).Add("max_ticks", static_cast<int64_t>(r.max_ticks));
    j.Add("policy_rmse", r.policy_rmse).Add("zero_rmse", r.zero_rmse).Add("replay_rmse", r.replay_rmse);
    j.Add("bc_loss", bc);
    if (r.has_task) j.Add("policy_return", r.policy_return);
    std::cout << j.Finish() << "\n";
    return 0;
  }
  Table t({"demo", "ticks", "policy RMSE", "zero command RMSE", "open-loop replay RMSE", "policy ended"});
  for (const auto& e : r.episodes) {
    t.AddRow({std::to_string(e.demo), std::to_string(e.ticks), Format("%.4f", e.policy_rmse),
              Format("%.4f", e.zero_rmse), Format("%.4f", e.replay_rmse),
              e.policy_terminated ? "terminated" : "-"});
  }
  t.AddRow({"mean", "", Format("%.4f", r.policy_rmse), Format("%.4f", r.zero_rmse), Format("%.4f", r.replay_rmse), ""});
  std::cout << "closed-loop tracking of " << chosen << " of " << args.Get("demos") << " by " << args.Get("policy")
            << " (joint-position RMSE against the demonstration, rollouts of at most " << r.max_ticks
            << " ticks from its initial state):\n"
            << t.ToMarkdown();
  std::cout << Format("held-out BC loss %.5f (%lld windows)", bc, static_cast<long long>(w.size()));
  if (r.has_task) std::cout << Format("; policy return %.2f (the robot file's task)", r.policy_return);
  std::cout << "\n";
  return 0;
}

}  // namespace

int RunEvaluate(const std::vector<std::string>& argv) {
  Args args(
      "evaluate",
      "Rolls a policy out (deterministic actions) and reports its return. Episode e is\n"
      "seeded MixSeed(seed, e). Experts act on the full observation, imitation policies on\n"
      "their observation window (edge-padded at the episode start); actions are clipped to\n"
      "the bounds.",
      {{"policy", "checkpoint (expert/trpo or policy/*)", true, ""},
       {"env", "robot (must match the policy)", true, ""},
       {"robot",
        "a robot file: closed-loop tracking of --demos instead of returns (the joint-position RMSE of the "
        "policy, a zero command and the open-loop replay, from each demonstration's initial state)",
        true, ""},
       {"demos", "with --robot: the demonstration bag (copycat import-bag --robot)", true, ""},
       {"all-demos", "with --robot: track every demonstration, not only those the trainer held out", false, ""},
       {"protocol", "gym or paper", true, "paper"},
       {"episodes", "number of episodes", true, "50"},
       {"seed", "random seed", true, "0"},
       {"threads", "worker threads", true, "2"},
       {"predictability",
        "also report action predictability (paper Tables 2 and 4), today's form and the equal-sample one "
        "(8,000 + 2,000 samples)",
        false, ""},
       {"predictability-seed",
        "seed of the predictability measurement itself (its 80/20 split, the equal-sample draw, the "
        "regressor's initialisation and minibatches); --seed when not given, as the grids do. With "
        "--seed fixed, it separates the regressor's noise from that of the episodes",
        true, ""},
       {"average",
        "average over the checkpoints the trainer kept (<stem>.<iteration>.ckpt, the paper's "
        "280k..300k); predictability is of the final one",
        false, ""},
       {"probe",
        "also run the adversary probe (paper Table 3) of an imitation policy's final checkpoint on "
        "the demonstrations in this bag: a_{t-1} from [e_t, a_t] and from a_t alone, on 80/20 of its "
        "trajectories split with --seed, the probe's error on its own training windows beside it, "
        "and the policy's test BC loss (the grid's probe columns)",
        true, ""},
       {"probe-epochs", "the probe regressor's epochs (the grids' default)", true,
        std::to_string(experiment::ExperimentOptions{}.probe_epochs)},
       {"probe-standardize",
        "standardise each embedding dimension (the training windows' mean and std) before the probe; the "
        "grids' probe takes the raw embedding, which makes it underfit when the embedding's scale swamps "
        "a_t's (a training error above the a_t-only bound tells)",
        false, ""},
       {"history-ablation",
        "with --probe: the policy's test BC loss on the probe's held-out windows as served, with the older "
        "observations at their training mean (what BC-SO sees), and, for a policy trained with input "
        "dropout (Dropout-BC), with this many dropout masks on them as in training (per draw and "
        "averaged over draws, seeded by --seed)",
        true, ""},
       {"json", "print one JSON object instead of a table", false, ""},
       {"trace",
        "write the (final) policy's rollouts to this CSV, one row per step: episode, step, the "
        "joint-position observation, the action, reward, done (scripts/plot_trace.py draws them)",
        true, ""}});
  if (!args.ParseOrPrintHelp(argv)) return 0;
  if (args.Has("robot")) {
    args.OnlyThese("--robot (tracking)", {"robot", "policy", "demos", "all-demos", "seed", "json", "trace"});
    return EvaluateTrackingCommand(args);
  }
  COPYCAT_CHECK_ARG(args.Has("policy"), "copycat evaluate: --policy is required");
  args.GoesWith({"demos", "all-demos"}, "--robot (tracking the demonstrations of a robot file)");
  COPYCAT_CHECK_ARG(!args.Has("predictability-seed") || args.Has("predictability"),
                    "copycat evaluate: --predictability-seed needs --predictability");
  COPYCAT_CHECK_ARG(!args.Has("probe-standardize") || args.Has("probe"),
                    "copycat evaluate: --probe-standardize needs --probe");
  COPYCAT_CHECK_ARG(!args.Has("history-ablation") || args.Has("probe"),
                    "copycat evaluate: --history-ablation needs --probe (its bag and split)");
  const bool record = args.Has("predictability") || args.Has("trace");
  const std::string path = args.Get("policy");
  const int episodes = static_cast<int>(args.GetInt("episodes"));
  const uint64_t seed = static_cast<uint64_t>(args.GetInt("seed"));
  {
    // A robot file's policy has no gym robot to be rolled out in: say what evaluates it.
    const std::string robot = eval::CheckpointRobot(path);
    const auto& six = sim::RobotNames();
    COPYCAT_CHECK_ARG(std::find(six.begin(), six.end(), robot) != six.end(), "'", path, "' is for robot '", robot,
                      "', not one of the six gym robots: a robot file's policy is evaluated in closed loop "
                      "against demonstrations, with --robot ROBOT_FILE --demos DEMOS.bag");
  }
  const std::vector<std::string> paths =
      args.Has("average") ? eval::KeptCheckpoints(path) : std::vector<std::string>{path};
  Progress progress("evaluate " + path, static_cast<double>(episodes) * paths.size(), "episodes");
  const eval::AveragedEvaluation averaged =
      eval::EvaluateAveraged(paths, EnumFromString<sim::Protocol>(args.Get("protocol"), "--protocol"),
                             episodes, seed, static_cast<int>(args.GetInt("threads")), record, &progress);
  progress.Finish();
  const eval::Evaluation& ev = averaged.per_checkpoint.back();
  if (args.Has("trace")) {
    const std::string trace = args.Get("trace");
    MakeParentDirs(trace);
    WriteFileAtomic(trace, eval::TraceCsv(ev), "trace");
    std::cerr << "copycat evaluate: trace of " << ev.episodes.size() << " episodes -> " << trace << "\n";
  }
  const std::string& robot = ev.robot;
  const uint64_t predictability_seed =
      args.Has("predictability-seed") ? static_cast<uint64_t>(args.GetInt("predictability-seed")) : seed;
  const double predictability =
      args.Has("predictability") ? eval::ActionPredictability(ev, 300, predictability_seed) : std::nan("");
  // The equal-sample form over every evaluated checkpoint's episodes (padded from the last).
  int equal_episodes = 0;
  const double predictability_equal =
      args.Has("predictability")
          ? eval::EqualSamplePredictability(averaged, seed, 300, predictability_seed, &equal_episodes)
          : std::nan("");
  eval::ProbeResult probe;
  eval::HistoryAblation ablation;
  if (args.Has("probe")) {
    COPYCAT_CHECK_ARG(ev.kind.rfind("policy/", 0) == 0,
                      "copycat evaluate: --probe needs an imitation policy (", path, " holds '", ev.kind,
                      "')");
    nn::RegressorOptions ro;
    ro.epochs = static_cast<int>(args.GetInt("probe-epochs"));
    ro.seed = seed;
    auto policy = il::Policy::Load(path);
    const data::DemoSet demos = copycat_ros::ReadDemoBag(args.Get("probe"));
    probe = eval::ProbeAdversary(*policy, demos, eval::kProbeTestFraction, seed, ro,
                                 args.Has("probe-standardize"));
    if (args.Has("history-ablation")) {
      ablation = eval::AblateHistory(*policy, demos, eval::kProbeTestFraction, seed,
                                     static_cast<int>(args.GetInt("history-ablation")), seed);
    }
  }
  if (args.Has("env")) {
    COPYCAT_CHECK_ARG(args.Get("env") == robot, "copycat evaluate: the policy is for '", robot, "', not '",
                      args.Get("env"), "'");
  }
  sim::ReturnStats s = ev.stats;
  if (paths.size() > 1) {
    s.mean = averaged.mean_return;
    s.std = averaged.std_over_checkpoints;
    s.min = s.max = s.mean_forward_speed = std::nan("");
  }
  if (args.Has("json")) {
    JsonObject j;
    j.Add("policy", path).Add("robot", robot).Add("protocol", args.Get("protocol")).Add("episodes", episodes);
    j.Add("checkpoints", static_cast<int64_t>(paths.size())).Add("seed", static_cast<int64_t>(seed));
    j.Add("mean_return", s.mean).Add("std_return", s.std).Add("min_return", s.min).Add("max_return", s.max);
    j.Add("mean_length", s.mean_length).Add("mean_forward_speed", s.mean_forward_speed);
    if (args.Has("predictability")) {
      j.Add("action_predictability_mse", predictability);
      j.Add("action_predictability_equal_mse", predictability_equal);
      j.Add("predictability_episodes", static_cast<int64_t>(equal_episodes));
      j.Add("predictability_seed", static_cast<int64_t>(predictability_seed));
    }
    if (args.Has("probe")) {
      j.Add("probe_prev_from_embedding_and_action", probe.prev_from_embedding_and_action);
      j.Add("probe_prev_from_embedding_and_action_train", probe.prev_from_embedding_and_action_train);
      j.Add("probe_prev_from_action", probe.prev_from_action).Add("test_bc", probe.test_bc);
      j.Add("probe_train_windows", static_cast<int64_t>(probe.train_windows));
      j.Add("probe_test_windows", static_cast<int64_t>(probe.test_windows));
      j.Add("probe_embedding_standardized", args.Has("probe-standardize"));
    }
    if (args.Has("history-ablation")) {
      j.Add("test_bc_older_at_mean", ablation.older_at_mean);
      j.Add("test_bc_dropout_per_draw", ablation.dropout_per_draw);
      j.Add("test_bc_dropout_mc_average", ablation.dropout_mc_average);
      j.Add("dropout_draws", static_cast<int64_t>(ablation.draws));
    }
    std::cout << j.Finish() << "\n";
  } else {
    Table t({"policy", "robot", "protocol", "episodes", "checkpoints",
             paths.size() > 1 ? "return mean ± std over checkpoints" : "return mean ± std", "min..max",
             "mean length", "forward speed (m/s)", "action predictability MSE",
             "equal-sample predictability MSE"});
    t.AddRow({path, robot, args.Get("protocol"), std::to_string(episodes), std::to_string(paths.size()),
              Format("%.1f ± %.1f", s.mean, s.std), Format("%.1f..%.1f", s.min, s.max),
              Format("%.0f", s.mean_length),
              std::isnan(s.mean_forward_speed) ? "-" : Format("%.3f", s.mean_forward_speed),
              std::isnan(predictability) ? "-" : Format("%.5f", predictability),
              std::isnan(predictability_equal) ? "-" : Format("%.2e", predictability_equal)});
    std::cout << t.ToMarkdown();
    if (args.Has("probe")) {
      const std::string e_t = args.Has("probe-standardize") ? "[e_t standardised, a_t]" : "[e_t, a_t]";
      Table p({"adversary probe (MSE of a_{t-1})", "from " + e_t + ", test", "from " + e_t + ", train",
               "from a_t alone, test", "policy test BC loss", "windows (train/test)"});
      p.AddRow({args.Get("probe"), Format("%.3e", probe.prev_from_embedding_and_action),
                Format("%.3e", probe.prev_from_embedding_and_action_train),
                Format("%.3e", probe.prev_from_action), Format("%.3e", probe.test_bc),
                Format("%d/%d", probe.train_windows, probe.test_windows)});
      std::cout << "\n" << p.ToMarkdown();
    }
    if (args.Has("history-ablation")) {
      auto cell = [](double v) { return std::isnan(v) ? std::string("-") : Format("%.3e", v); };
      Table h({"policy test BC loss (held-out windows)", "as served", "older observations at their mean",
               "input dropout, per draw", "input dropout, averaged over draws"});
      h.AddRow({Format("%d windows, %d draws", ablation.test_windows, ablation.draws),
                cell(ablation.as_served), cell(ablation.older_at_mean), cell(ablation.dropout_per_draw),
                cell(ablation.dropout_mc_average)});
      std::cout << "\n" << h.ToMarkdown();
    }
  }
  return 0;
}

int RunImportExpert(const std::vector<std::string>& argv) {
  Args args("import-expert",
            "Writes an expert checkpoint from the weights of an expert trained elsewhere: the\n"
            "Berkeley CS294 homework-1 experts that the paper's authors used, as the YAML that\n"
            "scripts/import_cs294_experts.py makes from their pickles (include/copycat/rl/\n"
            "import_expert.h describes it). The expert acts with its mean on the full state,\n"
            "standardised as openai/imitation does ((x - mean) / (std + 1e-6), unclipped).",
            {{"weights", "the YAML file with the weights", true, ""},
             {"out", "the expert checkpoint to write", true, ""}});
  if (!args.ParseOrPrintHelp(argv)) return 0;
  COPYCAT_CHECK_ARG(args.Has("weights") && args.Has("out"),
                    "copycat import-expert: --weights and --out are required");
  rl::ImportCs294Expert(args.Get("weights"), args.Get("out"));
  std::cerr << "import-expert: wrote " << args.Get("out") << "\n";
  return 0;
}

}  // namespace copycat::cli
