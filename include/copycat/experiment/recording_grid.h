// The experiment grid on your own robot (issue 40): a robot file and an imported demonstration
// bag as the source (copycat import-bag --robot), methods x seeds, each cell trained on the
// bag's training trajectories and scored by closed-loop tracking of its held-out ones
// (eval/tracking.h), with the zero command and the open-loop replay beside it. No reward is
// needed. The report ranks the methods by their closed-loop RMSE, mean over seeds with a 95%
// bootstrap interval, and gives each one's difference from BC-OH with its interval.
//
// Cells: <out>/<method>/seed<k>/result.json once finished (never redone, so a rerun resumes),
// the policy and its training state beside it (an interrupted cell continues from its last
// report, il::TrainOrResume).
#pragma once

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "copycat/common/options.h"
#include "copycat/data/demonstrations.h"

namespace copycat::experiment {

struct RecordingGridOptions {
  std::string robot_file;  // the robot file the bag was imported for
  std::string demos;       // the demonstration bag
  std::vector<std::string> methods = {"bc_so", "bc_oh", "fca"};
  std::vector<int64_t> seeds = {0, 1, 2, 3, 4};
  int64_t iterations = 0;      // per cell; 0: each method config's own
  double test_fraction = 0.2;  // of the trajectories, held out per seed (split with the seed)

  template <typename Self, typename V>
  static void Fields(Self& self, V& v) {
    v("robot_file", self.robot_file);
    v("demos", self.demos);
    v("methods", self.methods);
    v("seeds", self.seeds);
    v("iterations", self.iterations);
    v("test_fraction", self.test_fraction);
  }
  void Validate() const;
};

struct TrackingCell {
  std::string method;
  int64_t seed = 0;
  int64_t held_out = 0;  // trajectories tracked
  double policy_rmse = 0, zero_rmse = 0, replay_rmse = 0;
  double test_bc = 0;  // held-out BC loss
  int64_t iterations = 0;
  double train_seconds = 0;

  template <typename Self, typename V>
  static void Fields(Self& self, V& v) {
    v("method", self.method);
    v("seed", self.seed);
    v("held_out", self.held_out);
    v("policy_rmse", self.policy_rmse);
    v("zero_rmse", self.zero_rmse);
    v("replay_rmse", self.replay_rmse);
    v("test_bc", self.test_bc);
    v("iterations", self.iterations);
    v("train_seconds", self.train_seconds);
  }
  void Validate() const {}
};

// Runs the cells not finished yet under `out` (in order: methods, then seeds) and returns
// every cell's result. `demos` is the bag's content (the ROS glue reads it). `log` hears a line
// per cell.
std::vector<TrackingCell> RunRecordingGrid(const RecordingGridOptions& options, const data::DemoSet& demos,
                                           const std::string& out,
                                           const std::function<void(const std::string&)>& log);

// The report: per method the closed-loop RMSE (mean over seeds, 95% bootstrap interval, the
// zero command's and the replay's beside it), ranked best first, then each method minus BC-OH
// with its interval ("lower" when the whole interval is below 0). Markdown.
std::string RecordingGridMarkdown(const RecordingGridOptions& options,
                                  const std::vector<TrackingCell>& cells);

}  // namespace copycat::experiment
