// The robot-specific part of an environment: reset noise, reward, termination and the two
// observation layouts, following gym's v2/v3 MuJoCo environments (see
// ../shared/reference/gym_mujoco_spec.md and docs/architecture.md). One Task subclass per
// robot, each header documenting its layouts.
#pragma once

#include <mujoco/mujoco.h>

#include <memory>
#include <string>
#include <vector>

#include "copycat/common/rng.h"

namespace copycat::sim {

struct RobotSpec {
  std::string name;        // "hopper"
  std::string model_file;  // relative to the package root: "models/hopper.xml"
  std::string urdf_file;   // "models/urdf/hopper.urdf"
  int gym_frame_skip = 1;
  int gym_episode_steps = 1000;
  int nq = 0, nv = 0, nu = 0;
  int full_obs_dim = 0;              // gym's observation, for the expert
  int positions_obs_dim = 0;         // the positional part only (DESIGN §5), for the learner
  bool uses_contact_forces = false;  // reads cfrc_ext (Ant, Humanoid)
  // A robot file's robot (sim/generic_task.h): its own control period and episode length,
  // whatever the protocol (gym_frame_skip and gym_episode_steps hold them), reward as is.
  bool own_timing = false;
};

class Task {
 public:
  explicit Task(RobotSpec spec) : spec_(std::move(spec)) {}
  virtual ~Task() = default;

  const RobotSpec& spec() const { return spec_; }

  // Checks that the compiled model has this robot's layout and caches body ids. Throws
  // InvalidArgument naming the mismatch (e.g. a user-supplied model of another robot).
  virtual void Bind(const mjModel& m);

  // Adds the reset noise to qpos/qvel (d has just been reset to qpos0, qvel = 0).
  virtual void ApplyResetNoise(const mjModel& m, mjData& d, Rng& rng) const = 0;

  // The quantity the reward needs from before the physics steps (forward position; for
  // Reacher the whole reward, which gym computes before stepping).
  virtual double BeforeStep(const mjModel& m, const mjData& d, const double* action) const = 0;

  // Unscaled reward of the step that just ran; dt = timestep * frame_skip.
  virtual double Reward(const mjModel& m, const mjData& d, const double* action, double before,
                        double dt) const = 0;

  // Where the robot is along its forward axis: what the forward reward differentiates (for
  // reporting speed). NaN for a robot that does not travel (Reacher).
  virtual double ForwardPosition(const mjModel& m, const mjData& d) const;

  // False ends the episode (gym's `done = not healthy`).
  virtual bool Healthy(const mjModel& m, const mjData& d) const = 0;

  virtual void FullObservation(const mjModel& m, const mjData& d, double* out) const = 0;
  virtual void PositionObservation(const mjModel& m, const mjData& d, double* out) const = 0;

  // The commands a policy sends and where they go. The six robots: every actuator, in the
  // model's order, limited by its ctrlrange, copied into ctrl as they are.
  virtual int CommandDim(const mjModel& m) const { return m.nu; }
  virtual double CommandLow(const mjModel& m, int i) const { return m.actuator_ctrlrange[2 * i]; }
  virtual double CommandHigh(const mjModel& m, int i) const { return m.actuator_ctrlrange[2 * i + 1]; }
  virtual void ApplyCommand(const mjModel& m, const double* command, mjData& d) const;

 protected:
  int BodyId(const mjModel& m, const char* name) const;
  // For a task whose sizes come from the model it binds to (the robot file's).
  RobotSpec& mutable_spec() { return spec_; }

 private:
  RobotSpec spec_;
};

// The six robots: "hopper", "walker2d", "half_cheetah", "ant", "humanoid", "reacher".
const std::vector<std::string>& RobotNames();

// Throws InvalidArgument listing the known robots for an unknown name.
std::unique_ptr<Task> MakeTask(const std::string& robot);
// The task of a robot file (sim/robot_file.h): a GenericTask (sim/generic_task.h).
std::unique_ptr<Task> MakeRobotFileTask(const std::string& robot_file);

// Helpers shared by the tasks.
double SumSquares(const double* x, int n);
bool AllFinite(const double* x, int n);
void CopyClipped(const double* x, int n, double low, double high, double* out);

}  // namespace copycat::sim
