// Private parameters of the nodes: read with a default, and checked as a whole so a
// misspelt parameter is an error that names it and lists the known ones (never silently
// ignored).
#pragma once

#include <ros/ros.h>

#include <atomic>
#include <cstdint>
#include <set>
#include <string>

namespace copycat_ros {

class NodeParams {
 public:
  explicit NodeParams(const ros::NodeHandle& private_nh) : nh_(private_nh) {}

  template <typename T>
  T Get(const std::string& name, const T& default_value) {
    known_.insert(name);
    T v = default_value;
    nh_.param(name, v, default_value);
    return v;
  }
  // Throws copycat::InvalidArgument if the private namespace holds a parameter no Get asked
  // for, naming it and the node's parameters.
  void CheckNoUnknown() const;

 private:
  ros::NodeHandle nh_;
  std::set<std::string> known_;
};

// SCHED_FIFO at `priority` for the calling thread (and the threads it starts later) if
// priority > 0; a warning naming `who` if the system refuses.
void SetRealtimePriority(int priority, const char* who);

// At most once per `period_s` of wall time. ROS_*_THROTTLE runs on ros::Time, which under
// use_sim_time stands still while a lock-step sim waits for an action: the warnings about why
// it waits (rejected actions) would never print. Thread-safe.
class WallThrottle {
 public:
  explicit WallThrottle(double period_s) : period_s_(period_s) {}
  bool Ready();

 private:
  double period_s_;
  std::atomic<int64_t> last_ns_{INT64_MIN / 2};
};

#define COPYCAT_WALL_THROTTLE(level, period_s, ...)             \
  do {                                                          \
    static ::copycat_ros::WallThrottle copycat_throttle_(period_s); \
    if (copycat_throttle_.Ready()) ROS_##level(__VA_ARGS__);    \
  } while (0)

// A fatal error of node `who`: ROS_FATAL (stderr, /rosout, the log) while roscpp is up, else
// straight to stderr (rosconsole prints nothing once roscpp has shut down).
void ReportFatal(const std::string& who, const std::string& what);

// ros::init; then, if the private parameter ~realtime_priority is > 0, SCHED_FIFO at that
// priority for the process's threads (set before any ROS thread starts, so they inherit it;
// a warning if the system refuses); then the node body, with roscpp held up around it; an
// exception becomes ReportFatal naming the node, and exit code 1. `init_options`:
// ros::init_options flags (e.g. NoSigintHandler).
int RunNode(const char* name, int argc, char** argv, int (*body)(), uint32_t init_options = 0);

}  // namespace copycat_ros
