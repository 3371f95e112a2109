// Topic, service and parameter names of the node suite: one place, relative and remappable.
#pragma once

namespace copycat_ros::topics {

inline constexpr char kObservation[] = "observation";
inline constexpr char kFullState[] = "full_state";
inline constexpr char kJointStates[] = "joint_states";
inline constexpr char kStepInfo[] = "step_info";
// std_msgs/Header stamped as each episode's first state: the marker `copycat import-bag --robot
// --marker-topic episode_start` cuts a recording of the sim at.
inline constexpr char kEpisodeStart[] = "episode_start";
inline constexpr char kAction[] = "action";
// A robot file's commands, as ros_control takes them (copycat_ros/standard_io.h).
inline constexpr char kCommand[] = "command";                   // std_msgs/Float64MultiArray
inline constexpr char kJointTrajectory[] = "joint_trajectory";  // trajectory_msgs/JointTrajectory

}  // namespace copycat_ros::topics
