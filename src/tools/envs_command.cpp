// `copycat envs`: the robot table, a self-check, seeded CSV rollouts and URDF export.
#include <cmath>
#include <cstdio>
#include <iostream>

#include "cli_args.h"
#include "commands.h"
#include "copycat/common/check.h"
#include "copycat/common/table.h"
#include "copycat/sim/env.h"
#include "copycat/sim/urdf_export.h"

namespace copycat::cli {
namespace {

using sim::Env;
using sim::EnvOptions;
using sim::ObsMode;
using sim::Protocol;

std::string ActionRange(const Env& env) {
  return Format("[%g, %g]^%d", env.action_low(0), env.action_high(0), env.action_dim());
}

std::string ProtocolCell(const sim::Timing& t) {
  return Format("skip %d, dt %g s, limit %d, reward x %g", t.frame_skip, t.dt_s, t.max_episode_steps,
                t.reward_scale);
}

int PrintTable() {
  Table table(
      {"robot", "nq", "nv", "nu", "obs full", "obs positions", "actions", "gym protocol", "paper protocol"});
  for (const auto& robot : sim::RobotNames()) {
    EnvOptions options;
    options.robot = robot;
    options.protocol = Protocol::kPaper;
    const Env env(options);
    EnvOptions gym = options;
    gym.protocol = Protocol::kGym;
    const sim::Timing gym_timing = sim::ResolveTiming(gym, env.spec(), env.model()->opt.timestep);
    table.AddRow({robot, std::to_string(env.model()->nq), std::to_string(env.model()->nv),
                  std::to_string(env.action_dim()), std::to_string(env.obs_dim(ObsMode::kFull)),
                  std::to_string(env.obs_dim(ObsMode::kPositions)), ActionRange(env),
                  ProtocolCell(gym_timing), ProtocolCell(env.timing())});
  }
  std::cout << table.ToMarkdown();
  return 0;
}

// Seeded uniform random actions within the action bounds.
void RandomAction(const Env& env, Rng& rng, std::vector<double>& a) {
  for (int i = 0; i < env.action_dim(); ++i) a[i] = rng.Uniform(env.action_low(i), env.action_high(i));
}

struct CheckOutcome {
  int episodes = 0;
  double mean_return = 0.0;
  std::string problem;  // empty = OK
};

// Runs `steps` random-action steps and returns a fingerprint of everything observed.
std::vector<double> Trace(Env& env, int steps, uint64_t seed, CheckOutcome* outcome) {
  Rng rng(MixSeed(seed, 1000));
  std::vector<double> trace, a(env.action_dim());
  env.Reset(seed);
  double ret = 0.0, returns = 0.0;
  for (int t = 0; t < steps; ++t) {
    RandomAction(env, rng, a);
    const sim::StepResult r = env.Step(a);
    ret += r.reward;
    for (ObsMode mode : {ObsMode::kFull, ObsMode::kPositions}) {
      const std::vector<double> obs = env.Observe(mode);
      if (static_cast<int>(obs.size()) != env.obs_dim(mode)) outcome->problem = "obs size";
      for (double x : obs) {
        if (!std::isfinite(x)) outcome->problem = Format("non-finite observation at step %d", t);
      }
      trace.insert(trace.end(), obs.begin(), obs.end());
    }
    if (!std::isfinite(r.reward)) outcome->problem = Format("non-finite reward at step %d", t);
    if (r.unstable) outcome->problem = Format("unstable physics at step %d", t);
    trace.push_back(r.reward);
    if (r.done()) {
      ++outcome->episodes;
      returns += ret;
      ret = 0.0;
      env.Reset();
    }
  }
  outcome->mean_return = outcome->episodes > 0 ? returns / outcome->episodes : ret;
  return trace;
}

int RunCheck(int steps, uint64_t seed) {
  Table table({"robot", "protocol", "steps", "episodes ended", "mean return", "deterministic", "status"});
  int failures = 0;
  for (const auto& robot : sim::RobotNames()) {
    for (Protocol protocol : {Protocol::kGym, Protocol::kPaper}) {
      EnvOptions options;
      options.robot = robot;
      options.protocol = protocol;
      CheckOutcome first, second;
      std::string status;
      bool same = false;
      try {
        Env env(options);
        const std::vector<double> a = Trace(env, steps, seed, &first);
        Env again(options);
        const std::vector<double> b = Trace(again, steps, seed, &second);
        same = a == b;
        status = !first.problem.empty() ? first.problem : (same ? "OK" : "not deterministic");
      } catch (const std::exception& e) {
        status = std::string("error: ") + e.what();
      }
      if (status != "OK") ++failures;
      table.AddRow({robot, EnumToString(protocol), std::to_string(steps), std::to_string(first.episodes),
                    Format("%.2f", first.mean_return), same ? "yes" : "no", status});
    }
  }
  std::cout << table.ToMarkdown();
  std::cout << (failures == 0 ? "envs check: all robots OK\n" : Format("envs check: %d FAILED\n", failures));
  return failures == 0 ? 0 : 1;
}

int RunRollout(const std::string& robot, Protocol protocol, int frame_skip, int steps, uint64_t seed) {
  EnvOptions options;
  options.robot = robot;
  options.protocol = protocol;
  options.frame_skip = frame_skip;
  options.Validate();
  Env env(options);
  Rng rng(MixSeed(seed, 1000));
  std::vector<double> a(env.action_dim()), obs(env.obs_dim(ObsMode::kFull));
  std::string header = "step";
  for (int i = 0; i < env.action_dim(); ++i) header += Format(",a%d", i);
  header += ",reward,done";
  for (int i = 0; i < env.obs_dim(ObsMode::kFull); ++i) header += Format(",o%d", i);
  std::printf("%s\n", header.c_str());
  env.Reset(seed);
  for (int t = 0; t < steps; ++t) {
    RandomAction(env, rng, a);
    const sim::StepResult r = env.Step(a);
    env.Observe(ObsMode::kFull, obs.data());
    std::string row = std::to_string(t);
    for (double x : a) row += Format(",%.17g", x);
    row += Format(",%.17g,%d", r.reward, r.done() ? 1 : 0);
    for (double x : obs) row += Format(",%.17g", x);
    std::printf("%s\n", row.c_str());
    if (r.done()) env.Reset();
  }
  return 0;
}

}  // namespace

int RunEnvs(const std::vector<std::string>& argv) {
  Args args("envs",
            "Lists the robots with observation/action sizes and both protocols.\n"
            "--check steps every robot under both protocols with seeded random actions and\n"
            "checks finite observations and bit-identical repeats. --rollout ROBOT prints one\n"
            "CSV row per step: step, action, reward, done, full observation (the episode is\n"
            "reset after done). --urdf ROBOT prints the robot's URDF.",
            {{"check", "self-check every robot under both protocols", false, ""},
             {"rollout", "robot to roll out with seeded uniform random actions", true, ""},
             {"urdf", "robot whose URDF to print", true, ""},
             {"protocol", "gym or paper", true, "paper"},
             {"frame-skip", "physics steps per control step (0 = the protocol's)", true, "0"},
             {"steps", "control steps (rollout, check)", true, "1000"},
             {"seed", "random seed", true, "0"}});
  if (!args.ParseOrPrintHelp(argv)) return 0;
  COPYCAT_CHECK_ARG(args.positional().empty(), "copycat envs: unexpected argument '",
                    args.positional().empty() ? "" : args.positional()[0], "'");
  // One mode at a time, and no option the mode would ignore.
  const int modes = args.Has("urdf") + args.Has("rollout") + args.Has("check");
  COPYCAT_CHECK_ARG(modes <= 1, "copycat envs: --check, --rollout and --urdf are separate modes; give one");
  if (args.Has("urdf")) args.OnlyThese("--urdf", {"urdf"});
  if (args.Has("rollout"))
    args.OnlyThese("--rollout", {"rollout", "protocol", "frame-skip", "steps", "seed"});
  if (args.Has("check")) args.OnlyThese("--check", {"check", "steps", "seed"});
  if (modes == 0) args.OnlyThese("the robot table (no --check, --rollout or --urdf)", {});
  const int steps = static_cast<int>(args.GetInt("steps"));
  COPYCAT_CHECK_ARG(steps >= 1, "copycat envs: --steps is ", steps, "; expected >= 1");
  const uint64_t seed = static_cast<uint64_t>(args.GetInt("seed"));
  if (args.Has("urdf")) {
    EnvOptions options;
    options.robot = args.Get("urdf");
    const Env env(options);
    std::cout << sim::ExportUrdf(*env.model(), options.robot);
    return 0;
  }
  if (args.Has("rollout")) {
    const auto protocol = EnumFromString<Protocol>(args.Get("protocol"), "--protocol");
    return RunRollout(args.Get("rollout"), protocol, static_cast<int>(args.GetInt("frame-skip")), steps,
                      seed);
  }
  if (args.Has("check")) return RunCheck(args.Has("steps") ? steps : 300, seed);
  return PrintTable();
}

}  // namespace copycat::cli
