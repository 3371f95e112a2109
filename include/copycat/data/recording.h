// Demonstrations from a recording of a robot file's robot (issue 40): what its joint-state and
// command messages mean for a demonstration, and the episodes that data/align.h makes of them
// turned into a DemoSet that `copycat train` takes. ROS-free: copycat_ros/recording.h decodes
// the bag's messages into these calls.
//
// The state of a sample is the robot file's observation (the positions of `observe`, then the
// velocities of `observe_velocities`), then the full state [qpos, qvel] as far as the message
// gives it: the joints it names set their qpos (hinge and slide joints) and, where the message
// has velocities, their qvel; every other entry keeps the model's qpos0 and a zero velocity.
// That full state is what a closed-loop evaluation starts the sim from (copycat evaluate
// --demos); a recording says nothing of the joints it does not name (a free root, say).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "copycat/data/align.h"
#include "copycat/data/demonstrations.h"
#include "copycat/sim/robot_file.h"

namespace copycat::data {

class JointStateDecoder {
 public:
  // `robot` as LoadRobotFile returns it, `model` its compiled model.
  JointStateDecoder(const sim::RobotFile& robot, const mjModel& model);

  enum class Result {
    kGood,     // `out` holds dim() values
    kBad,      // `why` names the joint and the problem
    kIgnored,  // the message names none of the observed joints (another publisher's)
  };
  // One message: joint names, their positions, and their velocities (empty: none given).
  Result Decode(const std::vector<std::string>& names, const std::vector<double>& positions,
                const std::vector<double>& velocities, double* out, std::string* why) const;

  int obs_dim() const { return static_cast<int>(observe_.size() + observe_velocities_.size()); }
  int full_dim() const { return static_cast<int>(qpos0_.size() + nv_); }
  int dim() const { return obs_dim() + full_dim(); }

 private:
  struct Joint {
    std::string name;
    int qpos = -1, qvel = -1;  // addresses (hinge and slide joints only)
  };
  std::vector<Joint> observe_, observe_velocities_;
  std::vector<Joint> joints_;  // every hinge and slide joint of the model, by name
  std::vector<double> qpos0_;
  int nv_ = 0;
};

// The robot's command as a recording carries it: the robot file's command order and limits.
// A command outside the limits is kept as recorded (the demonstrator's), and counted.
struct ImportOptions {
  AlignOptions align;          // period_s: the robot file's control period
  double command_delay_s = 0;  // subtracted from a command's receive time when it has no stamp
  std::string state_topic = "/joint_states", command_topic = "/command", marker_topic;

  template <typename Self, typename V>
  static void Fields(Self& self, V& v) {
    v("align", self.align.mode);
    v("period_s", self.align.period_s);
    v("max_gap_s", self.align.max_gap_s);
    v("max_jitter_s", self.align.max_jitter_s);
    v("min_ticks", self.align.min_ticks);
    v("command_delay_s", self.command_delay_s);
    v("state_topic", self.state_topic);
    v("command_topic", self.command_topic);
    v("marker_topic", self.marker_topic);
  }
};

// The demonstrations of aligned episodes (each state column [observation; full state], each
// command column the robot's command) of the robot file at `env.robot_file`: positions, full
// and actions per tick; rewards are not known (zero; DemoSet::rewards_known false). The set's
// provenance records the options, the report and the source. A command that is outside the
// robot file's limits is kept and counted in `out_of_limits` (optional).
DemoSet MakeRecordedDemos(const std::vector<AlignedEpisode>& episodes, const sim::EnvOptions& env,
                          int obs_dim, const std::string& provenance_yaml, int64_t* out_of_limits = nullptr);

}  // namespace copycat::data
