// What stands between a policy's output and a robot (issue 39's policy node, in the core with
// the time passed in): limits, a maximum change per period, a watchdog on stale state, an
// e-stop latch and a guard against non-finite output, with a health report for diagnostics.
// Each tick the caller passes its clock's time and the policy's proposed command; the guard
// says whether to send, and what.
//
//   e-stop engaged (latched until released)  -> send nothing
//   no state received yet                    -> send nothing
//   no state for stale_after_s (or none yet) -> the watchdog: send nothing (stop, the default),
//                                               the last command sent (hold) or zero (zero,
//                                               clamped into the limits)
//   a non-finite proposal                    -> send nothing, count it, name the element
//   otherwise                                -> clamp into [low, high], then move at most
//                                               max_delta from the last command sent (0: any)
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "copycat/common/options.h"
#include "copycat/sim/robot_file.h"

namespace copycat::control {
enum class OnStale { kStop, kHold, kZero };
}  // namespace copycat::control

namespace copycat {
template <>
struct EnumNames<control::OnStale> {
  static constexpr std::pair<control::OnStale, const char*> kValues[] = {{control::OnStale::kStop, "stop"},
                                                                         {control::OnStale::kHold, "hold"},
                                                                         {control::OnStale::kZero, "zero"}};
};
}  // namespace copycat

namespace copycat::control {

struct GuardOptions {
  std::vector<double> low, high;  // per command (a robot file's command limits)
  double max_delta = 0;           // per tick; 0: no rate limit
  double stale_after_s = 0.1;
  OnStale on_stale = OnStale::kStop;
  void Validate() const;
};

struct GuardHealth {
  uint64_t ticks = 0, sent = 0;
  uint64_t clamped = 0;            // ticks whose command was clamped into the limits
  uint64_t rate_limited = 0;       // ticks whose change was cut to max_delta
  uint64_t refused_nonfinite = 0;  // proposals with a NaN or inf
  uint64_t watchdog_trips = 0;     // times a fresh state went stale (each stale spell once)
  bool stale = true, estop = false;
  double state_age_s = 0;  // at the last tick (inf before the first state)
  std::string last_event;  // the last thing that withheld or changed a command, in words
};

// The limits of a robot file's commands, with the other options at their defaults.
GuardOptions GuardOptionsFor(const sim::RobotFile& robot);

struct GuardDecision {
  bool send = false;
  std::vector<double> command;  // when send
};

class CommandGuard {
 public:
  explicit CommandGuard(GuardOptions options);

  // A fresh state arrived at time t (the caller's clock: wall or sim).
  void StateReceived(double t);
  // Engage (true) or release (false) the e-stop.
  void SetEstop(bool engaged);
  // The tick at time t with the policy's proposal (size: the number of commands), or nullptr
  // when the policy has none this tick.
  GuardDecision Tick(double t, const double* proposed);

  const GuardHealth& health() const { return health_; }
  const GuardOptions& options() const { return options_; }

 private:
  GuardOptions options_;
  GuardHealth health_;
  double last_state_ = 0;
  bool have_state_ = false, have_sent_ = false;
  std::vector<double> last_sent_;
};

}  // namespace copycat::control
