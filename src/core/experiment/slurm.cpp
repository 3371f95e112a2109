#include "copycat/experiment/slurm.h"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>

#include "copycat/common/check.h"
#include "copycat/common/paths.h"
#include "copycat/common/subprocess.h"
#include "copycat/common/table.h"

namespace copycat::experiment {
namespace {

double Median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  const size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

// An sbatch argument that goes on a `#SBATCH` line: one line, no leading/trailing blanks.
void CheckDirective(const std::string& what, const std::string& value) {
  COPYCAT_CHECK_ARG(value.find_first_of("\n\r") == std::string::npos, "slurm: ", what, " '", value,
                    "' holds a line break; expected one sbatch argument");
}

}  // namespace

TrainRates TrainRates::Load(const std::string& path) {
  YAML::Node root;
  try {
    root = YAML::LoadFile(path);
  } catch (const YAML::Exception& e) {
    throw InvalidArgument(StrCat("train rates '", path, "': cannot be read as YAML (", e.what(), ")"));
  }
  const YAML::Node r = root["train_rates"];
  COPYCAT_CHECK_ARG(r.IsMap(), "train rates '", path, "': expected a map under 'train_rates'");
  TrainRates rates;
  for (const auto& kv : r) {
    const std::string key = kv.first.as<std::string>();
    COPYCAT_CHECK_ARG(key == "its_per_s" || key == "overhead_seconds", "train rates '", path,
                      "': unknown key '", key, "'; expected its_per_s, overhead_seconds");
  }
  COPYCAT_CHECK_ARG(r["its_per_s"].IsMap() && r["its_per_s"].size() > 0, "train rates '", path,
                    "': its_per_s must be a non-empty map method -> iterations/s");
  try {
    for (const auto& kv : r["its_per_s"])
      rates.its_per_s[kv.first.as<std::string>()] = kv.second.as<double>();
    if (r["overhead_seconds"]) rates.overhead_seconds = r["overhead_seconds"].as<double>();
  } catch (const YAML::Exception&) {
    throw InvalidArgument(StrCat("train rates '", path, "': rates and overhead_seconds must be numbers"));
  }
  for (const auto& [method, rate] : rates.its_per_s) {
    COPYCAT_CHECK_ARG(std::isfinite(rate) && rate > 0, "train rates '", path, "': ", method, " is ", rate,
                      "; expected iterations/s > 0");
  }
  COPYCAT_CHECK_ARG(std::isfinite(rates.overhead_seconds) && rates.overhead_seconds >= 0, "train rates '",
                    path, "': overhead_seconds must be >= 0");
  return rates;
}

std::string TrainRates::ToYaml(const std::string& comment) const {
  std::string text;
  for (size_t start = 0; start < comment.size();) {
    const size_t nl = comment.find('\n', start);
    text += "# " + comment.substr(start, nl == std::string::npos ? std::string::npos : nl - start) + "\n";
    if (nl == std::string::npos) break;
    start = nl + 1;
  }
  text += "train_rates:\n  its_per_s:\n";
  for (const auto& [method, rate] : its_per_s) text += Format("    %s: %.0f\n", method.c_str(), rate);
  text += Format("  overhead_seconds: %.0f\n", overhead_seconds);
  return text;
}

double EstimateCellMinutes(const ExperimentOptions& o, const GridCell& c,
                           const std::vector<CellStatus>& status, const TrainRates& rates) {
  std::vector<double> same, method, overhead;
  for (const auto& s : status) {
    if (s.state != CellState::kFinished || !(s.result.train_iterations_per_s > 0)) continue;
    if (s.cell.method == c.method) {
      method.push_back(s.result.train_iterations_per_s);
      if (s.cell.robot == c.robot) same.push_back(s.result.train_iterations_per_s);
    }
    overhead.push_back(std::max(0.0, s.result.cell_seconds - s.result.train_seconds));
  }
  double rate = 0;
  if (!same.empty()) {
    rate = Median(same);
  } else if (!method.empty()) {
    rate = Median(method);
  } else {
    COPYCAT_CHECK_ARG(!rates.its_per_s.empty(), "slurm: no train rates to estimate the time limit from");
    const auto it = rates.its_per_s.find(c.method.rfind("dagger_", 0) == 0 ? "bc_oh" : c.method);
    if (it != rates.its_per_s.end()) {
      rate = it->second;
    } else {
      rate = rates.its_per_s.begin()->second;
      for (const auto& kv : rates.its_per_s) rate = std::min(rate, kv.second);
    }
  }
  const double besides = overhead.empty() ? rates.overhead_seconds : Median(overhead);
  return (static_cast<double>(CellIterations(o, c)) / rate + besides) / 60;
}

std::string SlurmTimeLimit(double minutes) {
  COPYCAT_CHECK_ARG(std::isfinite(minutes) && minutes > 0, "slurm: a time limit of ", minutes,
                    " minutes; expected > 0");
  const auto m = static_cast<long long>(std::ceil(minutes));
  return Format("%lld-%02lld:%02lld:00", m / 1440, (m / 60) % 24, m % 60);
}

std::string ParseSbatchJobId(const std::string& output) {
  std::string id;
  for (char ch : output) {
    if (ch >= '0' && ch <= '9') {
      id += ch;
    } else if (!id.empty()) {
      break;
    }
  }
  COPYCAT_CHECK_ARG(!id.empty(), "slurm: sbatch printed no job id (its output: '", output, "')");
  return id;
}

SlurmPlan PlanSlurm(const ExperimentOptions& o, const std::vector<CellStatus>& status, const SlurmOptions& s,
                    const TrainRates& rates) {
  COPYCAT_CHECK_ARG(
      !s.copycat.empty() && !s.config.empty() && !s.out.empty() && s.out[0] == '/',
      "slurm: the copycat path, the options file and an absolute output directory are required");
  COPYCAT_CHECK_ARG(s.max_parallel >= 0, "slurm: --max-parallel is ", s.max_parallel,
                    "; expected >= 0 (0: no limit)");
  COPYCAT_CHECK_ARG(s.margin >= 1, "slurm: the time margin is ", s.margin, "; expected >= 1");
  COPYCAT_CHECK_ARG(s.time_per_cell_minutes >= 0, "slurm: --time-per-cell is ", s.time_per_cell_minutes,
                    "; expected minutes > 0 (or 0: estimate)");
  CheckDirective("--partition", s.partition);
  CheckDirective("--account", s.account);
  CheckDirective("--mem", s.mem);
  for (const auto& e : s.extra) {
    CheckDirective("--sbatch-arg", e);
    COPYCAT_CHECK_ARG(!e.empty() && e[0] == '-', "slurm: --sbatch-arg '", e,
                      "': expected an sbatch option (-x or --xyz=...)");
  }

  SlurmPlan plan;
  double longest = 0;
  for (const auto& st : status) {
    if (st.state == CellState::kFinished || st.state == CellState::kRunning) continue;
    plan.cells.push_back(st.cell);
    longest = std::max(longest, EstimateCellMinutes(o, st.cell, status, rates));
    if (!ExpertReferenceComplete(o, s.out, st.cell.robot)) plan.prepare = true;
  }
  COPYCAT_CHECK_ARG(!plan.cells.empty(), "slurm: no cell to submit (every cell is finished or running)");
  plan.minutes_per_task =
      s.time_per_cell_minutes > 0 ? s.time_per_cell_minutes : std::max(10.0, std::ceil(longest * s.margin));

  std::string directives;
  if (!s.partition.empty()) directives += "#SBATCH --partition=" + s.partition + "\n";
  if (!s.account.empty()) directives += "#SBATCH --account=" + s.account + "\n";
  if (!s.mem.empty()) directives += "#SBATCH --mem=" + s.mem + "\n";
  for (const auto& e : s.extra) directives += "#SBATCH " + e + "\n";
  const std::string run = StrCat(QuoteCommand({s.copycat}), " experiment --config ", QuoteCommand({s.config}),
                                 " --out ", QuoteCommand({s.out}), " --no-plot");

  std::string table;
  plan.cells_table = "task\tcell\trobot\tmethod\tseed\n";
  for (size_t t = 0; t < plan.cells.size(); ++t) {
    const GridCell& c = plan.cells[t];
    table += (t ? " " : "") + std::to_string(c.index);
    plan.cells_table += StrCat(t, "\t", c.index, "\t", c.robot, "\t", c.method, "\t", c.seed, "\n");
  }
  const std::string array = Format("0-%zu", plan.cells.size() - 1) +
                            (s.max_parallel > 0 ? Format("%%%d", s.max_parallel) : std::string());
  plan.array_script = StrCat(
      "#!/bin/bash\n"
      "# copycat_imitation: ",
      plan.cells.size(), " cells of the grid in ", s.out,
      ", one per array task\n"
      "# (written by `copycat experiment --launcher slurm`; the task -> cell table is also in cells.tsv).\n"
      "#SBATCH --job-name=copycat-grid\n"
      "#SBATCH --array=",
      array, "\n",
      "#SBATCH --ntasks=1\n"
      "#SBATCH --cpus-per-task=1\n"
      "#SBATCH --time=",
      SlurmTimeLimit(plan.minutes_per_task), "\n", directives,
      "set -euo pipefail\n"
      "cells=(",
      table, ")\n",
      "cell=\"${cells[$SLURM_ARRAY_TASK_ID]:?no cell for array task $SLURM_ARRAY_TASK_ID}\"\n"
      "exec ",
      run, " --cell \"$cell\"\n");
  plan.prepare_script = StrCat(
      "#!/bin/bash\n"
      "# copycat_imitation: the demonstrations and expert references of the grid in ",
      s.out,
      "\n# (the array depends on this job).\n"
      "#SBATCH --job-name=copycat-prepare\n"
      "#SBATCH --ntasks=1\n"
      "#SBATCH --cpus-per-task=",
      o.jobs, "\n", "#SBATCH --time=", SlurmTimeLimit(std::max(60.0, plan.minutes_per_task)), "\n",
      directives,
      "set -euo pipefail\n"
      "exec ",
      run, " --prepare\n");
  return plan;
}

}  // namespace copycat::experiment
