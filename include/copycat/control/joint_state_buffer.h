// Joint states as a robot publishes them (sensor_msgs/JointState: several publishers, partial
// name sets, any order, jittered stamps), merged by name into complete samples of the observed
// joints and read back by time. The sample at t is the latest complete state at or before t
// ("hold"); a policy's history window is the samples at now, now - period, ..., so that jitter
// or a late message never shifts it. ROS-free: the ROS glue only decodes messages into Add.
#pragma once

#include <deque>
#include <string>
#include <unordered_map>
#include <vector>

namespace copycat::control {

class JointStateBuffer {
 public:
  // `joints`: the observed joints, in the order a sample holds them (a robot file's `observe`).
  // `keep_s`: the history kept; older samples go, the newest one always stays.
  JointStateBuffer(std::vector<std::string> joints, double keep_s);

  // One message at `stamp_s`: a position per name. Names that are not observed are ignored, and
  // so is a message with none of them (it returns true). Returns false, changes nothing and says
  // why in `why` (naming the joint or the stamps) for names and positions of different lengths,
  // a non-finite position of an observed joint, a non-finite stamp, or a stamp before the latest
  // sample's (a late message: the state it describes is already superseded).
  bool Add(double stamp_s, const std::vector<std::string>& names, const std::vector<double>& positions,
           std::string* why);

  // Whether every observed joint has had a value, and the ones that have not ("a, b").
  bool complete() const { return missing_ == 0; }
  std::string Missing() const;

  // The latest complete sample at or before `t_s` into `out` (joints().size() values): false if
  // there is none (t before the first complete sample, or nothing complete yet).
  bool At(double t_s, double* out) const;
  // A history window, oldest first: the samples At(now - (history - 1) * period), ...,
  // At(now), each joints().size() values; false if the oldest is not held.
  bool Window(double now_s, double period_s, int history, double* out) const;

  // The stamp of the newest sample (NaN before the first complete one).
  double latest_stamp() const;
  // How fresh the state is as a whole: the oldest of the joints' last updates (-inf while one
  // was never heard). A publisher that stops sending one joint leaves its value in the samples
  // but not its freshness, so a watchdog fed this trips; Stalest() names that joint.
  double fresh_stamp() const;
  std::string Stalest() const;
  size_t samples() const { return samples_.size(); }
  const std::vector<std::string>& joints() const { return joints_; }
  void Clear();

 private:
  struct Sample {
    double stamp;
    std::vector<double> positions;
  };
  std::vector<std::string> joints_;
  std::unordered_map<std::string, size_t> index_;
  double keep_s_;
  std::vector<double> current_;  // the latest value of each joint (NaN: none yet)
  std::vector<double> updated_;  // the stamp of each joint's latest value
  size_t missing_;
  double latest_ = -1e300;  // the newest stamp taken, complete or not
  std::deque<Sample> samples_;
};

}  // namespace copycat::control
