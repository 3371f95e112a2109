// Demonstration bags: the one definition of their topics and messages, written by
// `copycat record` and the demo_recorder node alike, read by the trainer.
//
// Topics (per control step k of episode e, stamped with a run-wide increasing sim time):
//   observation (copycat_imitation/Observation)  o_k, positions only
//   full_state  (copycat_imitation/FullState)    s_k, what the expert acted on
//   action      (copycat_imitation/Action)       a_k
//   step_info   (copycat_imitation/StepInfo)     reward of step k, terminated/truncated;
//                                                its `step` is k + 1 (actions taken)
//   /copycat/metadata (std_msgs/String, once, first): YAML from data::Metadata()
#pragma once

#include <rosbag/bag.h>

#include <memory>
#include <string>

#include "copycat/data/demonstrations.h"

namespace copycat_ros {

inline constexpr char kMetadataTopic[] = "/copycat/metadata";

// Writes steps as they come; the metadata (which counts them) is written on Close, stamped
// before every step so it reads first. A writer destroyed without Close leaves a bag the
// reader rejects for its missing metadata.
class DemoBagWriter {
 public:
  // Opens (truncates) the bag. dt_s: the control period (the stamps' spacing).
  DemoBagWriter(const std::string& path, double dt_s);
  ~DemoBagWriter();
  void WriteStep(uint32_t episode, uint32_t step, const Eigen::VectorXd& positions,
                 const Eigen::VectorXd& full, const Eigen::VectorXd& action, double reward, bool terminated,
                 bool truncated);
  // Every step of a finished episode (the demo_recorder writes whole episodes only).
  void WriteEpisode(uint32_t episode, const copycat::data::Episode& ep);
  void Close(const std::string& metadata_yaml);

 private:
  rosbag::Bag bag_;
  std::string path_;
  double dt_s_;
  uint64_t ticks_ = 0;
  bool open_ = false;
};

void WriteDemoBag(const std::string& path, const copycat::data::DemoSet& set);

struct BagReadReport {
  int64_t messages = 0;
  int dropped_unfinished_episodes = 0;  // an episode without its final step (recorder stopped)
};

// Reads a demonstration bag. Throws copycat::InvalidArgument naming the bag and the
// problem (not a bag, unindexed/truncated: run `rosbag reindex`, missing metadata,
// inconsistent sizes, a step missing one of its four messages).
copycat::data::DemoSet ReadDemoBag(const std::string& path, BagReadReport* report = nullptr);

}  // namespace copycat_ros
