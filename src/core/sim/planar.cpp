#include "copycat/sim/planar.h"

#include <algorithm>
#include <cmath>

namespace copycat::sim {
namespace {

RobotSpec PlanarSpec(const char* name, int legs, int gym_skip) {
  RobotSpec s;
  s.name = name;
  s.model_file = std::string("models/") + name + ".xml";
  s.urdf_file = std::string("models/urdf/") + name + ".urdf";
  s.gym_frame_skip = gym_skip;
  s.gym_episode_steps = 1000;
  s.nq = s.nv = 3 + legs;
  s.nu = legs;
  s.full_obs_dim = (s.nq - 1) + s.nv;
  s.positions_obs_dim = s.nq - 1;
  return s;
}

}  // namespace

void PlanarTask::ApplyResetNoise(const mjModel& m, mjData& d, Rng& rng) const {
  for (int i = 0; i < m.nq; ++i) d.qpos[i] += rng.Uniform(-params_.qpos_noise, params_.qpos_noise);
  for (int i = 0; i < m.nv; ++i) {
    d.qvel[i] += params_.gaussian_qvel_noise ? params_.qvel_noise * rng.Normal()
                                             : rng.Uniform(-params_.qvel_noise, params_.qvel_noise);
  }
}

double PlanarTask::ForwardPosition(const mjModel&, const mjData& d) const { return d.qpos[0]; }

double PlanarTask::BeforeStep(const mjModel& m, const mjData& d, const double*) const {
  return ForwardPosition(m, d);
}

double PlanarTask::Reward(const mjModel& m, const mjData& d, const double* action, double before,
                          double dt) const {
  const double forward = (d.qpos[0] - before) / dt;
  return forward + params_.alive_bonus - params_.ctrl_cost_weight * SumSquares(action, m.nu);
}

void PlanarTask::FullObservation(const mjModel& m, const mjData& d, double* out) const {
  std::copy(d.qpos + 1, d.qpos + m.nq, out);
  double* vel = out + (m.nq - 1);
  if (params_.clip_velocity) {
    CopyClipped(d.qvel, m.nv, -10.0, 10.0, vel);
  } else {
    std::copy(d.qvel, d.qvel + m.nv, vel);
  }
}

void PlanarTask::PositionObservation(const mjModel& m, const mjData& d, double* out) const {
  std::copy(d.qpos + 1, d.qpos + m.nq, out);
}

HopperTask::HopperTask() : PlanarTask(PlanarSpec("hopper", 3, 4), PlanarParams{}) {}

bool HopperTask::Healthy(const mjModel& m, const mjData& d) const {
  for (int i = 2; i < m.nq; ++i) {
    if (!(std::abs(d.qpos[i]) < 100.0)) return false;  // also rejects NaN
  }
  for (int i = 0; i < m.nv; ++i) {
    if (!(std::abs(d.qvel[i]) < 100.0)) return false;
  }
  return d.qpos[1] > 0.7 && std::abs(d.qpos[2]) < 0.2;
}

Walker2dTask::Walker2dTask() : PlanarTask(PlanarSpec("walker2d", 6, 4), PlanarParams{}) {}

bool Walker2dTask::Healthy(const mjModel&, const mjData& d) const {
  const double z = d.qpos[1], pitch = d.qpos[2];
  return z > 0.8 && z < 2.0 && pitch > -1.0 && pitch < 1.0;
}

HalfCheetahTask::HalfCheetahTask()
    : PlanarTask(PlanarSpec("half_cheetah", 6, 5),
                 PlanarParams{/*clip_velocity=*/false, /*alive_bonus=*/0.0,
                              /*ctrl_cost_weight=*/0.1, /*qpos_noise=*/0.1,
                              /*qvel_noise=*/0.1, /*gaussian_qvel_noise=*/true}) {}

}  // namespace copycat::sim
