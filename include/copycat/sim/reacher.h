// Reacher: a two-link planar arm and a target on two slide joints.
//
// qpos (4): [joint0 (shoulder, unlimited), joint1 (elbow, ±3 rad), target_x, target_y]
//           (target slides have ref = rest position, so qpos[2:4] are the target's world x, y)
// ctrl (2): joint0, joint1, gear 200, range [-1, 1].
// full (11)     = [cos q0, cos q1, sin q0, sin q1, target_x, target_y, qvel[0], qvel[1],
//                  xpos(fingertip) - xpos(target) (3)]
// positions (9) = full without the two joint velocities: full[0:6] + full[8:11].
// reward = -|xpos(fingertip) - xpos(target)| - |a|^2, computed BEFORE the physics steps from
//          the current mjData (as gym does). Never terminates; gym's episode is 50 steps.
// Reset: qpos = qpos0 + U(-0.1, 0.1); goal ~ U(-0.2, 0.2)^2 redrawn until |goal| < 0.2,
//        written to qpos[2:4]; qvel = U(-0.005, 0.005) with qvel[2:4] = 0. gym frame skip 2.
#pragma once

#include "copycat/sim/task.h"

namespace copycat::sim {

class ReacherTask : public Task {
 public:
  ReacherTask();
  void Bind(const mjModel& m) override;
  void ApplyResetNoise(const mjModel& m, mjData& d, Rng& rng) const override;
  double BeforeStep(const mjModel& m, const mjData& d, const double* action) const override;
  double Reward(const mjModel& m, const mjData& d, const double* action, double before,
                double dt) const override;
  bool Healthy(const mjModel&, const mjData&) const override { return true; }
  void FullObservation(const mjModel& m, const mjData& d, double* out) const override;
  void PositionObservation(const mjModel& m, const mjData& d, double* out) const override;

 private:
  int fingertip_ = -1;
  int target_ = -1;
};

}  // namespace copycat::sim
