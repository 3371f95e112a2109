// Which arriving action a stepping simulator takes: the lock-step matching of sim_node, in the
// core with its rules written once (issue 39). An action that names its episode and step (the
// package's copycat_imitation/Action) is taken only for the step awaiting one; an answer to the
// step just taken is a duplicate, any other a refusal that names both steps. One that names no
// step (a standard command: Float64MultiArray, JointTrajectory) answers the awaited step in
// lock-step, and is the newest command in real time. Values of the wrong size or not finite are
// refused, naming the element, before any of that: what Env::Step would refuse, said first.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace copycat::control {

enum class ActionVerdict { kTaken, kDuplicate, kRefused };

class ActionMatcher {
 public:
  ActionMatcher(int action_dim, bool realtime) : action_dim_(action_dim), realtime_(realtime) {}

  // The step now waiting for its action; forgets any action taken for an earlier one.
  void Await(uint32_t episode, uint32_t step);
  // After the step: nothing is held for the next one yet.
  void Clear() { have_ = false; }

  // `robot`: for the messages (what the sizes are of).
  ActionVerdict Numbered(uint32_t episode, uint32_t step, const std::vector<double>& action,
                         const std::string& robot, std::string* why);
  ActionVerdict Unnumbered(const std::vector<double>& action, std::string* why);

  bool has_action() const { return have_; }
  const std::vector<double>& action() const { return action_; }

 private:
  bool CheckValues(const std::vector<double>& a, const std::string& what, const std::string& robot,
                   std::string* why) const;
  int action_dim_;
  bool realtime_;
  uint32_t episode_ = 0, step_ = 0;
  bool have_ = false;
  std::vector<double> action_;
};

}  // namespace copycat::control
