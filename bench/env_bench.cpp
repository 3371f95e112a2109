#include "env_bench.h"

#include <sstream>
#include <vector>

#include "bench_util.h"
#include "copycat/common/rng.h"
#include "copycat/common/table.h"
#include "copycat/sim/env.h"
#include "copycat/sim/vec_env.h"

namespace copycat::bench {
namespace {

using sim::Env;
using sim::EnvOptions;
using sim::ObsMode;
using sim::Protocol;

// A fixed workload: an action sequence and, recorded from one wrapper run, where episodes
// reset and to which state, so that the raw side replays exactly the same physics.
struct Workload {
  int steps = 0;
  std::vector<double> actions;                 // steps x nu
  std::vector<int> reset_before_step;          // 1 where the wrapper reset before this step
  std::vector<double> reset_qpos, reset_qvel;  // one per reset, in order (first = initial)
};

Workload MakeWorkload(Env& env, int steps, uint64_t seed) {
  Workload w;
  w.steps = steps;
  const int nu = env.action_dim();
  Rng rng(MixSeed(seed, 7));
  w.actions.resize(static_cast<size_t>(steps) * nu);
  for (int t = 0; t < steps; ++t) {
    for (int i = 0; i < nu; ++i) {
      w.actions[t * nu + i] = rng.Uniform(env.action_low(i), env.action_high(i));
    }
  }
  const mjModel* m = env.model();
  auto save_state = [&] {
    w.reset_qpos.insert(w.reset_qpos.end(), env.data()->qpos, env.data()->qpos + m->nq);
    w.reset_qvel.insert(w.reset_qvel.end(), env.data()->qvel, env.data()->qvel + m->nv);
  };
  w.reset_before_step.assign(steps, 0);
  env.Reset(seed);
  save_state();
  w.reset_before_step[0] = 1;
  for (int t = 0; t < steps; ++t) {
    if (t > 0 && env.episode_done()) {
      env.Reset();
      save_state();
      w.reset_before_step[t] = 1;
    }
    env.Step(&w.actions[t * nu], nu);
  }
  return w;
}

// Wrapper side: the full Env step including observation of both kinds, as a consumer does.
double TimeWrapper(Env& env, const Workload& w, uint64_t seed, std::vector<double>& obs) {
  const int nu = env.action_dim();
  const double start = NowSeconds();
  env.Reset(seed);
  for (int t = 0; t < w.steps; ++t) {
    if (t > 0 && env.episode_done()) env.Reset();
    env.Step(&w.actions[t * nu], nu);
    env.Observe(ObsMode::kFull, obs.data());
  }
  return NowSeconds() - start;
}

// Raw side: the same physics with nothing but mj_step (and the same resets).
double TimeRaw(const mjModel* m, mjData* d, int frame_skip, const Workload& w) {
  const int nu = m->nu;
  size_t reset = 0;
  const double start = NowSeconds();
  for (int t = 0; t < w.steps; ++t) {
    if (w.reset_before_step[t]) {
      mj_resetData(m, d);
      mju_copy(d->qpos, &w.reset_qpos[reset * m->nq], m->nq);
      mju_copy(d->qvel, &w.reset_qvel[reset * m->nv], m->nv);
      mj_forward(m, d);
      ++reset;
    }
    mju_copy(d->ctrl, &w.actions[t * nu], nu);
    for (int k = 0; k < frame_skip; ++k) mj_step(m, d);
  }
  return NowSeconds() - start;
}

struct OverheadRow {
  double wrapper_sps = 0, raw_sps = 0, ratio = 0, ratio_min = 0, ratio_max = 0;
};

OverheadRow MeasureOverhead(const EnvOptions& options, const EnvBenchOptions& o) {
  Env env(options);
  std::vector<double> obs(env.obs_dim(ObsMode::kFull));
  // Calibrate the step count to the time budget.
  Workload probe = MakeWorkload(env, 200, o.seed);
  const double probe_s = TimeWrapper(env, probe, o.seed, obs);
  const int steps = std::max(500, static_cast<int>(200 * o.seconds / std::max(probe_s, 1e-6)));
  const Workload w = MakeWorkload(env, steps, o.seed);
  sim::UniqueMjData raw_data = sim::MakeMjData(env.model());
  std::vector<double> wrapper_s, raw_s, ratios;
  for (int r = 0; r < o.repeats; ++r) {
    // Alternate which side goes first.
    double a, b;
    if (r % 2 == 0) {
      a = TimeWrapper(env, w, o.seed, obs);
      b = TimeRaw(env.model(), raw_data.get(), env.timing().frame_skip, w);
    } else {
      b = TimeRaw(env.model(), raw_data.get(), env.timing().frame_skip, w);
      a = TimeWrapper(env, w, o.seed, obs);
    }
    wrapper_s.push_back(a);
    raw_s.push_back(b);
    ratios.push_back(b / a);  // (wrapper steps/s) / (raw steps/s)
  }
  OverheadRow row;
  row.wrapper_sps = steps / Median(wrapper_s);
  row.raw_sps = steps / Median(raw_s);
  row.ratio = Median(ratios);
  row.ratio_min = Min(ratios);
  row.ratio_max = Max(ratios);
  return row;
}

// Total env steps/s of a VecEnv with `threads` threads.
double VecStepsPerSecond(const EnvOptions& options, int num_envs, int threads, int rounds, uint64_t seed) {
  sim::VecEnv vec(options, num_envs, threads, /*auto_reset=*/true);
  vec.Reset(seed);
  const int nu = vec.action_dim();
  Rng rng(MixSeed(seed, 11));
  std::vector<double> actions(static_cast<size_t>(rounds) * num_envs * nu);
  for (double& a : actions) a = rng.Uniform(vec.env(0).action_low(0), vec.env(0).action_high(0));
  const double start = NowSeconds();
  for (int r = 0; r < rounds; ++r) vec.Step(&actions[static_cast<size_t>(r) * num_envs * nu], num_envs * nu);
  return static_cast<double>(rounds) * num_envs / (NowSeconds() - start);
}

std::vector<std::string> SelectedRobots(const std::string& list) {
  if (list.empty()) return sim::RobotNames();
  std::vector<std::string> out;
  std::stringstream ss(list);
  for (std::string r; std::getline(ss, r, ',');) {
    if (!r.empty()) out.push_back(r);
  }
  return out;
}

}  // namespace

int RunEnvBench(const EnvBenchOptions& o, std::ostream& out, std::ostream& log) {
  const std::vector<std::string> robots = SelectedRobots(o.robots);
  Table overhead({"robot", "protocol", "frame skip", "wrapper steps/s", "raw mj_step steps/s",
                  "ratio (median)", "ratio min..max"});
  double worst = 1e9;
  for (const auto& robot : robots) {
    for (Protocol protocol : {Protocol::kPaper, Protocol::kGym}) {
      EnvOptions options;
      options.robot = robot;
      options.protocol = protocol;
      log << "bench envs: " << robot << " " << EnumToString(protocol) << " ..." << std::endl;
      const OverheadRow row = MeasureOverhead(options, o);
      const Env probe(options);
      overhead.AddRow({robot, EnumToString(protocol), std::to_string(probe.timing().frame_skip),
                       Format("%.0f", row.wrapper_sps), Format("%.0f", row.raw_sps),
                       Format("%.3f", row.ratio), Format("%.3f..%.3f", row.ratio_min, row.ratio_max)});
      if (protocol == Protocol::kPaper) worst = std::min(worst, row.ratio);
    }
  }
  out << "## Environment wrapper vs raw mj_step (same model, same actions, same resets)\n\n"
      << overhead.ToMarkdown() << "\n";

  Table vec(
      {"robot", "copies", "1 thread steps/s", "2 threads steps/s", "speed-up (median)", "speed-up min..max"});
  double headline_speedup = 0.0;
  constexpr int kCopies = 16;
  for (const auto& robot : robots) {
    EnvOptions options;
    options.robot = robot;
    options.protocol = Protocol::kPaper;
    log << "bench envs: vectorised " << robot << " ..." << std::endl;
    // Calibrate rounds from a short single-thread run.
    const double sps = VecStepsPerSecond(options, kCopies, 1, 20, o.seed);
    const int rounds = std::max(20, static_cast<int>(sps * o.seconds / kCopies));
    std::vector<double> one, two, speedups;
    for (int r = 0; r < o.repeats; ++r) {
      const double a = VecStepsPerSecond(options, kCopies, 1, rounds, o.seed);
      const double b = VecStepsPerSecond(options, kCopies, 2, rounds, o.seed);
      one.push_back(a);
      two.push_back(b);
      speedups.push_back(b / a);
    }
    const double speedup = Median(speedups);
    if (robot == "hopper" || headline_speedup == 0.0) headline_speedup = speedup;
    vec.AddRow({robot, std::to_string(kCopies), Format("%.0f", Median(one)), Format("%.0f", Median(two)),
                Format("%.2f", speedup), Format("%.2f..%.2f", Min(speedups), Max(speedups))});
  }
  out << "## Vectorised runner, paper protocol: 2 threads vs 1\n\n" << vec.ToMarkdown() << "\n";
  out << Format("RESULT env_overhead_worst_ratio=%.3f vec_speedup_2t=%.2f\n", worst, headline_speedup);
  return 0;
}

}  // namespace copycat::bench
