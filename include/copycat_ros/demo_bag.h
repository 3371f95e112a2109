// Demonstration bags: the one definition of their topics and messages, written by
// `copycat record` and the demo_recorder node alike, read by the trainer.
//
// Topics (per control step k of episode e, stamped with a run-wide increasing sim time):
//   observation (copycat_imitation/Observation)  o_k, positions only
//   full_state  (copycat_imitation/FullState)    s_k, what the expert acted on
//   action      (copycat_imitation/Action)       a_k
//   step_info   (copycat_imitation/StepInfo)     reward of step k, terminated/truncated;
//                                                its `step` is k + 1 (actions taken)
//   /copycat/metadata (std_msgs/String): YAML from data::Metadata(), written first when the bag
//                     is opened (so a bag from a killed recorder, once `rosbag reindex`ed,
//                     still reads back: episodes end at the step_info that says so) and
//                     again with the final counts at Close; the reader takes the last.
#pragma once

#include <rosbag/bag.h>

#include <memory>
#include <string>
#include <vector>

#include "copycat/data/demonstrations.h"
#include "copycat/data/step_assembly.h"

namespace copycat_ros {

inline constexpr char kMetadataTopic[] = "/copycat/metadata";

// Writes steps as they come into `<path>.partial` and renames it to `path` at Close, so an
// existing bag at `path` is untouched until a new one is complete. Any write failure (a full
// disk, a file-size limit: SIGXFSZ should be ignored so the write fails with EFBIG) throws
// InvalidArgument with one line naming the bag, and removes the partial file. A writer
// destroyed without Close (an exception elsewhere) closes and keeps `<path>.partial`. Chunks of
// 64 KiB reach the disk as they fill, so a killed writer loses at most the last one.
class DemoBagWriter {
 public:
  // Opens `<path>.partial` and writes `metadata_yaml` first. dt_s: the control period.
  DemoBagWriter(const std::string& path, double dt_s, const std::string& metadata_yaml);
  ~DemoBagWriter();
  void WriteStep(uint32_t episode, uint32_t step, const Eigen::VectorXd& positions,
                 const Eigen::VectorXd& full, const Eigen::VectorXd& action, double reward, bool terminated,
                 bool truncated);
  // Every step of a finished episode (the demo_recorder writes whole episodes only).
  void WriteEpisode(uint32_t episode, const copycat::data::Episode& ep);
  // Writes the final metadata, closes and renames the bag into place.
  void Close(const std::string& metadata_yaml);
  const std::string& partial_path() const { return partial_; }

 private:
  [[noreturn]] void Fail(const std::string& what, const std::exception& e);
  // Held by pointer: after a failed write rosbag's own destructor would throw again (and
  // terminate), so a failed bag object is released, not destroyed.
  std::unique_ptr<rosbag::Bag> bag_;
  std::string path_, partial_;
  double dt_s_;
  uint64_t ticks_ = 0;
  bool open_ = false;
};

void WriteDemoBag(const std::string& path, const copycat::data::DemoSet& set);

// What was dropped (data/step_assembly.h), and how many messages were read.
struct BagReadReport : copycat::data::AssemblyReport {
  int64_t messages = 0;
};

// Opens `path` for reading after checking that it is a bag whose records fit the file (a crafted
// length field cannot make rosbag allocate what it claims). InvalidArgument naming the bag: it
// does not exist (and, where `<path>.partial` does, how to recover it), is a directory, is
// unindexed (run `rosbag reindex`), or is not a bag.
void OpenBagForReading(const std::string& path, rosbag::Bag* bag);

// Reads a demonstration bag. Throws copycat::InvalidArgument naming the bag and the
// problem (not a bag, unindexed/truncated: run `rosbag reindex`, missing metadata,
// inconsistent sizes, a step missing one of its four messages).
//
// With `raw_env`, the bag is a plain `rosbag record` of the package's topics (under any
// namespace; matched by message type): it needs no metadata (the robot is `raw_env`'s), an
// episode the recording joined late or left early is dropped and counted, and so is an episode
// with a step missing inside it (a message the recording lost), named with that step in
// BagReadReport::dropped. In a demonstration bag such a gap is refused, naming episode and step.
copycat::data::DemoSet ReadDemoBag(const std::string& path, BagReadReport* report = nullptr,
                                   const copycat::sim::EnvOptions* raw_env = nullptr);

}  // namespace copycat_ros
