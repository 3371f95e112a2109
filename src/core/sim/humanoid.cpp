#include "copycat/sim/humanoid.h"

#include <algorithm>

namespace copycat::sim {
namespace {
constexpr double kForwardWeight = 1.25;
constexpr double kHealthyReward = 5.0;
constexpr double kCtrlCostWeight = 0.1;
constexpr double kContactCostWeight = 5e-7;
constexpr double kContactCostMax = 10.0;

RobotSpec HumanoidSpec() {
  RobotSpec s;
  s.name = "humanoid";
  s.model_file = "models/humanoid.xml";
  s.urdf_file = "models/urdf/humanoid.urdf";
  s.gym_frame_skip = 5;
  s.nq = 24;
  s.nv = 23;
  s.nu = 17;
  s.full_obs_dim = 22 + 23 + 14 * 10 + 14 * 6 + 23 + 14 * 6;
  s.positions_obs_dim = 22;
  s.uses_contact_forces = true;
  return s;
}
}  // namespace

HumanoidTask::HumanoidTask() : Task(HumanoidSpec()) {}

double HumanoidTask::CenterOfMassX(const mjModel& m, const mjData& d) {
  double weighted = 0.0, mass = 0.0;
  for (int b = 0; b < m.nbody; ++b) {
    weighted += m.body_mass[b] * d.xipos[3 * b];
    mass += m.body_mass[b];
  }
  return weighted / mass;
}

void HumanoidTask::ApplyResetNoise(const mjModel& m, mjData& d, Rng& rng) const {
  for (int i = 0; i < m.nq; ++i) d.qpos[i] += rng.Uniform(-0.01, 0.01);
  for (int i = 0; i < m.nv; ++i) d.qvel[i] += rng.Uniform(-0.01, 0.01);
}

double HumanoidTask::ForwardPosition(const mjModel& m, const mjData& d) const { return CenterOfMassX(m, d); }

double HumanoidTask::BeforeStep(const mjModel& m, const mjData& d, const double*) const {
  return ForwardPosition(m, d);
}

double HumanoidTask::Reward(const mjModel& m, const mjData& d, const double*, double before,
                            double dt) const {
  const double forward = kForwardWeight * (CenterOfMassX(m, d) - before) / dt;
  const double ctrl = kCtrlCostWeight * SumSquares(d.ctrl, m.nu);
  const double contact = std::min(kContactCostWeight * SumSquares(d.cfrc_ext, 6 * m.nbody), kContactCostMax);
  return forward + kHealthyReward - ctrl - contact;
}

bool HumanoidTask::Healthy(const mjModel&, const mjData& d) const {
  return d.qpos[2] > 1.0 && d.qpos[2] < 2.0;
}

void HumanoidTask::FullObservation(const mjModel& m, const mjData& d, double* out) const {
  out = std::copy(d.qpos + 2, d.qpos + m.nq, out);
  out = std::copy(d.qvel, d.qvel + m.nv, out);
  out = std::copy(d.cinert, d.cinert + 10 * m.nbody, out);
  out = std::copy(d.cvel, d.cvel + 6 * m.nbody, out);
  out = std::copy(d.qfrc_actuator, d.qfrc_actuator + m.nv, out);
  std::copy(d.cfrc_ext, d.cfrc_ext + 6 * m.nbody, out);
}

void HumanoidTask::PositionObservation(const mjModel& m, const mjData& d, double* out) const {
  std::copy(d.qpos + 2, d.qpos + m.nq, out);
}

}  // namespace copycat::sim
