// Demonstration steps as a bag carries them, one message per part (observation, full state,
// action, step outcome), numbered by episode and step, in any order: assembled into episodes
// here, in the core, whichever reader decoded them (copycat_ros/demo_bag.h reads the package's
// own topics, from a demonstration bag or a plain `rosbag record` of them).
#pragma once

#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "copycat/data/demonstrations.h"

namespace copycat::data {

struct AssemblyReport {
  int dropped_unfinished_episodes = 0;  // an episode without its final step (recorder stopped)
  int dropped_late_episodes = 0;        // raw recordings: an episode the recording joined after its step 0
  int dropped_incomplete_episodes = 0;  // raw recordings: an episode with a lost step or message
  std::vector<std::string> dropped;     // raw recordings: each incomplete episode and what it lost
};

class StepAssembler {
 public:
  void Observation(uint32_t episode, uint32_t step, std::vector<double> positions);
  void FullState(uint32_t episode, uint32_t step, std::vector<double> full);
  void Action(uint32_t episode, uint32_t step, std::vector<double> action);
  // The outcome of step `step` (its message counts actions taken: step + 1).
  void Outcome(uint32_t episode, uint32_t step, double reward, bool terminated, bool truncated);

  // The finished episodes of `env`'s robot, in episode order. Unfinished episodes are dropped
  // and counted. With `raw` (a plain recording), an episode the recording joined late or that
  // lost a step or a message is dropped, counted and named in the report; without it (a
  // demonstration bag) such a gap is refused, naming the episode and step. Sizes and finiteness
  // are checked (InvalidArgument naming `what`, the episode, the step and the element).
  std::vector<Episode> Finish(const sim::EnvOptions& env, bool raw, const std::string& what,
                              AssemblyReport* report) const;

 private:
  struct Parts {
    std::vector<double> positions, full, action;
    double reward = 0;
    bool have_obs = false, have_full = false, have_action = false, have_info = false;
    bool terminated = false, truncated = false;
  };
  std::map<uint32_t, std::map<uint32_t, Parts>> steps_;
};

}  // namespace copycat::data
