// Standard ROS messages <-> a robot file's observations and commands (issue 39): the one
// adapter between the ros_control conventions a user's robot speaks and the core
// (control/joint_state_buffer.h, sim/robot_file.h), for sim_node, policy_node and the import
// of recordings alike. It only decodes and encodes; the merging, timing and checks are the
// core's.
//
//   state     sensor_msgs/JointState, matched by joint name (any order, extra joints ignored,
//             partial messages merged); its header stamp, or the receive time when the stamp
//             is zero
//   commands  std_msgs/Float64MultiArray in the robot file's command order (ros_control's
//             JointGroup*Controller), or trajectory_msgs/JointTrajectory naming the joints the
//             commanded actuators drive, one point, its positions / velocities / efforts by
//             each command's kind
#pragma once

#include <sensor_msgs/JointState.h>
#include <std_msgs/Float64MultiArray.h>
#include <trajectory_msgs/JointTrajectory.h>

#include <string>
#include <vector>

#include "copycat/control/joint_state_buffer.h"
#include "copycat/data/recording.h"
#include "copycat/sim/robot_file.h"

namespace copycat_ros {

// JointState -> the buffer (the observed joints' positions). False, with the reason naming the
// joint or the sizes, for what the buffer refuses or a message whose position array does not
// match its names.
bool AddJointState(const sensor_msgs::JointState& msg, double receive_time_s,
                   copycat::control::JointStateBuffer* buffer, std::string* why);

// JointState -> a recording's state sample (data/recording.h): the observation and the full
// state, by name, strictly: a message that names some observed joints must name all of them.
copycat::data::JointStateDecoder::Result DecodeJointState(const sensor_msgs::JointState& msg,
                                                          const copycat::data::JointStateDecoder& decoder,
                                                          double* out, std::string* why);

// The command as ros_control's group controllers take it.
std_msgs::Float64MultiArray CommandArrayMsg(const std::vector<double>& command);
// Float64MultiArray -> the command (`size` values). False, naming the sizes or the element,
// for a wrong length or a non-finite value.
bool CommandFromArray(const std_msgs::Float64MultiArray& msg, size_t size, std::vector<double>* command,
                      std::string* why);

// The joints and kinds a trajectory carries, from a robot file and its compiled model.
struct TrajectoryLayout {
  std::vector<std::string> joints;               // the joint each command's actuator drives
  std::vector<copycat::sim::CommandKind> kinds;  // which field of the point holds it
};
TrajectoryLayout MakeTrajectoryLayout(const copycat::sim::RobotFile& robot, const mjModel& model);

// A one-point trajectory: the command at `time_from_start_s` (one or two control periods, to
// stream a policy), stamped `stamp` (zero: start now).
trajectory_msgs::JointTrajectory CommandTrajectoryMsg(const TrajectoryLayout& layout,
                                                      const std::vector<double>& command,
                                                      double time_from_start_s, const ros::Time& stamp);
// JointTrajectory -> the command from its first point, matched by joint name. False, naming it,
// for a joint the layout needs that the message lacks, a point without the field a kind needs,
// a non-finite value, or no point at all.
bool CommandFromTrajectory(const trajectory_msgs::JointTrajectory& msg, const TrajectoryLayout& layout,
                           std::vector<double>* command, std::string* why);

}  // namespace copycat_ros
