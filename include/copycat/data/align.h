// Recordings at any rates onto the control grid: two streams of stamped samples (the state and
// the command, as decoded from a plain `rosbag record`), resampled at the control period,
// split into episodes, with a report of what was held, cut and dropped. ROS-free: the ROS
// glue only decodes messages into StampedStream (copycat_ros/recording.h).
//
// The rules, in order:
//  1. Epochs. Each stream is read in arrival order (the bag's receive time). A stamp that goes
//     back by at most max_jitter_s behind the newest one so far is jitter: it is sorted into
//     place (counted). One that goes back further is a restart (a sim reset that rewound its
//     clock, recordings stitched together): it cuts every stream at that receive time.
//  2. Runs. Within an epoch, a stream's samples (by stamp) form runs of good samples with no gap
//     longer than max_gap_s. A bad sample (a state lacking an observed joint, a command of the
//     wrong length, a non-finite value; the decoder says why) ends its run and is reported
//     with its topic, time and reason. A marker (std_msgs/Bool or Empty on a marker topic)
//     ends every run at its time.
//  3. Episodes. Where a state run and a command run overlap, from the later start to the
//     earlier end: ticks t_k = start + period / 4 + k x period. (A quarter period in: a stream
//     at the control rate, a controller's commands or a simulator's states, is then not sampled
//     at its own arrival times, where a microsecond of jitter would decide between two samples.)
//     The state at t_k is the latest sample at or
//     before it (hold), or the straight line between the samples around it (linear); the
//     command is the latest at or before it. An episode of fewer than min_ticks ticks is
//     dropped and counted.
// A tick is "filled by holding" for a stream when no sample of it arrived in (t_{k-1}, t_k].
// "At or before t" allows kStampTolerance_s: a simulator stamps its messages on the control grid
// itself, and a tick computed as start + k x period must not miss a sample at that very time by
// a rounding (bag times have nanoseconds; real jitter is thousands of times larger).
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <string>
#include <vector>

#include "copycat/common/options.h"

namespace copycat::data {
enum class AlignMode { kHold, kLinear };
}  // namespace copycat::data

namespace copycat {
template <>
struct EnumNames<data::AlignMode> {
  static constexpr std::pair<data::AlignMode, const char*> kValues[] = {{data::AlignMode::kHold, "hold"},
                                                                        {data::AlignMode::kLinear, "linear"}};
};
}  // namespace copycat

namespace copycat::data {

inline constexpr double kStampTolerance_s = 1e-6;

// One decoded topic, in arrival order.
class StampedStream {
 public:
  StampedStream(std::string topic, int dim) : topic_(std::move(topic)), dim_(dim) {}
  // A sample at `stamp_s` (when it holds), received at `receive_s` (the bag's time): dim values.
  void Add(double stamp_s, double receive_s, const double* values);
  // A sample that cannot be used, and why (naming the joint or element).
  void AddBad(double stamp_s, double receive_s, std::string why);

  const std::string& topic() const { return topic_; }
  int dim() const { return dim_; }
  size_t size() const { return stamp_.size(); }
  double stamp(size_t i) const { return stamp_[i]; }
  double receive(size_t i) const { return receive_[i]; }
  bool good(size_t i) const { return why_[i].empty(); }
  const std::string& why(size_t i) const { return why_[i]; }
  const double* values(size_t i) const { return values_.data() + i * static_cast<size_t>(dim_); }

 private:
  std::string topic_;
  int dim_;
  std::vector<double> stamp_, receive_, values_;  // values_: dim per sample (bad ones: NaN)
  std::vector<std::string> why_;
};

struct AlignOptions {
  double period_s = 0.01;
  AlignMode mode = AlignMode::kHold;
  double max_gap_s = 0.05;     // longer gaps in either stream start a new episode
  double max_jitter_s = 0.01;  // stamps going back by at most this are reordered, else cut
  int min_ticks = 2;           // shorter episodes are dropped (the history window)
  void Validate() const;
};

struct EpisodeReport {
  double start_s = 0, duration_s = 0;  // the first tick, and the last tick minus the first
  int64_t ticks = 0;
  int64_t state_holds = 0, command_holds = 0;  // ticks filled by holding
  double largest_gap_s = 0;                    // between consecutive samples used, either stream
  std::string largest_gap_topic;
};

struct DropRecord {
  std::string topic;
  double time_s = 0;
  std::string why;
};

struct GapRecord {  // a gap longer than max_gap_s in a stream: from one sample to the next
  std::string topic;
  double from_s = 0, to_s = 0;
};

struct AlignReport {
  std::vector<EpisodeReport> episodes;  // the kept ones, in time order
  std::vector<DropRecord> drops;        // every bad sample (in arrival order)
  int64_t short_episodes = 0;           // dropped: fewer than min_ticks ticks
  int64_t short_ticks = 0;              // their ticks
  int64_t reordered = 0;                // samples sorted into place (jitter)
  int64_t restarts = 0;                 // stamps going back by more than max_jitter_s
  std::vector<double> restart_times_s;  // their receive times
  int64_t gaps = 0;                     // gaps longer than max_gap_s inside an epoch
  std::vector<GapRecord> gap_records;   // each of them, by stream and in time order
  int64_t markers = 0;                  // marker messages read
  // The median of (receive - stamp) of the state stream: how late its messages reached the
  // recorder (NaN without samples).
  double state_delay_s = 0;
  // The median of (command stamp - the latest state stamp at or before it): the controller's
  // reaction time as the recording saw it (NaN without pairs).
  double command_after_state_s = 0;
  // YAML text of all of the above (episodes, drops, counts, options).
  std::string Yaml(const AlignOptions& options) const;
};

struct AlignedEpisode {
  Eigen::MatrixXd state;    // state dim x ticks
  Eigen::MatrixXd command;  // command dim x ticks
};

// The episodes of a recording (see the top of this file). `markers`: the marker messages'
// times, in any order. Throws InvalidArgument for invalid options.
std::vector<AlignedEpisode> Align(const StampedStream& state, const StampedStream& command,
                                  std::vector<double> markers, const AlignOptions& options,
                                  AlignReport* report);

}  // namespace copycat::data
