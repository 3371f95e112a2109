#include "copycat_ros/node_params.h"

#include <pthread.h>
#include <sched.h>

#include <cstring>
#include <exception>
#include <vector>

#include "copycat/common/check.h"

namespace copycat_ros {

void NodeParams::CheckNoUnknown() const {
  std::vector<std::string> names;
  ros::param::getParamNames(names);
  const std::string prefix = nh_.getNamespace() + "/";
  for (const auto& full : names) {
    if (full.compare(0, prefix.size(), prefix) != 0) continue;
    const std::string name = full.substr(prefix.size());
    const std::string top = name.substr(0, name.find('/'));
    if (known_.count(top) || top == "realtime_priority") continue;
    std::string list;
    for (const auto& k : known_) list += (list.empty() ? "" : ", ") + k;
    throw copycat::InvalidArgument(
        copycat::StrCat("unknown parameter '", full, "'; ", nh_.getNamespace(), " takes: ", list));
  }
}

void SetRealtimePriority(int priority, const char* who) {
  if (priority <= 0) return;
  sched_param sp{};
  sp.sched_priority = priority;
  const int err = pthread_setschedparam(pthread_self(), SCHED_FIFO, &sp);
  if (err != 0) {
    ROS_WARN("%s: ~realtime_priority %d refused (%s); running with normal scheduling", who, priority,
             std::strerror(err));
  }
}

int RunNode(const char* name, int argc, char** argv, int (*body)(), uint32_t init_options) {
  ros::init(argc, argv, name, init_options);
  try {
    int priority = 0;
    ros::param::get("~realtime_priority", priority);
    SetRealtimePriority(priority, ros::this_node::getName().c_str());
    return body();
  } catch (const std::exception& e) {
    ROS_FATAL("%s: %s", ros::this_node::getName().c_str(), e.what());
    return 1;
  }
}

}  // namespace copycat_ros
