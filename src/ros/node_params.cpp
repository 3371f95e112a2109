#include "copycat_ros/node_params.h"

#include <pthread.h>
#include <sched.h>

#include <chrono>
#include <cstdio>
#include <cstring>
#include <exception>
#include <vector>

#include <rosgraph_msgs/Log.h>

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

namespace {
// The log file roslaunch passes as __log:= and names when the process dies ("log file:
// <dir>/<node>-<n>*.log"). roscpp writes nothing there, so a node that dies would leave the
// user a path that does not exist: its fatal error goes there too.
std::string LogFileArgument(int argc, char** argv) {
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a.rfind("__log:=", 0) == 0) return a.substr(7);
  }
  return "";
}
std::string g_log_file;
}  // namespace

bool WallThrottle::Ready() {
  const int64_t now = std::chrono::duration_cast<std::chrono::nanoseconds>(
                          std::chrono::steady_clock::now().time_since_epoch())
                          .count();
  int64_t last = last_ns_.load();
  const auto period = static_cast<int64_t>(period_s_ * 1e9);
  while (now - last >= period) {
    if (last_ns_.compare_exchange_weak(last, now)) return true;
  }
  return false;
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

void ReportFatal(const std::string& who, const std::string& what) {
  if (!g_log_file.empty()) {
    if (FILE* f = std::fopen(g_log_file.c_str(), "a")) {
      std::fprintf(f, "[FATAL] [%.6f] %s: %s\n", ros::WallTime::now().toSec(), who.c_str(), what.c_str());
      std::fclose(f);
    }
  }
  // rosconsole drops every message once roscpp has shut down (the last NodeHandle gone,
  // ros::shutdown): then the error goes to stderr directly, or nobody would see it.
  if (ros::isStarted() && !ros::isShuttingDown()) {
    // A node that fails at start-up may not be connected to rosout yet, and a message published
    // before that is lost: wait (boundedly) for /rosout's subscriber first.
    if (ros::master::check()) {
      ros::NodeHandle nh;
      ros::Publisher rosout = nh.advertise<rosgraph_msgs::Log>("/rosout", 0);
      const ros::WallTime until = ros::WallTime::now() + ros::WallDuration(2.0);
      while (rosout.getNumSubscribers() == 0 && ros::WallTime::now() < until && ros::ok()) {
        ros::WallDuration(0.01).sleep();
      }
    }
    ROS_FATAL("%s: %s", who.c_str(), what.c_str());
  } else {
    std::fprintf(stderr, "[FATAL] %s: %s\n", who.c_str(), what.c_str());
    std::fflush(stderr);
  }
}


int RunNode(const char* name, int argc, char** argv, int (*body)(), uint32_t init_options) {
  g_log_file = LogFileArgument(argc, argv);
  ros::init(argc, argv, name, init_options);
  try {
    // Keeps roscpp (and rosconsole with it) up while the body's own handles unwind, so that an
    // error thrown out of the body still reaches stderr, /rosout and the node's log.
    ros::NodeHandle keep_up;
    try {
      int priority = 0;
      ros::param::get("~realtime_priority", priority);
      SetRealtimePriority(priority, ros::this_node::getName().c_str());
      return body();
    } catch (const std::exception& e) {
      ReportFatal(ros::this_node::getName(), e.what());
      // /rosout is delivered by a background thread: give it a moment before roscpp goes.
      if (ros::ok()) ros::WallDuration(0.3).sleep();
      return 1;
    }
  } catch (const std::exception& e) {  // roscpp itself failed to start
    ReportFatal(name, e.what());
    return 1;
  }
}

}  // namespace copycat_ros
