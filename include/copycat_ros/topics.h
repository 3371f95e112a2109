// Topic, service and parameter names of the node suite: one place, relative and remappable.
#pragma once

namespace copycat_ros::topics {

inline constexpr char kObservation[] = "observation";
inline constexpr char kFullState[] = "full_state";
inline constexpr char kJointStates[] = "joint_states";
inline constexpr char kStepInfo[] = "step_info";
inline constexpr char kAction[] = "action";

}  // namespace copycat_ros::topics
