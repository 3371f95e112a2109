// sim_node: one robot served over topics (copycat_ros::SimNode, docs/ros.md).
#include "copycat_ros/node_params.h"
#include "copycat_ros/nodes.h"

namespace {
int Main() {
  auto node = copycat_ros::SimNode::Create(ros::NodeHandle(), ros::NodeHandle("~"));
  node->Run(/*standalone=*/true);
  return 0;
}
}  // namespace

int main(int argc, char** argv) { return copycat_ros::RunNode("sim_node", argc, argv, &Main); }
