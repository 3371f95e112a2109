#include "copycat/sim/reacher.h"

#include <algorithm>
#include <cmath>

namespace copycat::sim {
namespace {
RobotSpec ReacherSpec() {
  RobotSpec s;
  s.name = "reacher";
  s.model_file = "models/reacher.xml";
  s.urdf_file = "models/urdf/reacher.urdf";
  s.gym_frame_skip = 2;
  s.gym_episode_steps = 50;
  s.nq = 4;
  s.nv = 4;
  s.nu = 2;
  s.full_obs_dim = 11;
  s.positions_obs_dim = 9;
  return s;
}
}  // namespace

ReacherTask::ReacherTask() : Task(ReacherSpec()) {}

void ReacherTask::Bind(const mjModel& m) {
  Task::Bind(m);
  fingertip_ = BodyId(m, "fingertip");
  target_ = BodyId(m, "target");
}

void ReacherTask::ApplyResetNoise(const mjModel&, mjData& d, Rng& rng) const {
  for (int i = 0; i < 4; ++i) d.qpos[i] += rng.Uniform(-0.1, 0.1);
  double gx, gy;
  do {
    gx = rng.Uniform(-0.2, 0.2);
    gy = rng.Uniform(-0.2, 0.2);
  } while (std::sqrt(gx * gx + gy * gy) >= 0.2);
  d.qpos[2] = gx;
  d.qpos[3] = gy;
  for (int i = 0; i < 4; ++i) d.qvel[i] += rng.Uniform(-0.005, 0.005);
  d.qvel[2] = 0.0;
  d.qvel[3] = 0.0;
}

double ReacherTask::BeforeStep(const mjModel& m, const mjData& d, const double* action) const {
  const double* f = d.xpos + 3 * fingertip_;
  const double* t = d.xpos + 3 * target_;
  const double dx = f[0] - t[0], dy = f[1] - t[1], dz = f[2] - t[2];
  return -std::sqrt(dx * dx + dy * dy + dz * dz) - SumSquares(action, m.nu);
}

double ReacherTask::Reward(const mjModel&, const mjData&, const double*, double before, double) const {
  return before;
}

void ReacherTask::FullObservation(const mjModel&, const mjData& d, double* out) const {
  out[0] = std::cos(d.qpos[0]);
  out[1] = std::cos(d.qpos[1]);
  out[2] = std::sin(d.qpos[0]);
  out[3] = std::sin(d.qpos[1]);
  out[4] = d.qpos[2];
  out[5] = d.qpos[3];
  out[6] = d.qvel[0];
  out[7] = d.qvel[1];
  for (int k = 0; k < 3; ++k) out[8 + k] = d.xpos[3 * fingertip_ + k] - d.xpos[3 * target_ + k];
}

void ReacherTask::PositionObservation(const mjModel& m, const mjData& d, double* out) const {
  double full[11];
  FullObservation(m, d, full);
  std::copy(full, full + 6, out);
  std::copy(full + 8, full + 11, out + 6);
}

}  // namespace copycat::sim
