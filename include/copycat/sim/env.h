// One simulated robot: a MuJoCo model + data, a Task and a protocol.
//
// Protocols (DESIGN §5):
//   gym   - the robot's gym frame skip, gym's episode limit (1000; Reacher 50), reward as is.
//   paper - frame skip 1, limit 500 x gym skip, reward / gym skip (returns comparable to the
//           paper's tables).
// frame_skip and max_episode_steps can also be set on their own (0 = the protocol's).
//
// Step() follows gym's MujocoEnv: the action goes into ctrl unclipped (MuJoCo clamps it to
// ctrlrange internally; control costs use the raw action) unless clip_actions is set.
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "copycat/common/options.h"
#include "copycat/common/rng.h"
#include "copycat/sim/mujoco_handle.h"
#include "copycat/sim/task.h"

namespace copycat::sim {

enum class Protocol { kGym, kPaper };
enum class ObsMode { kFull, kPositions };
// How cfrc_ext (Ant and Humanoid observations and contact costs) is computed:
//   mujoco150 - mj_rnePostConstraint after the last physics step of every env step (and
//               after reset), the MuJoCo 1.50 semantics the paper's code ran with;
//   zero      - not computed, so it stays 0, as under mujoco-py >= 2.0.
enum class ContactForces { kMujoco150, kZero };

}  // namespace copycat::sim

namespace copycat {
template <>
struct EnumNames<sim::Protocol> {
  static constexpr std::pair<sim::Protocol, const char*> kValues[] = {{sim::Protocol::kGym, "gym"},
                                                                      {sim::Protocol::kPaper, "paper"}};
};
template <>
struct EnumNames<sim::ObsMode> {
  static constexpr std::pair<sim::ObsMode, const char*> kValues[] = {{sim::ObsMode::kFull, "full"},
                                                                     {sim::ObsMode::kPositions, "positions"}};
};
template <>
struct EnumNames<sim::ContactForces> {
  static constexpr std::pair<sim::ContactForces, const char*> kValues[] = {
      {sim::ContactForces::kMujoco150, "mujoco150"}, {sim::ContactForces::kZero, "zero"}};
};
}  // namespace copycat

namespace copycat::sim {

struct EnvOptions {
  std::string robot = "hopper";
  Protocol protocol = Protocol::kPaper;
  int frame_skip = 0;         // 0: gym -> the robot's gym skip, paper -> 1
  int max_episode_steps = 0;  // 0: gym -> 1000 (Reacher 50), paper -> 500 x gym skip
  ContactForces contact_forces = ContactForces::kMujoco150;
  bool clip_actions = false;  // clip to ctrlrange before the step (costs then use the clipped action)
  std::string model_path;     // empty: the package's models/<robot>.xml
  // A robot file (sim/robot_file.h) instead of one of the six robots: its robot, model, timing
  // and task (sim/generic_task.h); `robot` and `model_path` are then not used.
  std::string robot_file;

  template <typename Self, typename V>
  static void Fields(Self& self, V& v) {
    v("robot", self.robot);
    v("protocol", self.protocol);
    v("frame_skip", self.frame_skip);
    v("max_episode_steps", self.max_episode_steps);
    v("contact_forces", self.contact_forces);
    v("clip_actions", self.clip_actions);
    v("model_path", self.model_path);
    v("robot_file", self.robot_file);
  }
  void Validate() const;
};

struct StepResult {
  double reward = 0.0;
  bool terminated = false;  // the robot's termination rule fired
  bool truncated = false;   // the episode limit was reached (or the physics went unstable)
  bool unstable = false;    // MuJoCo reported bad qacc/qpos/qvel and reset its state
  bool done() const { return terminated || truncated; }
};

// The protocol-resolved numbers of an environment.
struct Timing {
  int frame_skip = 1;
  int max_episode_steps = 1000;
  double reward_scale = 1.0;
  double dt_s = 0.0;  // timestep * frame_skip
};
Timing ResolveTiming(const EnvOptions& options, const RobotSpec& spec, double timestep_s);

class Env {
 public:
  // Loads the model file.
  explicit Env(const EnvOptions& options);
  // Uses an already compiled model (copies of one robot share it).
  Env(const EnvOptions& options, SharedMjModel model);

  // Starts an episode; with a seed, reseeds the reset-noise stream first.
  void Reset(uint64_t seed);
  void Reset();

  // Applies one action of action_dim() finite numbers. Throws InvalidArgument naming the
  // bad element for a wrong size or a non-finite value, FailedPrecondition after the episode
  // ended (call Reset). Does not allocate.
  StepResult Step(const double* action, int size);
  StepResult Step(const std::vector<double>& action) {
    return Step(action.data(), static_cast<int>(action.size()));
  }

  void Observe(ObsMode mode, double* out) const;
  std::vector<double> Observe(ObsMode mode) const;

  int obs_dim(ObsMode mode) const;
  // The commands a policy sends (the six robots: every actuator; a robot file: its `command`).
  int action_dim() const { return task_->CommandDim(*model_); }
  double action_low(int i) const { return task_->CommandLow(*model_, i); }
  double action_high(int i) const { return task_->CommandHigh(*model_, i); }

  const EnvOptions& options() const { return options_; }
  const RobotSpec& spec() const { return task_->spec(); }
  const Timing& timing() const { return timing_; }
  const mjModel* model() const { return model_.get(); }
  const SharedMjModel& shared_model() const { return model_; }
  const mjData* data() const { return data_.get(); }
  // Mutable access for tests and tools that set a state directly (call mj_forward after).
  mjData* mutable_data() { return data_.get(); }
  const Task& task() const { return *task_; }

  // The complete state (mjData arena and header, episode counters, reset-noise stream) as
  // bytes, so a run can stop and continue bit for bit. RestoreState needs an Env of the
  // same robot and model; it throws InvalidArgument naming the mismatch otherwise.
  std::string SaveState() const;
  void RestoreState(const std::string& bytes);

  int episode_step() const { return episode_step_; }
  bool episode_done() const { return done_; }
  uint64_t unstable_steps() const { return unstable_steps_; }

 private:
  void ComputeDerived();

  EnvOptions options_;
  std::unique_ptr<Task> task_;
  SharedMjModel model_;
  UniqueMjData data_;
  Timing timing_;
  Rng rng_;
  std::vector<double> action_buffer_;
  int episode_step_ = 0;
  bool done_ = true;
  uint64_t unstable_steps_ = 0;
};

// Loads and validates the model of `options` (shared by copies).
SharedMjModel LoadEnvModel(const EnvOptions& options);

// The task of `options`: one of the six robots, or the robot file's (GenericTask).
std::unique_ptr<Task> MakeEnvTask(const EnvOptions& options);

// The model path EnvOptions resolves to.
std::string ResolveModelPath(const EnvOptions& options);

}  // namespace copycat::sim
