// Expert demonstrations in memory: whole episodes of the robot under a protocol, each step
// holding the positions-only observation the learner sees, the full state the expert saw,
// the action and the reward. Recorded in-process (no ROS); bags are written and read by the
// ROS glue (copycat_ros/demo_bag.h) from and into this form.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "copycat/sim/env.h"

namespace copycat::data {

struct Episode {
  Eigen::MatrixXd positions;  // positions_dim x T: o_t, observed before a_t
  Eigen::MatrixXd full;       // full_dim x T: s_t (what the expert acted on)
  Eigen::MatrixXd actions;    // act_dim x T: a_t
  Eigen::VectorXd rewards;    // T: reward of step t (protocol-scaled)
  bool terminated = false;    // ended by the robot's termination rule (else truncated)
  int length() const { return static_cast<int>(actions.cols()); }
};

struct DemoSet {
  sim::EnvOptions env;  // robot and protocol the episodes were recorded under
  uint64_t seed = 0;
  std::string expert_checksum;  // of the expert checkpoint file
  std::string expert_path;
  // false: the episodes come from a recording (data/recording.h) whose rewards are not known
  // (zero); a return or a normalised score of them means nothing.
  bool rewards_known = true;
  // Where episodes that were not recorded here came from (YAML text: the import's source,
  // options and report); empty for the package's own recordings.
  std::string provenance;
  std::vector<Episode> episodes;

  int64_t transitions() const;
  double mean_return() const;
  // A 64-bit hash (16 hex digits) of what a learner trains on: every episode's observations
  // and actions, bit for bit. Two recordings with the same seed and expert differ in it when
  // another machine's kernels rounded differently along the way.
  std::string ContentHash() const;
};

// Anything that maps a full observation to an action (the expert).
class FullStatePolicy {
 public:
  virtual ~FullStatePolicy() = default;
  virtual void Act(const double* full_obs, double* action) = 0;
};

// Rolls `policy` out from episode seeds MixSeed(seed, e) until at least `transitions`
// steps are recorded (whole episodes only).
// `progress` (optional) hears the transitions recorded so far after each episode.
DemoSet Record(const sim::EnvOptions& env, FullStatePolicy& policy, int64_t transitions, uint64_t seed,
               const std::function<void(int64_t transitions)>& progress = nullptr);

// The first whole episodes of `set` that hold at least `transitions` steps (all of them if it
// holds fewer): what Record(..., transitions, seed) would have recorded with the same seed.
DemoSet FirstEpisodes(const DemoSet& set, int64_t transitions);

// The package version and MuJoCo version, for metadata.
std::string SoftwareVersion();

// The bag metadata (DESIGN §4): env, protocol, seed, expert checksum, resolved options,
// software and MuJoCo versions, sizes. YAML text.
std::string Metadata(const DemoSet& set);

}  // namespace copycat::data
