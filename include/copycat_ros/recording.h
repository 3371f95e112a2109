// A plain `rosbag record` of a robot's standard topics (sensor_msgs/JointState, and
// std_msgs/Float64MultiArray or trajectory_msgs/JointTrajectory commands, optionally a marker
// topic of std_msgs/Bool, std_msgs/Empty or std_msgs/Header, such as sim_node's episode_start)
// into demonstrations. This layer only decodes:
// each message goes through the standard-I/O adapter (copycat_ros/standard_io.h) into a core
// stream, and the core aligns, splits and reports (data/align.h, data/recording.h).
//
// Stamps: a JointState's header stamp (its receive time when the stamp is zero); a
// JointTrajectory's header stamp likewise; a Float64MultiArray has none, so its receive time
// minus ImportOptions::command_delay_s. A marker's receive time, or a std_msgs/Header's stamp
// (sim_node stamps episode_start as the episode's first state, so the cut falls exactly there).
#pragma once

#include <cstdint>
#include <string>

#include "copycat/data/align.h"
#include "copycat/data/demonstrations.h"
#include "copycat/data/recording.h"

namespace copycat_ros {

struct RecordingImport {
  copycat::data::DemoSet set;
  copycat::data::AlignReport report;
  int64_t state_messages = 0, command_messages = 0, marker_messages = 0;
  int64_t ignored_state_messages = 0;    // JointStates naming none of the observed joints
  int64_t out_of_limits = 0;             // command values outside the robot file's limits (kept)
  std::string command_type;              // the command topic's message type
  copycat::data::ImportOptions options;  // as used: the bag's spelling of the topics, the period
};

// Reads `bag_path` for the robot file at `robot_file` (as sim::LoadRobotFile reads it; its
// control period is the grid unless options.align.period_s is set > 0). Throws
// InvalidArgument naming the bag and the topic for a bag that cannot be read, a topic that is
// not there (listing the bag's topics and types), a topic of another type, or a bag without
// one usable episode (saying why: what was dropped, or the streams never overlapped).
RecordingImport ImportRecording(const std::string& bag_path, const std::string& robot_file,
                                copycat::data::ImportOptions options);

}  // namespace copycat_ros
