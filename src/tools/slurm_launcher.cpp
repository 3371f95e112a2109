#include "slurm_launcher.h"

#include <limits.h>
#include <unistd.h>
#include <yaml-cpp/yaml.h>

#include <chrono>
#include <ctime>
#include <fstream>
#include <iostream>
#include <sstream>
#include <thread>

#include "copycat/common/check.h"
#include "copycat/common/options.h"
#include "copycat/common/paths.h"
#include "copycat/common/subprocess.h"
#include "copycat/common/table.h"
#include "copycat/experiment/slurm.h"

namespace copycat::cli {
namespace {

std::string Absolute(const std::string& path) {
  char resolved[PATH_MAX];
  COPYCAT_CHECK_ARG(::realpath(path.c_str(), resolved) != nullptr, "copycat experiment: --out '", path,
                    "' cannot be resolved to an absolute path");
  return resolved;
}

std::string Submit(std::vector<std::string> cmd) {
  std::string output;
  const int rc = RunProcessCapture(cmd, &output);
  COPYCAT_CHECK_ARG(rc != -1,
                    "copycat experiment: cannot run sbatch (is Slurm installed and on PATH? "
                    "scripts/slurm_local.sh start brings up a single-node one)");
  COPYCAT_CHECK_ARG(rc == 0, "copycat experiment: ", QuoteCommand(cmd), " failed with status ", rc,
                    " (its message is above)");
  return experiment::ParseSbatchJobId(output);
}

// Whether squeue still lists any of `ids` (pending, running or completing). squeue refuses
// an id once its job is purged, so when asked by id fails, all jobs are listed instead.
bool Listed(const std::vector<std::string>& ids, bool* ok) {
  std::string joined, output;
  for (const auto& id : ids) joined += (joined.empty() ? "" : ",") + id;
  *ok = true;
  if (RunProcessCapture({"squeue", "-h", "-j", joined, "-o", "%i"}, &output) == 0) {
    return output.find_first_not_of(" \n") != std::string::npos;
  }
  if (RunProcessCapture({"squeue", "-h", "-o", "%i"}, &output) != 0) {
    *ok = false;
    return true;
  }
  std::istringstream lines(output);
  for (std::string line; std::getline(lines, line);) {
    for (const auto& id : ids) {
      if (line == id || line.rfind(id + "_", 0) == 0) return true;
    }
  }
  return false;
}

// Blocks until squeue lists none of `ids`, printing the grid's counts when they change.
void WaitForJobs(const std::vector<std::string>& ids, const experiment::ExperimentOptions& o,
                 const std::string& out, double poll_seconds) {
  std::string last;
  for (int failures = 0;;) {
    bool ok = true;
    if (!Listed(ids, &ok)) return;
    failures = ok ? 0 : failures + 1;
    COPYCAT_CHECK_ARG(failures < 30,
                      "copycat experiment --wait: squeue keeps failing; the jobs may still run: "
                      "check with squeue, then copycat experiment --status");
    const std::string counts = experiment::GridStatusText(experiment::GridStatus(o, out));
    const std::string first = counts.substr(0, counts.find('\n'));
    if (first != last) std::cerr << "experiment: " << first << std::endl;
    last = first;
    std::this_thread::sleep_for(std::chrono::duration<double>(poll_seconds));
  }
}

}  // namespace

int LaunchSlurm(const experiment::ExperimentOptions& o, const std::string& out_arg, const Args& args) {
  MakeDirs(out_arg);
  const std::string out = Absolute(out_arg);
  const std::string dir = out + "/slurm";
  MakeDirs(dir + "/logs");

  YAML::Node root;
  root["experiment"] = SaveOptions(o);
  YAML::Emitter emitter;
  emitter << root;
  WriteFileAtomic(dir + "/experiment.yaml",
                  StrCat("# The grid's effective options, read by every Slurm task (copycat experiment "
                         "--launcher slurm).\n",
                         emitter.c_str(), "\n"),
                  "slurm options");

  experiment::SlurmOptions s;
  s.copycat = ExecutablePath();  // what the tasks run (on a cluster: a path every node sees)
  s.config = dir + "/experiment.yaml";
  s.out = out;
  s.max_parallel = static_cast<int>(args.GetInt("max-parallel"));
  s.partition = args.Get("partition");
  s.account = args.Get("account");
  s.mem = args.Get("mem");
  s.extra = args.GetAll("sbatch-arg");
  if (args.Has("time-per-cell")) {
    s.time_per_cell_minutes = args.GetDouble("time-per-cell");
    COPYCAT_CHECK_ARG(s.time_per_cell_minutes > 0, "copycat experiment: --time-per-cell is ",
                      s.time_per_cell_minutes, "; expected minutes > 0");
  }
  const double poll = args.GetDouble("poll");
  COPYCAT_CHECK_ARG(poll > 0, "copycat experiment: --poll is ", poll, "; expected seconds > 0");
  const experiment::TrainRates rates =
      experiment::TrainRates::Load(args.Has("rates") ? args.Get("rates") : FindDataFile(args.Get("rates")));

  const auto status = experiment::GridStatus(o, out);
  int unfinished = 0, running = 0;
  for (const auto& st : status) {
    unfinished += st.state != experiment::CellState::kFinished;
    running += st.state == experiment::CellState::kRunning;
  }
  if (unfinished == running) {
    std::cerr << "experiment: nothing to submit: " << experiment::GridStatusText(status);
    if (!args.Has("wait") || running > 0) return 0;
    std::cout << experiment::ResultsMarkdown(experiment::CollectExperiment(o, out));
    return 0;
  }
  const experiment::SlurmPlan plan = experiment::PlanSlurm(o, status, s, rates);
  WriteFileAtomic(dir + "/array.sbatch", plan.array_script, "slurm script");
  WriteFileAtomic(dir + "/cells.tsv", plan.cells_table, "slurm cell table");
  if (plan.prepare) WriteFileAtomic(dir + "/prepare.sbatch", plan.prepare_script, "slurm script");

  const std::vector<std::string> prepare = {
      "sbatch", "--parsable", "--output=" + dir + "/logs/prepare_%j.log", dir + "/prepare.sbatch"};
  std::vector<std::string> array = {"sbatch", "--parsable", "--output=" + dir + "/logs/cell_%A_%a.log"};
  std::cerr << Format(
      "experiment: %zu cells as one Slurm array (time limit %s per task%s) -> %s/array.sbatch\n",
      plan.cells.size(), experiment::SlurmTimeLimit(plan.minutes_per_task).c_str(),
      s.max_parallel > 0 ? Format(", %d at once", s.max_parallel).c_str() : "", dir.c_str());
  if (running > 0) std::cerr << "experiment: " << running << " running cells are left to their processes\n";
  if (args.Has("dry-run")) {
    if (plan.prepare) {
      std::cout << "PREPARE=$(" << QuoteCommand(prepare) << ")\n";
      array.push_back("--dependency=afterok:$PREPARE");
      array.push_back("--kill-on-invalid-dep=yes");
    }
    array.push_back(dir + "/array.sbatch");
    std::string line = QuoteCommand(array);
    const std::string quoted = "'--dependency=afterok:$PREPARE'";
    const auto at = line.find(quoted);
    if (at != std::string::npos) line.replace(at, quoted.size(), "\"--dependency=afterok:$PREPARE\"");
    std::cout << line << "\n";
    return 0;
  }

  std::vector<std::string> jobs;
  if (plan.prepare) {
    jobs.push_back(Submit(prepare));
    std::cout << "prepare job " << jobs.back() << "\n";
    array.push_back("--dependency=afterok:" + jobs.back());
    array.push_back("--kill-on-invalid-dep=yes");
  }
  array.push_back(dir + "/array.sbatch");
  jobs.push_back(Submit(array));
  std::cout << "array job " << jobs.back() << " (" << plan.cells.size() << " tasks)" << std::endl;
  {
    std::ofstream log(dir + "/submissions.log", std::ios::app);
    log << std::time(nullptr) << "\tjobs " << jobs.front() << (jobs.size() > 1 ? "," + jobs.back() : "")
        << "\t" << plan.cells.size() << " cells\n";
  }
  if (!args.Has("wait")) return 0;

  WaitForJobs(jobs, o, out, poll);
  const experiment::ExperimentSummary summary = experiment::CollectExperiment(o, out);
  std::cout << experiment::ResultsMarkdown(summary);
  const auto after = experiment::GridStatus(o, out);
  int left = 0;
  for (const auto& c : plan.cells)
    left += after[static_cast<size_t>(c.index)].state != experiment::CellState::kFinished;
  std::cerr << "experiment: " << experiment::GridStatusText(after);
  if (left > 0) {
    std::cerr << "experiment: " << left << " of the " << plan.cells.size()
              << " submitted cells did not finish (logs in " << dir << "/logs; re-run to resubmit them)\n";
    return 1;
  }
  return 0;
}

}  // namespace copycat::cli
