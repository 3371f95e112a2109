// The robot of a robot file (sim/robot_file.h) as a Task beside the six gym robots: what the
// file says, resolved against the compiled model when the environment binds it.
//
//   positions observation = qpos of `observe` (one per hinge/slide joint), then qvel of
//                           `observe_velocities`, in the file's order
//   full observation      = [qpos, qvel], all of them (what a simulated expert acts on)
//   command               = one number per `command` entry, in the file's order, limited to its
//                           [low, high]; written into that actuator's ctrl (the others stay 0)
//   reset noise           = uniform in +-reset_noise on every qpos and qvel
//   reward (with a task)  = forward_velocity.weight * (x_after - x_before) / dt of its body
//                         - site_distance.weight * |p_from - p_to| after the step
//                         - control_cost * |command|^2 + alive_bonus
//   termination           = a body's height or a joint's position outside its range
// Timing is the file's own (RobotSpec::own_timing): frame skip control_period_s / timestep,
// episode_steps, reward unscaled, under either protocol.
#pragma once

#include <string>
#include <vector>

#include "copycat/sim/robot_file.h"
#include "copycat/sim/task.h"

namespace copycat::sim {

class GenericTask : public Task {
 public:
  // `robot` as LoadRobotFile returns it.
  explicit GenericTask(RobotFile robot);

  const RobotFile& robot_file() const { return robot_; }

  void Bind(const mjModel& m) override;
  void ApplyResetNoise(const mjModel& m, mjData& d, Rng& rng) const override;
  double ForwardPosition(const mjModel& m, const mjData& d) const override;
  double BeforeStep(const mjModel& m, const mjData& d, const double* action) const override;
  double Reward(const mjModel& m, const mjData& d, const double* action, double before,
                double dt) const override;
  bool Healthy(const mjModel& m, const mjData& d) const override;
  void FullObservation(const mjModel& m, const mjData& d, double* out) const override;
  void PositionObservation(const mjModel& m, const mjData& d, double* out) const override;
  int CommandDim(const mjModel& m) const override;
  double CommandLow(const mjModel& m, int i) const override;
  double CommandHigh(const mjModel& m, int i) const override;
  void ApplyCommand(const mjModel& m, const double* command, mjData& d) const override;

 private:
  RobotFile robot_;
  // Resolved at Bind: qpos/qvel addresses, actuator ids, the task's body, sites and ranges.
  std::vector<int> obs_qpos_, obs_qvel_, actuators_;
  int forward_body_ = -1, site_from_ = -1, site_to_ = -1;
  struct Range {
    int body = -1, qpos = -1;
    double low, high;
  };
  std::vector<Range> ranges_;
};

}  // namespace copycat::sim
