// expert_node: a shipped TRPO expert acting on `full_state` (the full observation), answering
// each step with an `action` for the same episode and step.
#include "copycat/common/check.h"
#include "copycat/rl/trpo.h"
#include "copycat_imitation/Action.h"
#include "copycat_imitation/FullState.h"
#include "copycat_ros/conversions.h"
#include "copycat_ros/node_params.h"
#include "copycat_ros/topics.h"

namespace copycat_ros {
namespace {

int Main() {
  ros::NodeHandle nh, pnh("~");
  NodeParams p(pnh);
  const std::string robot = p.Get<std::string>("robot", "hopper");
  std::string path = p.Get<std::string>("expert", "");
  p.CheckNoUnknown();
  if (path.empty()) path = copycat::rl::ShippedExpertPath(robot);
  auto expert = copycat::rl::Expert::Load(path);
  COPYCAT_CHECK_ARG(expert->robot() == robot, "~expert '", path, "' is for '", expert->robot(),
                    "', not ~robot '", robot, "'");
  const int nu = expert->policy().act_dim(), nobs = expert->policy().obs_dim();
  ros::Publisher pub = nh.advertise<copycat_imitation::Action>(topics::kAction, 100);
  std::vector<double> a(nu);
  auto on_state = [&](const copycat_imitation::FullState::ConstPtr& msg) {
    if (static_cast<int>(msg->observation.size()) != nobs) {
      COPYCAT_WALL_THROTTLE(ERROR, 1.0, "expert_node: full_state has %zu values; the %s expert expects %d",
                         msg->observation.size(), robot.c_str(), nobs);
      return;
    }
    expert->Act(msg->observation.data(), a.data());
    auto out = ActionMsg(msg->episode, msg->step, a, msg->header.stamp);
    out.source = "expert";
    pub.publish(out);
  };
  ros::Subscriber sub = nh.subscribe<copycat_imitation::FullState>(
      topics::kFullState, 100, on_state, ros::VoidConstPtr(), ros::TransportHints().tcpNoDelay());
  ROS_INFO("expert_node: %s expert %s acting on '%s'", robot.c_str(), path.c_str(), sub.getTopic().c_str());
  ros::spin();
  return 0;
}

}  // namespace
}  // namespace copycat_ros

int main(int argc, char** argv) {
  return copycat_ros::RunNode("expert_node", argc, argv, &copycat_ros::Main);
}
