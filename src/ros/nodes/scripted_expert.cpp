// scripted_expert: tracks a scripted reference (control/reference.h) on a robot file's
// commanded joints with a PD law, reading sensor_msgs/JointState on `joint_states` and
// publishing std_msgs/Float64MultiArray on `command` at the control period, through the command
// guard (the file's limits; nothing on stale state). Its targets go out on `~reference`
// (sensor_msgs/JointState, positions) for recording and plots. The stand-in for a teleoperator.
#include <sensor_msgs/JointState.h>

#include <map>
#include <mutex>

#include "copycat/common/check.h"
#include "copycat/control/command_guard.h"
#include "copycat/control/reference.h"
#include "copycat/sim/robot_file.h"
#include "copycat_ros/node_params.h"
#include "copycat_ros/standard_io.h"
#include "copycat_ros/topics.h"

namespace copycat_ros {
namespace {

int Main() {
  ros::NodeHandle nh, pnh("~");
  NodeParams p(pnh);
  const std::string robot_config = p.Get<std::string>("robot_config", "");
  const std::string reference_path = p.Get<std::string>("reference", "");
  const double stale_after_s = p.Get("stale_after_s", 0.2);
  p.CheckNoUnknown();
  COPYCAT_CHECK_ARG(!robot_config.empty(), "~robot_config is required (the robot file)");
  COPYCAT_CHECK_ARG(!reference_path.empty(), "~reference is required (a `reference:` YAML file)");
  const copycat::sim::RobotFile robot = copycat::sim::LoadRobotFile(robot_config);
  const copycat::sim::UniqueMjModel model = copycat::sim::LoadMjModel(robot.ModelPath());
  const copycat::control::ReferenceTracker tracker(robot, copycat::sim::CommandJoints(robot, *model),
                                                   copycat::control::LoadReference(reference_path));
  copycat::control::GuardOptions g = copycat::control::GuardOptionsFor(robot);
  g.stale_after_s = stale_after_s;
  copycat::control::CommandGuard guard(g);
  const double period = copycat::sim::ControlPeriod(robot, *model);

  std::mutex mutex;
  std::map<std::string, std::pair<double, double>> state;  // joint -> (position, velocity)
  ros::Publisher command_pub = nh.advertise<std_msgs::Float64MultiArray>(topics::kCommand, 1);
  ros::Publisher reference_pub = pnh.advertise<sensor_msgs::JointState>("reference", 10);
  ros::Subscriber sub = nh.subscribe<sensor_msgs::JointState>(
      topics::kJointStates, 100, [&](const sensor_msgs::JointState::ConstPtr& m) {
        std::lock_guard<std::mutex> lock(mutex);
        if (m->position.size() != m->name.size()) return;
        for (size_t i = 0; i < m->name.size(); ++i) {
          if (!std::isfinite(m->position[i])) return;
        }
        for (size_t i = 0; i < m->name.size(); ++i) {
          state[m->name[i]] = {m->position[i], i < m->velocity.size() ? m->velocity[i] : 0.0};
        }
        guard.StateReceived(ros::WallTime::now().toSec());
      });
  const double start = ros::WallTime::now().toSec();
  ros::WallTimer timer = nh.createWallTimer(ros::WallDuration(period), [&](const ros::WallTimerEvent&) {
    std::lock_guard<std::mutex> lock(mutex);
    const double now = ros::WallTime::now().toSec();
    std::vector<double> q, qdot;
    for (const auto& j : tracker.joints()) {
      const auto it = state.find(j);
      if (it == state.end()) {
        COPYCAT_WALL_THROTTLE(WARN, 1.0, "scripted_expert: no state of joint '%s' yet", j.c_str());
        return;
      }
      q.push_back(it->second.first);
      qdot.push_back(it->second.second);
    }
    const std::vector<double> c = tracker.Command(now - start, q, qdot);
    const copycat::control::GuardDecision d = guard.Tick(now, c.data());
    if (d.send) command_pub.publish(CommandArrayMsg(d.command));
    sensor_msgs::JointState r;
    r.header.stamp = ros::Time::now();
    r.name = tracker.joints();
    r.position = tracker.Targets(now - start, q);
    reference_pub.publish(r);
  });
  ROS_INFO("scripted_expert: %s on %s at %.1f Hz", reference_path.c_str(), robot_config.c_str(),
           1.0 / period);
  ros::spin();
  return 0;
}

}  // namespace
}  // namespace copycat_ros

int main(int argc, char** argv) {
  return copycat_ros::RunNode("scripted_expert", argc, argv, &copycat_ros::Main);
}
