#include "copycat/data/recording.h"

#include <algorithm>
#include <cmath>

#include "copycat/common/check.h"
#include "copycat/sim/env.h"

namespace copycat::data {

JointStateDecoder::JointStateDecoder(const sim::RobotFile& robot, const mjModel& m) : nv_(m.nv) {
  sim::CheckRobotFile(robot, m);
  qpos0_.assign(m.qpos0, m.qpos0 + m.nq);
  for (int j = 0; j < m.njnt; ++j) {
    if (m.jnt_type[j] != mjJNT_HINGE && m.jnt_type[j] != mjJNT_SLIDE) continue;
    const char* name = mj_id2name(&m, mjOBJ_JOINT, j);
    if (name == nullptr) continue;
    joints_.push_back({name, m.jnt_qposadr[j], m.jnt_dofadr[j]});
  }
  auto find = [&](const std::string& name) {
    for (const Joint& j : joints_)
      if (j.name == name) return j;
    // CheckRobotFile has named an observed joint the model lacks; one of another type:
    throw InvalidArgument(StrCat("robot '", robot.name, "': joint '", name,
                                 "' is not a hinge or slide joint, which is all a JointState can carry"));
  };
  for (const auto& n : robot.observe) observe_.push_back(find(n));
  for (const auto& n : robot.observe_velocities) observe_velocities_.push_back(find(n));
}

JointStateDecoder::Result JointStateDecoder::Decode(const std::vector<std::string>& names,
                                                    const std::vector<double>& positions,
                                                    const std::vector<double>& velocities, double* out,
                                                    std::string* why) const {
  auto index = [&](const std::string& joint) -> int {
    const auto it = std::find(names.begin(), names.end(), joint);
    return it == names.end() ? -1 : static_cast<int>(it - names.begin());
  };
  bool any = false;
  for (const Joint& j : observe_) any = any || index(j.name) >= 0;
  for (const Joint& j : observe_velocities_) any = any || index(j.name) >= 0;
  if (!any) return Result::kIgnored;
  if (positions.size() != names.size()) {
    *why = StrCat(names.size(), " names and ", positions.size(), " positions");
    return Result::kBad;
  }
  if (!velocities.empty() && velocities.size() != names.size()) {
    *why = StrCat(names.size(), " names and ", velocities.size(), " velocities");
    return Result::kBad;
  }
  double* obs = out;
  double* qpos = out + obs_dim();
  double* qvel = qpos + qpos0_.size();
  int k = 0;
  for (const Joint& j : observe_) {
    const int i = index(j.name);
    if (i < 0) {
      *why = StrCat("no observed joint '", j.name, "'");
      return Result::kBad;
    }
    if (!std::isfinite(positions[i])) {
      *why = StrCat("joint '", j.name, "' has position ", positions[i]);
      return Result::kBad;
    }
    obs[k++] = positions[i];
  }
  for (const Joint& j : observe_velocities_) {
    const int i = index(j.name);
    if (i < 0 || velocities.empty()) {
      *why = StrCat("no velocity of observed joint '", j.name, "'");
      return Result::kBad;
    }
    if (!std::isfinite(velocities[i])) {
      *why = StrCat("joint '", j.name, "' has velocity ", velocities[i]);
      return Result::kBad;
    }
    obs[k++] = velocities[i];
  }
  std::copy(qpos0_.begin(), qpos0_.end(), qpos);
  std::fill(qvel, qvel + nv_, 0.0);
  for (const Joint& j : joints_) {
    const int i = index(j.name);
    if (i < 0) continue;
    if (std::isfinite(positions[i])) qpos[j.qpos] = positions[i];
    if (!velocities.empty() && std::isfinite(velocities[i])) qvel[j.qvel] = velocities[i];
  }
  return Result::kGood;
}

DemoSet MakeRecordedDemos(const std::vector<AlignedEpisode>& episodes, const sim::EnvOptions& env,
                          int obs_dim, const std::string& provenance_yaml, int64_t* out_of_limits) {
  const sim::Env probe(env);
  const int np = probe.obs_dim(sim::ObsMode::kPositions), nf = probe.obs_dim(sim::ObsMode::kFull);
  const int nu = probe.action_dim();
  COPYCAT_CHECK_ARG(obs_dim == np, "recorded demos: ", obs_dim, " observed values; the robot observes ", np);
  DemoSet set;
  set.env = probe.options();  // its robot: the robot file's name
  set.rewards_known = false;
  set.provenance = provenance_yaml;
  int64_t outside = 0;
  for (const AlignedEpisode& a : episodes) {
    COPYCAT_CHECK_ARG(a.state.rows() == np + nf && a.command.rows() == nu, "recorded demos: an episode of ",
                      a.state.rows(), " state and ", a.command.rows(), " command rows; expected ", np + nf,
                      " and ", nu);
    Episode ep;
    ep.positions = a.state.topRows(np);
    ep.full = a.state.bottomRows(nf);
    ep.actions = a.command;
    ep.rewards.setZero(a.command.cols());
    ep.terminated = false;
    for (int t = 0; t < ep.length(); ++t) {
      for (int i = 0; i < nu; ++i) {
        const double u = ep.actions(i, t);
        outside += u < probe.action_low(i) || u > probe.action_high(i);
      }
    }
    set.episodes.push_back(std::move(ep));
  }
  if (out_of_limits != nullptr) *out_of_limits = outside;
  return set;
}

}  // namespace copycat::data
