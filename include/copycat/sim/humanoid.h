// Humanoid: a 3D biped on a free joint with 17 actuated hinges.
//
// qpos (24): [x, y, z, qw, qx, qy, qz, abdomen_z, abdomen_y, abdomen_x, right_hip_x,
//             right_hip_z, right_hip_y, right_knee, left_hip_x, left_hip_z, left_hip_y,
//             left_knee, right_shoulder1, right_shoulder2, right_elbow, left_shoulder1,
//             left_shoulder2, left_elbow]; qvel (23): linear (world), angular (local), hinges.
// ctrl (17): abdomen_y, abdomen_z, abdomen_x (y and z swapped w.r.t. qpos), then the qpos
//            order from right_hip_x on; range [-0.4, 0.4].
// full (376)     = [qpos[2:24] (22), qvel (23), cinert (14x10), cvel (14x6),
//                   qfrc_actuator (23), cfrc_ext (14x6, not clipped)], all read straight
//                   from mjData after stepping (world-body rows included).
// positions (22) = qpos[2:24]: torso height, orientation quaternion, 17 joint angles.
// reward = 1.25 (c_after - c_before) / dt + 5 - 0.1 |ctrl|^2 - min(5e-7 |cfrc_ext|^2, 10),
//          c = x of the mass-weighted mean of the body centres of mass (xipos).
// Healthy (v3): 1.0 < z < 2.0 (a NaN height terminates).
// Reset noise: U(-0.01, 0.01) on every qpos and qvel entry. gym frame skip 5.
#pragma once

#include "copycat/sim/task.h"

namespace copycat::sim {

class HumanoidTask : public Task {
 public:
  HumanoidTask();
  void ApplyResetNoise(const mjModel& m, mjData& d, Rng& rng) const override;
  double ForwardPosition(const mjModel& m, const mjData& d) const override;
  double BeforeStep(const mjModel& m, const mjData& d, const double* action) const override;
  double Reward(const mjModel& m, const mjData& d, const double* action, double before,
                double dt) const override;
  bool Healthy(const mjModel& m, const mjData& d) const override;
  void FullObservation(const mjModel& m, const mjData& d, double* out) const override;
  void PositionObservation(const mjModel& m, const mjData& d, double* out) const override;

  // x of the mass-weighted mean of the bodies' centres of mass.
  static double CenterOfMassX(const mjModel& m, const mjData& d);
};

}  // namespace copycat::sim
