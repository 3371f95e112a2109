#include "copycat/sim/generic_task.h"

#include <cmath>

#include "copycat/common/check.h"

namespace copycat::sim {
namespace {

int Id(const mjModel& m, mjtObj type, const std::string& name) { return mj_name2id(&m, type, name.c_str()); }

RobotSpec SpecOf(const RobotFile& r) {
  RobotSpec s;
  s.name = r.name;
  s.model_file = r.ModelPath();
  s.own_timing = true;
  s.gym_episode_steps = r.episode_steps;
  return s;
}

}  // namespace

GenericTask::GenericTask(RobotFile robot) : Task(SpecOf(robot)), robot_(std::move(robot)) {}

void GenericTask::Bind(const mjModel& m) {
  CheckRobotFile(robot_, m);  // names the file and key of anything this model lacks
  RobotSpec& s = mutable_spec();
  s.nq = m.nq;
  s.nv = m.nv;
  s.nu = m.nu;
  s.gym_frame_skip = static_cast<int>(std::llround(ControlPeriod(robot_, m) / m.opt.timestep));
  s.full_obs_dim = m.nq + m.nv;
  s.positions_obs_dim = static_cast<int>(robot_.observe.size() + robot_.observe_velocities.size());
  obs_qpos_.clear();
  obs_qvel_.clear();
  actuators_.clear();
  ranges_.clear();
  for (const auto& j : robot_.observe) obs_qpos_.push_back(m.jnt_qposadr[Id(m, mjOBJ_JOINT, j)]);
  for (const auto& j : robot_.observe_velocities) obs_qvel_.push_back(m.jnt_dofadr[Id(m, mjOBJ_JOINT, j)]);
  for (const auto& c : robot_.command) actuators_.push_back(Id(m, mjOBJ_ACTUATOR, c.actuator));
  const RobotTaskSpec& t = robot_.task;
  forward_body_ = t.forward_velocity.body.empty() ? -1 : Id(m, mjOBJ_BODY, t.forward_velocity.body);
  site_from_ = t.site_distance.from.empty() ? -1 : Id(m, mjOBJ_SITE, t.site_distance.from);
  site_to_ = t.site_distance.to.empty() ? -1 : Id(m, mjOBJ_SITE, t.site_distance.to);
  for (const auto& r : t.terminate_outside) {
    Range range;
    range.low = r.low;
    range.high = r.high;
    if (!r.body.empty()) {
      range.body = Id(m, mjOBJ_BODY, r.body);
    } else {
      range.qpos = m.jnt_qposadr[Id(m, mjOBJ_JOINT, r.joint)];
    }
    ranges_.push_back(range);
  }
}

void GenericTask::ApplyResetNoise(const mjModel& m, mjData& d, Rng& rng) const {
  const double s = robot_.reset_noise;
  for (int i = 0; i < m.nq; ++i) d.qpos[i] += rng.Uniform(-s, s);
  for (int i = 0; i < m.nv; ++i) d.qvel[i] += rng.Uniform(-s, s);
}

double GenericTask::ForwardPosition(const mjModel&, const mjData& d) const {
  return forward_body_ >= 0 ? d.xpos[3 * forward_body_] : std::nan("");
}

double GenericTask::BeforeStep(const mjModel& m, const mjData& d, const double*) const {
  return forward_body_ >= 0 ? ForwardPosition(m, d) : 0.0;
}

double GenericTask::Reward(const mjModel& m, const mjData& d, const double* action, double before,
                           double dt) const {
  const RobotTaskSpec& t = robot_.task;
  double r = 0;
  if (forward_body_ >= 0) r += t.forward_velocity.weight * (ForwardPosition(m, d) - before) / dt;
  if (site_from_ >= 0) {
    double sq = 0;
    for (int k = 0; k < 3; ++k) {
      const double diff = d.site_xpos[3 * site_from_ + k] - d.site_xpos[3 * site_to_ + k];
      sq += diff * diff;
    }
    r -= t.site_distance.weight * std::sqrt(sq);
  }
  if (t.control_cost != 0) r -= t.control_cost * SumSquares(action, CommandDim(m));
  if (t.alive_bonus != 0 && Healthy(m, d)) r += t.alive_bonus;
  return r;
}

bool GenericTask::Healthy(const mjModel&, const mjData& d) const {
  for (const Range& r : ranges_) {
    const double x = r.body >= 0 ? d.xpos[3 * r.body + 2] : d.qpos[r.qpos];
    if (!(x >= r.low && x <= r.high)) return false;
  }
  return true;
}

void GenericTask::FullObservation(const mjModel& m, const mjData& d, double* out) const {
  std::copy(d.qpos, d.qpos + m.nq, out);
  std::copy(d.qvel, d.qvel + m.nv, out + m.nq);
}

void GenericTask::PositionObservation(const mjModel&, const mjData& d, double* out) const {
  for (int a : obs_qpos_) *out++ = d.qpos[a];
  for (int a : obs_qvel_) *out++ = d.qvel[a];
}

int GenericTask::CommandDim(const mjModel&) const { return static_cast<int>(robot_.command.size()); }
double GenericTask::CommandLow(const mjModel&, int i) const { return robot_.command[i].low; }
double GenericTask::CommandHigh(const mjModel&, int i) const { return robot_.command[i].high; }

void GenericTask::ApplyCommand(const mjModel&, const double* command, mjData& d) const {
  for (size_t i = 0; i < actuators_.size(); ++i) d.ctrl[actuators_[i]] = command[i];
}

}  // namespace copycat::sim
