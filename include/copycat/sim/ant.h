// Ant: a quadruped on a free joint.
//
// qpos (15): [x, y, z, qw, qx, qy, qz, hip_1, ankle_1, hip_2, ankle_2, hip_3, ankle_3,
//             hip_4, ankle_4]; qvel (14): linear (world), angular (local), 8 hinge rates.
// ctrl (8): hip_4, ankle_4, hip_1, ankle_1, hip_2, ankle_2, hip_3, ankle_3 (not the qpos
//           order), gear 150, range [-1, 1].
// full (111)     = [qpos[2:15] (13), qvel (14), clip(cfrc_ext, ±1) over 14 bodies x 6 (84)]
// positions (13) = qpos[2:15]: torso height, orientation quaternion, 8 leg angles.
// reward = (torso_x_after - torso_x_before) / dt + 1 - 0.5 |a|^2
//          - 5e-4 * sum(clip(cfrc_ext, ±1)^2); torso_x = d->xpos of body "torso", read
//          straight after mj_step without a new forward pass (as gym does).
// Healthy: [qpos, qvel] all finite and 0.2 <= z <= 1.0.
// Reset noise: U(-0.1, 0.1) on all 15 qpos (quaternion not renormalised), 0.1 N(0,1) on qvel.
// gym frame skip 5. cfrc_ext is zero unless EnvOptions::contact_forces computes it.
#pragma once

#include "copycat/sim/task.h"

namespace copycat::sim {

class AntTask : public Task {
 public:
  AntTask();
  void Bind(const mjModel& m) override;
  void ApplyResetNoise(const mjModel& m, mjData& d, Rng& rng) const override;
  double ForwardPosition(const mjModel& m, const mjData& d) const override;
  double BeforeStep(const mjModel& m, const mjData& d, const double* action) const override;
  double Reward(const mjModel& m, const mjData& d, const double* action, double before,
                double dt) const override;
  bool Healthy(const mjModel& m, const mjData& d) const override;
  void FullObservation(const mjModel& m, const mjData& d, double* out) const override;
  void PositionObservation(const mjModel& m, const mjData& d, double* out) const override;

 private:
  int torso_ = -1;
};

}  // namespace copycat::sim
