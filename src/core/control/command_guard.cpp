#include "copycat/control/command_guard.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "copycat/common/check.h"

namespace copycat::control {

void GuardOptions::Validate() const {
  COPYCAT_CHECK_ARG(!low.empty() && low.size() == high.size(), "command guard: ", low.size(), " low and ",
                    high.size(), " high limits; expected one of each per command");
  for (size_t i = 0; i < low.size(); ++i) {
    COPYCAT_CHECK_ARG(std::isfinite(low[i]) && std::isfinite(high[i]) && low[i] <= high[i],
                      "command guard: limits ", low[i], "..", high[i], " of command ", i,
                      "; expected finite low <= high");
  }
  COPYCAT_CHECK_ARG(max_delta >= 0 && std::isfinite(max_delta), "command guard: max_delta is ", max_delta,
                    "; expected >= 0 (0: no rate limit)");
  COPYCAT_CHECK_ARG(stale_after_s > 0 && std::isfinite(stale_after_s), "command guard: stale_after_s is ",
                    stale_after_s, "; expected > 0");
}

GuardOptions GuardOptionsFor(const sim::RobotFile& robot) {
  GuardOptions g;
  for (const auto& c : robot.command) {
    g.low.push_back(c.low);
    g.high.push_back(c.high);
  }
  return g;
}

CommandGuard::CommandGuard(GuardOptions options) : options_((options.Validate(), std::move(options))) {
  last_sent_.assign(options_.low.size(), 0.0);
  health_.state_age_s = std::numeric_limits<double>::infinity();
}

void CommandGuard::StateReceived(double t) {
  last_state_ = have_state_ ? std::max(last_state_, t) : t;
  have_state_ = true;
}

void CommandGuard::SetEstop(bool engaged) {
  if (engaged && !health_.estop) health_.last_event = "e-stop engaged: not commanding until it is released";
  if (!engaged && health_.estop) health_.last_event = "e-stop released";
  health_.estop = engaged;
}

GuardDecision CommandGuard::Tick(double t, const double* proposed) {
  ++health_.ticks;
  GuardDecision d;
  const size_t n = options_.low.size();
  health_.state_age_s = have_state_ ? t - last_state_ : std::numeric_limits<double>::infinity();
  const bool stale = !have_state_ || health_.state_age_s > options_.stale_after_s;
  if (stale && !health_.stale) {
    ++health_.watchdog_trips;
    health_.last_event = StrCat("no fresh state for ", health_.state_age_s, " s (more than ",
                                options_.stale_after_s, " s): ", EnumToString(options_.on_stale));
  }
  health_.stale = stale;
  if (health_.estop || !have_state_) return d;  // never command a robot not yet heard from
  std::vector<double> c(n);
  if (stale) {
    if (options_.on_stale == OnStale::kStop || (options_.on_stale == OnStale::kHold && !have_sent_)) return d;
    if (options_.on_stale == OnStale::kHold) {
      c = last_sent_;
    } else {
      for (size_t i = 0; i < n; ++i) c[i] = std::clamp(0.0, options_.low[i], options_.high[i]);
    }
  } else {
    if (proposed == nullptr) return d;
    for (size_t i = 0; i < n; ++i) {
      if (!std::isfinite(proposed[i])) {
        ++health_.refused_nonfinite;
        health_.last_event = StrCat("refused a non-finite command (element ", i, " is ", proposed[i], ")");
        return d;
      }
    }
    bool clamped = false, limited = false;
    for (size_t i = 0; i < n; ++i) {
      c[i] = std::clamp(proposed[i], options_.low[i], options_.high[i]);
      clamped = clamped || c[i] != proposed[i];
      if (options_.max_delta > 0 && have_sent_) {
        const double from = last_sent_[i];
        const double cut = std::clamp(c[i], from - options_.max_delta, from + options_.max_delta);
        limited = limited || cut != c[i];
        c[i] = cut;
      }
    }
    health_.clamped += clamped ? 1 : 0;
    health_.rate_limited += limited ? 1 : 0;
  }
  d.send = true;
  d.command = c;
  last_sent_ = c;
  have_sent_ = true;
  ++health_.sent;
  return d;
}

}  // namespace copycat::control
