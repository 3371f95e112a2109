// Hopper, Walker2d and HalfCheetah: planar robots on three root joints
// (rootx slide, rootz slide, rooty hinge) followed by the leg hinges.
//
// Common layout (nq = nv = 3 + number of leg joints):
//   full observation      = [qpos[1:nq], qvel[0:nv]]   (qvel clipped to [-10, 10] on Hopper
//                                                       and Walker2d, unclipped on HalfCheetah)
//   positions observation = qpos[1:nq]                 (torso height, pitch, leg angles)
//   reward = forward_weight * (x_after - x_before) / dt + alive_bonus - ctrl_weight * |a|^2,
//            x = qpos[0] (exact: no derived quantity involved)
#pragma once

#include "copycat/sim/task.h"

namespace copycat::sim {

struct PlanarParams {
  bool clip_velocity = true;
  double alive_bonus = 1.0;
  double ctrl_cost_weight = 1e-3;
  // Reset noise: uniform(-s, s) on qpos; on qvel uniform(-s, s) or s_v * N(0, 1).
  double qpos_noise = 5e-3;
  double qvel_noise = 5e-3;
  bool gaussian_qvel_noise = false;
};

class PlanarTask : public Task {
 public:
  PlanarTask(RobotSpec spec, PlanarParams params) : Task(std::move(spec)), params_(params) {}

  void ApplyResetNoise(const mjModel& m, mjData& d, Rng& rng) const override;
  double ForwardPosition(const mjModel& m, const mjData& d) const override;
  double BeforeStep(const mjModel& m, const mjData& d, const double* action) const override;
  double Reward(const mjModel& m, const mjData& d, const double* action, double before,
                double dt) const override;
  void FullObservation(const mjModel& m, const mjData& d, double* out) const override;
  void PositionObservation(const mjModel& m, const mjData& d, double* out) const override;

  const PlanarParams& params() const { return params_; }

 private:
  PlanarParams params_;
};

// Hopper: qpos = [rootx, rootz (absolute height, 1.25 at rest), rooty (pitch),
//                 thigh, leg, foot]; ctrl = [thigh, leg, foot] in [-1, 1], gear 200.
// full (11) = [z, pitch, thigh, leg, foot, clip(qvel[0:6], ±10)]; positions (5) = qpos[1:6].
// Healthy: every entry of [qpos[2:], qvel] finite and in (-100, 100), z > 0.7, |pitch| < 0.2.
// Reset noise: U(-5e-3, 5e-3) on every qpos and qvel entry. gym frame skip 4.
class HopperTask : public PlanarTask {
 public:
  HopperTask();
  bool Healthy(const mjModel& m, const mjData& d) const override;
};

// Walker2d: qpos = [rootx, rootz (absolute, 1.25), rooty, thigh, leg, foot (right),
//                   thigh_left, leg_left, foot_left]; ctrl = the six leg joints, gear 100.
// full (17) = [qpos[1:9], clip(qvel[0:9], ±10)]; positions (8) = qpos[1:9].
// Healthy: 0.8 < z < 2.0 and -1 < pitch < 1 (NaN fails). Noise as Hopper. gym frame skip 4.
class Walker2dTask : public PlanarTask {
 public:
  Walker2dTask();
  bool Healthy(const mjModel& m, const mjData& d) const override;
};

// HalfCheetah: qpos = [rootx, rootz (offset from 0.7 m), rooty, bthigh, bshin, bfoot,
//                      fthigh, fshin, ffoot]; ctrl = the six leg joints (gears 120 90 60 120 60 30).
// full (17) = [qpos[1:9], qvel[0:9]] (no clipping); positions (8) = qpos[1:9].
// reward = dx/dt - 0.1 |a|^2 (no alive bonus). Never terminates.
// Reset noise: U(-0.1, 0.1) on qpos, 0.1 * N(0, 1) on qvel. gym frame skip 5.
class HalfCheetahTask : public PlanarTask {
 public:
  HalfCheetahTask();
  bool Healthy(const mjModel&, const mjData&) const override { return true; }
};

}  // namespace copycat::sim
