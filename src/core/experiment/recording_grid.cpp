#include "copycat/experiment/recording_grid.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <map>

#include "copycat/common/check.h"
#include "copycat/common/paths.h"
#include "copycat/common/table.h"
#include "copycat/common/yaml_text.h"
#include "copycat/data/windows.h"
#include "copycat/eval/tracking.h"
#include "copycat/experiment/experiment.h"
#include "copycat/il/policy.h"
#include "copycat/il/trainer.h"

namespace copycat::experiment {

void RecordingGridOptions::Validate() const {
  COPYCAT_CHECK_ARG(!robot_file.empty(), "recording grid: no robot file");
  COPYCAT_CHECK_ARG(!demos.empty(), "recording grid: no demonstration bag");
  COPYCAT_CHECK_ARG(!methods.empty() && !seeds.empty(), "recording grid: no methods or no seeds");
  for (const auto& m : methods) il::FindMethod(m);  // names the known ones
  COPYCAT_CHECK_ARG(test_fraction > 0 && test_fraction < 1, "recording grid: test_fraction is ",
                    test_fraction, "; expected in (0, 1)");
}

namespace {

std::string CellDir(const std::string& out, const TrackingCell& c) {
  return StrCat(out, "/", c.method, "/seed", c.seed);
}

double Mean(const std::vector<double>& v) {
  double s = 0;
  for (double x : v) s += x;
  return v.empty() ? std::nan("") : s / static_cast<double>(v.size());
}

}  // namespace

std::vector<TrackingCell> RunRecordingGrid(const RecordingGridOptions& o, const data::DemoSet& demos,
                                           const std::string& out,
                                           const std::function<void(const std::string&)>& log) {
  o.Validate();
  COPYCAT_CHECK_ARG(!demos.env.robot_file.empty(), "recording grid: '", o.demos,
                    "' is not a recording of a robot file's robot (copycat import-bag --robot makes one)");
  const int n = static_cast<int>(demos.episodes.size());
  std::vector<TrackingCell> cells;
  for (const std::string& method : o.methods) {
    for (int64_t seed : o.seeds) {
      TrackingCell c;
      c.method = method;
      c.seed = seed;
      const std::string dir = CellDir(out, c);
      const std::string result = dir + "/result.yaml";
      if (FileExists(result)) {
        cells.push_back(LoadOptionsFile<TrackingCell>(result, "cell"));
        continue;
      }
      il::TrainOptions t = il::ResolveTrainOptions(method, "", demos.env.robot, o.iterations);
      t.seed = static_cast<uint64_t>(seed);
      t.split = data::DataSplit::kTrajectory;  // held-out trajectories to track
      t.test_fraction = o.test_fraction;
      const data::Split split = data::SplitByTrajectory(n, t.test_fraction, t.seed);
      COPYCAT_CHECK_ARG(!split.test.empty() && !split.train.empty(), "recording grid: '", o.demos, "' has ",
                        n, " trajectories, too few to hold one out at test_fraction ", t.test_fraction);
      MakeParentDirs(dir + "/policy.ckpt");
      const std::string policy_path = dir + "/policy.ckpt";
      const il::TrainResult r = il::TrainOrResume(demos, t, policy_path);
      auto policy = il::Policy::Load(policy_path);
      data::DemoSet run = demos;
      run.env.robot_file = o.robot_file;
      const eval::TrackingResult tr = eval::EvaluateTracking(run, split.test, *policy);
      const data::Windows w = data::MakeWindows(demos, split.test, policy->info().history);
      c.held_out = static_cast<int64_t>(split.test.size());
      c.policy_rmse = tr.policy_rmse;
      c.zero_rmse = tr.zero_rmse;
      c.replay_rmse = tr.replay_rmse;
      c.test_bc = w.size() > 0
                      ? static_cast<double>((policy->Act(w.obs) - w.act).colwise().squaredNorm().mean())
                      : std::nan("");
      c.iterations = t.iterations;
      c.train_seconds = r.seconds;
      YAML::Node doc;
      doc["cell"] = SaveOptions(c);
      WriteFileAtomic(result, EmitYaml(doc), "cell result");
      if (log) {
        log(
            Format("%s seed %lld: closed-loop RMSE %.4f (zero command %.4f, replay %.4f) on %lld held-out "
                   "trajectories -> %s",
                   method.c_str(), static_cast<long long>(seed), c.policy_rmse, c.zero_rmse, c.replay_rmse,
                   static_cast<long long>(c.held_out), result.c_str()));
      }
      cells.push_back(c);
    }
  }
  return cells;
}

std::string RecordingGridMarkdown(const RecordingGridOptions& o, const std::vector<TrackingCell>& cells) {
  std::map<std::string, std::vector<double>> rmse, zero, replay;
  for (const TrackingCell& c : cells) {
    rmse[c.method].push_back(c.policy_rmse);
    zero[c.method].push_back(c.zero_rmse);
    replay[c.method].push_back(c.replay_rmse);
  }
  std::vector<std::string> order(o.methods.begin(), o.methods.end());
  order.erase(
      std::remove_if(order.begin(), order.end(), [&](const std::string& m) { return rmse[m].empty(); }),
      order.end());
  std::stable_sort(order.begin(), order.end(),
                   [&](const std::string& a, const std::string& b) { return Mean(rmse[a]) < Mean(rmse[b]); });
  Table t(
      {"rank", "method", "seeds", "closed-loop RMSE", "95% interval", "zero command", "open-loop replay"});
  int rank = 0;
  for (const std::string& m : order) {
    const Interval ci = BootstrapMeanDifference(rmse[m], {0.0}, 0);
    t.AddRow({std::to_string(++rank), m, std::to_string(rmse[m].size()), Format("%.4f", Mean(rmse[m])),
              rmse[m].size() >= 2 ? Format("[%.4f, %.4f]", ci.low, ci.high) : "one seed",
              Format("%.4f", Mean(zero[m])), Format("%.4f", Mean(replay[m]))});
  }
  std::string md =
      StrCat("## Closed-loop tracking of the held-out demonstrations\n\n", "Robot file `", o.robot_file,
             "`, demonstrations `", o.demos,
             "`: the joint-position RMSE against each held-out demonstration, from its initial state, "
             "mean over seeds (lower is better).\n\n",
             t.ToMarkdown());
  if (!rmse["bc_oh"].empty()) {
    Table d({"method", "minus bc_oh", "95% interval", "verdict"});
    for (const std::string& m : order) {
      if (m == "bc_oh") continue;
      const Interval ci = BootstrapMeanDifference(rmse[m], rmse["bc_oh"], 1);
      const bool few = rmse[m].size() < 2 || rmse["bc_oh"].size() < 2;
      d.AddRow({m, Format("%+.4f", ci.estimate), Format("[%+.4f, %+.4f]", ci.low, ci.high),
                few           ? "too few seeds"
                : ci.high < 0 ? "lower (better)"
                : ci.low > 0  ? "higher (worse)"
                              : "level (interval spans 0)"});
    }
    md += "\n" + d.ToMarkdown();
  }
  return md;
}

}  // namespace copycat::experiment
