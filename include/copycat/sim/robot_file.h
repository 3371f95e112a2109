// A robot file: any MuJoCo robot described in one YAML file next to its model, so that the
// package's commands can take it where they take one of the six gym robots. It names what the
// policy observes (joint positions, optionally velocities), what it commands (actuators, with
// their kind and limits), the control period, episode length and reset noise, and optionally a
// task (reward terms and termination ranges) for a simulated expert and for returns. A robot
// file without a task is valid: imitation needs no reward.
//
//   robot:
//     name: three_link_arm
//     model: three_link_arm.xml        # MJCF or URDF, relative to this file
//     control_period_s: 0.01           # a multiple of the model's timestep
//     observe: [shoulder, elbow, wrist]
//     observe_velocities: []
//     command:
//       - {actuator: shoulder_motor, kind: effort, low: -1, high: 1}
//     episode_steps: 500
//     reset_noise: 0.01
//     task:                            # optional
//       forward_velocity: {body: "", weight: 1}
//       site_distance: {from: fingertip, to: target, weight: 1}
//       control_cost: 0.1
//       alive_bonus: 0
//       terminate_outside: [{body: torso, low: 0.7, high: 2}]   # a body's height or a joint's position
//
// LoadRobotFile checks the file against the compiled model and names the key and the file in
// every error: a joint, actuator, body or site the model lacks (with the ones it has), an
// unknown key, a model MuJoCo refuses (MuJoCo's message), a control period that is not a
// multiple of the timestep, limits outside the actuator's ctrlrange, a kind the actuator is not.
#pragma once

#include <limits>
#include <string>
#include <vector>

#include "copycat/common/options.h"
#include "copycat/sim/mujoco_handle.h"

namespace copycat::sim {
// effort: a motor (ctrl is a force or torque); position / velocity: a servo whose ctrl is the
// target position / velocity (MuJoCo's <position> and <velocity> actuators).
enum class CommandKind { kEffort, kPosition, kVelocity };
}  // namespace copycat::sim

namespace copycat {
template <>
struct EnumNames<sim::CommandKind> {
  static constexpr std::pair<sim::CommandKind, const char*> kValues[] = {
      {sim::CommandKind::kEffort, "effort"},
      {sim::CommandKind::kPosition, "position"},
      {sim::CommandKind::kVelocity, "velocity"}};
};
}  // namespace copycat

namespace copycat::sim {

struct CommandSpec {
  std::string actuator;
  CommandKind kind = CommandKind::kEffort;
  double low = -1, high = 1;  // the limits a command is clamped to

  template <typename Self, typename V>
  static void Fields(Self& self, V& v) {
    v("actuator", self.actuator);
    v("kind", self.kind);
    v("low", self.low);
    v("high", self.high);
  }
};

struct BodyTerm {  // the forward velocity (world x) of a body, times weight
  std::string body;
  double weight = 1.0;
  template <typename Self, typename V>
  static void Fields(Self& self, V& v) {
    v("body", self.body);
    v("weight", self.weight);
  }
};

struct SiteDistanceTerm {  // minus the distance between two sites, times weight
  std::string from, to;
  double weight = 1.0;
  template <typename Self, typename V>
  static void Fields(Self& self, V& v) {
    v("from", self.from);
    v("to", self.to);
    v("weight", self.weight);
  }
};

struct RangeTerm {  // the episode ends when a body's height (world z) or a joint's position leaves [low,
                    // high]
  std::string body, joint;  // exactly one
  double low = -std::numeric_limits<double>::infinity(), high = std::numeric_limits<double>::infinity();
  template <typename Self, typename V>
  static void Fields(Self& self, V& v) {
    v("body", self.body);
    v("joint", self.joint);
    v("low", self.low);
    v("high", self.high);
  }
};

struct RobotTaskSpec {
  BodyTerm forward_velocity;  // empty body: no such term
  SiteDistanceTerm site_distance;
  double control_cost = 0;  // minus this times |command|^2
  double alive_bonus = 0;   // per step while no termination range is left
  std::vector<RangeTerm> terminate_outside;

  template <typename Self, typename V>
  static void Fields(Self& self, V& v) {
    v("forward_velocity", self.forward_velocity);
    v("site_distance", self.site_distance);
    v("control_cost", self.control_cost);
    v("alive_bonus", self.alive_bonus);
    v("terminate_outside", self.terminate_outside);
  }
  // Any reward term or termination range at all.
  bool Defined() const;
};

struct RobotFile {
  std::string name;
  std::string model;  // as written; ModelPath() resolves it against the file's directory
  double control_period_s = 0;
  std::vector<std::string> observe;             // joints whose positions are observed
  std::vector<std::string> observe_velocities;  // joints whose velocities are observed too
  std::vector<CommandSpec> command;
  int episode_steps = 1000;
  double reset_noise = 0.01;  // uniform in +-this on every qpos and qvel at reset
  RobotTaskSpec task;

  // Where the file was read from (not a key): relative paths resolve against its directory.
  std::string source;

  template <typename Self, typename V>
  static void Fields(Self& self, V& v) {
    v("name", self.name);
    v("model", self.model);
    v("control_period_s", self.control_period_s);
    v("observe", self.observe);
    v("observe_velocities", self.observe_velocities);
    v("command", self.command);
    v("episode_steps", self.episode_steps);
    v("reset_noise", self.reset_noise);
    v("task", self.task);
  }
  // The checks that need no model (InvalidArgument naming the key).
  void Validate() const;
  std::string ModelPath() const;
  bool has_task() const { return task.Defined(); }
};

// Reads `path` (a `robot:` map), compiles its model and checks the file against it: see the top
// of this file. Throws InvalidArgument naming the file, the key and what is expected.
RobotFile LoadRobotFile(const std::string& path);

// The same checks of a file already read against its compiled model.
void CheckRobotFile(const RobotFile& robot, const mjModel& model);

// The robot file's YAML text (the `robot:` map; LoadRobotFile reads it back to the same file).
std::string RobotFileYaml(const RobotFile& robot);

// A starting file for the model at `model_path`: every hinge and slide joint observed (in the
// model's order), every actuator commanded with the kind read from the model and its ctrlrange
// as limits (-1..1 where the model sets none), the control period timestep x frame_skip, no
// task. `model` in it is model_path relative to the directory of `out_path`.
RobotFile InitRobotFile(const std::string& model_path, const std::string& out_path, const std::string& name,
                        int frame_skip);

// The control period of `robot` on its compiled model: control_period_s, or the timestep
// where the file sets none.
double ControlPeriod(const RobotFile& robot, const mjModel& model);

// The joint each commanded actuator drives, in the file's command order (what a
// trajectory_msgs/JointTrajectory names). InvalidArgument naming the actuator for one that
// drives a tendon or a site, not a joint.
std::vector<std::string> CommandJoints(const RobotFile& robot, const mjModel& model);

// The joint names of kinds hinge and slide, and the actuator names, of a compiled model.
std::vector<std::string> ObservableJoints(const mjModel& model);
std::vector<std::string> ActuatorNames(const mjModel& model);
// What an actuator is, from its gain and bias (MuJoCo's <motor>, <position>, <velocity>).
CommandKind ActuatorKind(const mjModel& model, int actuator);

}  // namespace copycat::sim
