#include "copycat/eval/tracking.h"

#include <algorithm>
#include <cmath>
#include <functional>
#include <memory>
#include <sstream>

#include "copycat/common/check.h"
#include "copycat/il/policy.h"
#include "copycat/sim/env.h"
#include "copycat/sim/mujoco_handle.h"
#include "copycat/sim/robot_file.h"

namespace copycat::eval {
namespace {

// Starts `env` at the demonstration's first full state ([qpos, qvel]).
void StartAt(sim::Env& env, const data::Episode& ep) {
  env.Reset(0);
  const mjModel& m = *env.model();
  mjData* d = env.mutable_data();
  for (int i = 0; i < m.nq; ++i) d->qpos[i] = ep.full(i, 0);
  for (int i = 0; i < m.nv; ++i) d->qvel[i] = ep.full(m.nq + i, 0);
  mj_forward(&m, d);
}

// Rolls `act` out from the demonstration's start and returns the RMSE of the observation
// against the demonstration's, over the ticks run (*ticks).
double Rollout(sim::Env& env, const data::Episode& ep, int max_ticks,
               const std::function<void(int tick, double* action)>& act, int* ticks, bool* terminated,
               double* episode_return = nullptr) {
  StartAt(env, ep);
  const int np = env.obs_dim(sim::ObsMode::kPositions), nu = env.action_dim();
  std::vector<double> obs(static_cast<size_t>(np)), u(static_cast<size_t>(nu));
  double sum = 0;
  int k = 0;
  *terminated = false;
  const int horizon = std::min(ep.length(), max_ticks);
  for (; k < horizon; ++k) {
    env.Observe(sim::ObsMode::kPositions, obs.data());
    for (int i = 0; i < np; ++i) {
      const double e = obs[static_cast<size_t>(i)] - ep.positions(i, k);
      sum += e * e;
    }
    if (k + 1 == horizon) {
      ++k;
      break;
    }
    act(k, u.data());
    const sim::StepResult r = env.Step(u.data(), nu);
    if (episode_return != nullptr) *episode_return += r.reward;
    if (r.done()) {
      *terminated = r.terminated;
      ++k;
      break;
    }
  }
  *ticks = k;
  return std::sqrt(sum / (static_cast<double>(k) * np));
}

}  // namespace

TrackingResult EvaluateTracking(const data::DemoSet& demos, const std::vector<int>& which, il::Policy& policy,
                                bool record) {
  COPYCAT_CHECK_ARG(!demos.env.robot_file.empty(), "tracking: the demonstrations are of '", demos.env.robot,
                    "', not of a robot file (closed-loop tracking needs a recording's initial states)");
  COPYCAT_CHECK_ARG(!which.empty(), "tracking: no demonstration to run from");
  sim::Env env(demos.env);
  const il::PolicyInfo& info = policy.info();
  COPYCAT_CHECK_ARG(info.robot == env.spec().name, "tracking: the policy is for '", info.robot,
                    "', the demonstrations for '", env.spec().name, "'");
  COPYCAT_CHECK_ARG(info.obs_dim == env.obs_dim(sim::ObsMode::kPositions) && info.act_dim == env.action_dim(),
                    "tracking: the policy observes ", info.obs_dim, " and commands ", info.act_dim, "; '",
                    env.spec().name, "' observes ", env.obs_dim(sim::ObsMode::kPositions), " and commands ",
                    env.action_dim());
  const int nf = env.obs_dim(sim::ObsMode::kFull);
  TrackingResult out;
  out.max_ticks = env.timing().max_episode_steps;
  std::unique_ptr<sim::Actor> actor = il::MakePolicyActor(policy);
  for (int d : which) {
    COPYCAT_CHECK_ARG(d >= 0 && d < static_cast<int>(demos.episodes.size()), "tracking: demonstration ", d,
                      " of ", demos.episodes.size());
    const data::Episode& ep = demos.episodes[static_cast<size_t>(d)];
    COPYCAT_CHECK_ARG(ep.full.rows() == nf && ep.length() >= 1, "tracking: demonstration ", d, " has ",
                      ep.full.rows(), " full-state values; '", env.spec().name, "' has ", nf);
    TrackingEpisode t;
    t.demo = d;
    int ticks = 0;
    bool terminated = false;
    const int nu = env.action_dim();
    t.zero_rmse = Rollout(
        env, ep, out.max_ticks, [&](int, double* u) { std::fill(u, u + nu, 0.0); }, &ticks, &terminated);
    t.replay_rmse = Rollout(
        env, ep, out.max_ticks,
        [&](int k, double* u) {
          for (int i = 0; i < nu; ++i) u[i] = ep.actions(i, k);
        },
        &ticks, &terminated);
    bool begun = false;
    const int np = env.obs_dim(sim::ObsMode::kPositions);
    if (record) {
      t.observations.setZero(np, ep.length());
      t.actions.setZero(nu, ep.length());
    }
    t.policy_rmse = Rollout(
        env, ep, out.max_ticks,
        [&](int k, double* u) {
          if (!begun) {
            actor->BeginEpisode(env);
            begun = true;
          }
          actor->Act(env, u);
          if (record) {
            env.Observe(sim::ObsMode::kPositions, t.observations.col(k).data());
            for (int i = 0; i < nu; ++i) t.actions(i, k) = u[i];
          }
        },
        &t.ticks, &t.policy_terminated, &t.policy_return);
    if (record) {
      t.observations.conservativeResize(np, t.ticks);
      t.actions.conservativeResize(nu, t.ticks);
    }
    out.episodes.push_back(t);
  }
  for (const TrackingEpisode& t : out.episodes) {
    out.policy_rmse += t.policy_rmse / static_cast<double>(out.episodes.size());
    out.zero_rmse += t.zero_rmse / static_cast<double>(out.episodes.size());
    out.replay_rmse += t.replay_rmse / static_cast<double>(out.episodes.size());
    out.policy_return += t.policy_return / static_cast<double>(out.episodes.size());
  }
  out.has_task = sim::LoadRobotFile(demos.env.robot_file).has_task();
  return out;
}

std::string TrackingTraceCsv(const data::DemoSet& demos, const TrackingResult& result) {
  std::ostringstream os;
  os.precision(9);
  if (result.episodes.empty()) return "";
  const int np = static_cast<int>(result.episodes[0].observations.rows());
  const int nu = static_cast<int>(result.episodes[0].actions.rows());
  os << "demo,tick";
  for (int i = 0; i < np; ++i) os << ",obs_" << i;
  for (int i = 0; i < np; ++i) os << ",demo_obs_" << i;
  for (int i = 0; i < nu; ++i) os << ",act_" << i;
  for (int i = 0; i < nu; ++i) os << ",demo_act_" << i;
  os << "\n";
  for (const TrackingEpisode& t : result.episodes) {
    const data::Episode& ep = demos.episodes[static_cast<size_t>(t.demo)];
    for (int k = 0; k < t.observations.cols(); ++k) {
      os << t.demo << "," << k;
      for (int i = 0; i < np; ++i) os << "," << t.observations(i, k);
      for (int i = 0; i < np; ++i) os << "," << ep.positions(i, k);
      for (int i = 0; i < nu; ++i) os << "," << t.actions(i, k);
      for (int i = 0; i < nu; ++i) os << "," << ep.actions(i, k);
      os << "\n";
    }
  }
  return os.str();
}

}  // namespace copycat::eval
