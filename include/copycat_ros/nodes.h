// The two nodes of the control loop as classes, so they run either as their own processes
// (src/ros/nodes/*_node.cpp) or as nodelets in one manager process (src/ros/nodelets.cpp),
// where observation and action pass as in-process messages: the policy acts inside the
// simulator's publish call and its action is latched before that call returns (no socket,
// no thread hand-off). See docs/ros.md, "In one process".
#pragma once

#include <ros/ros.h>

#include <memory>

namespace copycat_ros {

// sim_node: the robot served over topics (docs/ros.md). Reads its private parameters from
// `pnh`, topics are relative to `nh`.
class SimNode {
 public:
  static std::unique_ptr<SimNode> Create(const ros::NodeHandle& nh, const ros::NodeHandle& pnh);
  virtual ~SimNode() = default;
  // Waits for the graph, then steps (lock-step or real time) until Stop(), ros::shutdown()
  // or ~max_episodes. `standalone`: this process is the node (spin its services here and
  // shut ROS down at the end); otherwise a nodelet manager spins them and keeps running.
  virtual void Run(bool standalone) = 0;
  virtual void Stop() = 0;  // from any thread; Run returns soon after
};

// policy_node: answers each observation with an action; ~load_policy swaps checkpoints at a
// tick. Works as soon as it is created (the observations are answered in the thread that
// delivers them).
class PolicyNode {
 public:
  static std::unique_ptr<PolicyNode> Create(const ros::NodeHandle& nh, const ros::NodeHandle& pnh);
  virtual ~PolicyNode() = default;
};

}  // namespace copycat_ros
