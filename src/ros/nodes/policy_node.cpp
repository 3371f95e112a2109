// policy_node: serves an imitation policy (copycat_ros::PolicyNode, docs/ros.md).
#include "copycat_ros/node_params.h"
#include "copycat_ros/nodes.h"

namespace {
int Main() {
  auto node = copycat_ros::PolicyNode::Create(ros::NodeHandle(), ros::NodeHandle("~"));
  ros::spin();
  return 0;
}
}  // namespace

int main(int argc, char** argv) { return copycat_ros::RunNode("policy_node", argc, argv, &Main); }
