#include "copycat/sim/ant.h"

#include <algorithm>

#include "copycat/common/check.h"

namespace copycat::sim {
namespace {
constexpr double kCtrlCostWeight = 0.5;
constexpr double kContactCostWeight = 5e-4;
constexpr double kHealthyReward = 1.0;

RobotSpec AntSpec() {
  RobotSpec s;
  s.name = "ant";
  s.model_file = "models/ant.xml";
  s.urdf_file = "models/urdf/ant.urdf";
  s.gym_frame_skip = 5;
  s.nq = 15;
  s.nv = 14;
  s.nu = 8;
  s.full_obs_dim = 13 + 14 + 14 * 6;
  s.positions_obs_dim = 13;
  s.uses_contact_forces = true;
  return s;
}
}  // namespace

AntTask::AntTask() : Task(AntSpec()) {}

void AntTask::Bind(const mjModel& m) {
  Task::Bind(m);
  torso_ = BodyId(m, "torso");
  COPYCAT_CHECK_ARG(m.nbody == 14, "ant: model has ", m.nbody, " bodies; expected 14");
}

void AntTask::ApplyResetNoise(const mjModel& m, mjData& d, Rng& rng) const {
  for (int i = 0; i < m.nq; ++i) d.qpos[i] += rng.Uniform(-0.1, 0.1);
  for (int i = 0; i < m.nv; ++i) d.qvel[i] += 0.1 * rng.Normal();
}

double AntTask::ForwardPosition(const mjModel&, const mjData& d) const { return d.xpos[3 * torso_]; }

double AntTask::BeforeStep(const mjModel& m, const mjData& d, const double*) const {
  return ForwardPosition(m, d);
}

double AntTask::Reward(const mjModel& m, const mjData& d, const double* action, double before,
                       double dt) const {
  const double forward = (d.xpos[3 * torso_] - before) / dt;
  double contact = 0.0;
  for (int i = 0; i < 6 * m.nbody; ++i) {
    const double f = std::clamp(d.cfrc_ext[i], -1.0, 1.0);
    contact += f * f;
  }
  return forward + kHealthyReward - kCtrlCostWeight * SumSquares(action, m.nu) - kContactCostWeight * contact;
}

bool AntTask::Healthy(const mjModel& m, const mjData& d) const {
  return AllFinite(d.qpos, m.nq) && AllFinite(d.qvel, m.nv) && d.qpos[2] >= 0.2 && d.qpos[2] <= 1.0;
}

void AntTask::FullObservation(const mjModel& m, const mjData& d, double* out) const {
  out = std::copy(d.qpos + 2, d.qpos + m.nq, out);
  out = std::copy(d.qvel, d.qvel + m.nv, out);
  CopyClipped(d.cfrc_ext, 6 * m.nbody, -1.0, 1.0, out);
}

void AntTask::PositionObservation(const mjModel& m, const mjData& d, double* out) const {
  std::copy(d.qpos + 2, d.qpos + m.nq, out);
}

}  // namespace copycat::sim
