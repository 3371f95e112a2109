#include "copycat/control/action_matcher.h"

#include <cmath>

#include "copycat/common/check.h"

namespace copycat::control {

void ActionMatcher::Await(uint32_t episode, uint32_t step) {
  if (episode != episode_ || step != step_) have_ = false;
  episode_ = episode;
  step_ = step;
}

bool ActionMatcher::CheckValues(const std::vector<double>& a, const std::string& what,
                                const std::string& robot, std::string* why) const {
  if (static_cast<int>(a.size()) != action_dim_) {
    *why = StrCat(what, " has ", a.size(), " values; ", robot, " expects ", action_dim_);
    return false;
  }
  for (size_t i = 0; i < a.size(); ++i) {
    if (!std::isfinite(a[i])) {
      *why = StrCat(what, " has a non-finite value at [", i, "]");
      return false;
    }
  }
  return true;
}

ActionVerdict ActionMatcher::Numbered(uint32_t episode, uint32_t step, const std::vector<double>& a,
                                      const std::string& robot, std::string* why) {
  if (!CheckValues(a, StrCat("action for episode ", episode, " step ", step), robot, why)) {
    return ActionVerdict::kRefused;
  }
  if (episode != episode_ || step != step_) {
    if (episode == episode_ && step + 1 == step_) return ActionVerdict::kDuplicate;  // a step already taken
    *why = StrCat("action answers episode ", episode, " step ", step, "; the current one is episode ",
                  episode_, " step ", step_);
    return ActionVerdict::kRefused;
  }
  if (have_) return ActionVerdict::kDuplicate;
  action_ = a;
  have_ = true;
  return ActionVerdict::kTaken;
}

ActionVerdict ActionMatcher::Unnumbered(const std::vector<double>& a, std::string* why) {
  if (have_ && !realtime_) return ActionVerdict::kDuplicate;  // lock-step: one per step
  action_ = a;
  have_ = true;
  why->clear();
  return ActionVerdict::kTaken;
}

}  // namespace copycat::control
