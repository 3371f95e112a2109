// `copycat experiment`: the robot x method x seed grid (core experiment/), with the
// demonstrations recorded once per robot into bags through the ROS glue and the plots drawn
// by scripts/plot_results.py. Runs here (all cells, a shard or one cell), or writes the grid
// as a Slurm job array and submits it (slurm_launcher.cpp).
#include <unistd.h>

#include <cstdlib>
#include <iostream>
#include <sstream>

#include "cli_args.h"
#include "commands.h"
#include "copycat/common/check.h"
#include "copycat/common/options.h"
#include "copycat/common/paths.h"
#include "copycat/common/subprocess.h"
#include "copycat/common/table.h"
#include "copycat/experiment/experiment.h"
#include "copycat/experiment/recording_grid.h"
#include "copycat_ros/demo_bag.h"
#include "demo_source.h"
#include "slurm_launcher.h"

namespace copycat::cli {
namespace {

// The claim label of a Slurm task ("slurm job 12_3"), empty elsewhere.
std::string SlurmLabel() {
  const char* array = std::getenv("SLURM_ARRAY_JOB_ID");
  const char* task = std::getenv("SLURM_ARRAY_TASK_ID");
  const char* job = std::getenv("SLURM_JOB_ID");
  if (array != nullptr && task != nullptr) return StrCat("slurm job ", array, "_", task);
  if (job != nullptr) return StrCat("slurm job ", job);
  return "";
}

std::string DemoBagPath(const std::string& out, const std::string& robot, const std::string& expert,
                        int64_t transitions, uint64_t seed) {
  const std::string stem = expert.substr(expert.find_last_of('/') + 1);
  return Format("%s/demos/%s_%s_%lld_seed%llu.bag", out.c_str(), robot.c_str(),
                stem.substr(0, stem.size() - 5).c_str(), static_cast<long long>(transitions),
                static_cast<unsigned long long>(seed));
}

void Plot(const std::string& out) {
  const std::string script = DataRoot() + "/scripts/plot_results.py";
  const std::vector<std::string> cmd = {"/usr/bin/python3", script, out + "/results.csv", out};
  if (FileExists(script) && RunProcess(cmd) != 0) {
    std::cerr << "experiment: plotting failed (results are written; run: " << QuoteCommand(cmd) << ")"
              << std::endl;
  }
}

}  // namespace

namespace {

std::vector<std::string> SplitList(const std::string& text) {
  std::vector<std::string> out;
  std::stringstream list(text);
  for (std::string m; std::getline(list, m, ',');) {
    if (!m.empty()) out.push_back(m);
  }
  return out;
}

// experiment --robot --demos: the grid on a recording of your own robot (recording_grid.h).
int ExperimentOnRecording(const Args& args) {
  experiment::RecordingGridOptions o;
  o.robot_file = args.Get("robot");
  COPYCAT_CHECK_ARG(args.Has("demos"), "copycat experiment: --robot needs --demos (copycat import-bag --robot makes them)");
  o.demos = args.Get("demos");
  if (args.Has("methods")) o.methods = SplitList(args.Get("methods"));
  if (args.Has("seeds")) {
    o.seeds.clear();
    for (const std::string& k : SplitList(args.Get("seeds"))) {
      char* end = nullptr;
      const long long v = std::strtoll(k.c_str(), &end, 10);
      COPYCAT_CHECK_ARG(end != k.c_str() && *end == '\0' && v >= 0, "copycat experiment: --seeds has '", k,
                        "'; expected comma-separated seeds >= 0");
      o.seeds.push_back(v);
    }
  }
  if (args.Has("iterations")) o.iterations = args.GetInt("iterations");
  o.Validate();
  const data::DemoSet demos = copycat_ros::ReadDemoBag(o.demos);
  const std::string out = args.Get("out");
  const auto cells = experiment::RunRecordingGrid(o, demos, out, [](const std::string& line) {
    std::cerr << "copycat experiment: " << line << "\n";
  });
  const std::string md = experiment::RecordingGridMarkdown(o, cells);
  WriteFileAtomic(out + "/results.md", md, "results");
  std::cout << md;
  return 0;
}

}  // namespace

int RunExperiment(const std::vector<std::string>& argv) {
  Args args(
      "experiment",
      "Runs a grid robot x method x seed (section `experiment` of --config, keys:\n"
      "copycat::experiment::ExperimentOptions): for each cell, trains the method on the\n"
      "robot's demonstrations, evaluates the kept checkpoints (the paper's averaging),\n"
      "measures action predictability and the adversary probe, and writes\n"
      "<out>/<robot>/<method>/seed<k>/result.json. Finished cells are never redone, so\n"
      "re-running resumes. Demonstrations are recorded once per robot into\n"
      "<out>/demos/ (paper protocol, the expert of the grid's demonstration source,\n"
      "experiment.source: config/sources/<name>.yaml; default `paper`). Ends by writing\n"
      "results.csv, results.json, results.md and the plots, and prints results.md: the\n"
      "grid's cells, then any others in <out> (e.g. the DAgger rows of another config).\n"
      "\n"
      "Several processes may share --out (shards on machines with a shared filesystem,\n"
      "Slurm array tasks, a local run): each cell is claimed by a lock file in its\n"
      "directory, so no cell runs twice at once; the claim of a dead process is taken over.\n"
      "Cells are numbered in the grid's canonical order (robots, methods, seeds as listed).\n"
      "On a cluster: --launcher slurm (docs/cluster.md).",
      {{"config", "grid YAML", true, "config/experiments/table1.yaml"},
       {"robot",
        "a robot file: the grid on a recording of it instead (--demos; methods x --seeds, each scored by "
        "closed-loop tracking of its held-out trajectories; docs/your_robot.md)",
        true, ""},
       {"demos", "with --robot: the demonstration bag (copycat import-bag --robot)", true, ""},
       {"seeds", "with --robot: comma-separated seeds", true, "0,1,2,3,4"},
       {"out", "output directory", true, "runs/experiment"},
       {"jobs", "override experiment.jobs (cells at once)", true, ""},
       {"source", "override experiment.source (config/sources/<name>.yaml)", true, ""},
       {"methods", "override experiment.methods (comma-separated)", true, ""},
       {"iterations", "override experiment.iterations", true, ""},
       {"precision", "override experiment.precision: fp32 or bf16 (bf16 needs AVX512_BF16)", true, ""},
       {"report", "run nothing: rebuild the results and plots from the finished cells in --out", false, ""},
       {"no-plot", "skip scripts/plot_results.py", false, ""},
       {"shard", "K/N: run only the cells whose index is K mod N", true, ""},
       {"cell", "run exactly the cell with this index (what a Slurm array task runs)", true, ""},
       {"prepare", "only record the demonstrations and evaluate the experts", false, ""},
       {"list", "print every cell: index, robot, method, seed, state", false, ""},
       {"status", "print finished / running (host) / failed (last error) / left, and an ETA", false, ""},
       {"launcher", "local, or slurm: write <out>/slurm/array.sbatch and submit it", true, "local"},
       {"max-parallel", "slurm: array tasks at once (%M; 0: no limit)", true, "0"},
       {"partition", "slurm: --partition", true, ""},
       {"account", "slurm: --account", true, ""},
       {"mem", "slurm: --mem per task, e.g. 4G (docs/cluster.md has measured sizes)", true, ""},
       {"sbatch-arg", "slurm: one more sbatch argument (repeatable), e.g. --qos=long", true, ""},
       {"time-per-cell", "slurm: the tasks' time limit in minutes (default: estimated)", true, ""},
       {"rates", "slurm: iteration rates for the estimate (copycat bench train --rates-out)", true,
        "config/cluster/train_rates.yaml"},
       {"dry-run", "slurm: write the scripts, print the sbatch commands, submit nothing", false, ""},
       {"wait", "slurm: block until the jobs end, then build the report", false, ""},
       {"poll", "slurm --wait: seconds between squeue polls", true, "10"}});
  if (!args.ParseOrPrintHelp(argv)) return 0;
  if (args.Has("robot")) return ExperimentOnRecording(args);
  COPYCAT_CHECK_ARG(!args.Has("demos") && !args.Has("seeds"),
                    "copycat experiment: --demos and --seeds go with --robot (a grid's seeds are its config's)");
  const std::string config = args.Has("config") ? args.Get("config") : FindDataFile(args.Get("config"));
  experiment::ExperimentOptions o = LoadOptionsFile<experiment::ExperimentOptions>(config, "experiment");
  if (args.Has("jobs")) o.jobs = static_cast<int>(args.GetInt("jobs"));
  if (args.Has("iterations")) o.iterations = args.GetInt("iterations");
  if (args.Has("precision")) o.precision = EnumFromString<nn::Precision>(args.Get("precision"), "--precision");
  if (args.Has("source")) o.source = args.Get("source");
  if (args.Has("methods")) {
    o.methods.clear();
    std::stringstream list(args.Get("methods"));
    for (std::string m; std::getline(list, m, ',');) o.methods.push_back(m);
  }
  o.Validate();
  const std::string out = args.Get("out");
  const std::string launcher = args.Get("launcher");
  COPYCAT_CHECK_ARG(launcher == "local" || launcher == "slurm", "copycat experiment: --launcher '", launcher,
                    "'; expected local or slurm");
  if (launcher != "slurm") {  // the slurm launcher's options would be ignored
    args.GoesWith({"max-parallel", "partition", "account", "mem", "sbatch-arg", "time-per-cell", "rates",
                   "dry-run", "wait"},
                  "--launcher slurm");
  }
  if (!args.Has("wait")) args.GoesWith({"poll"}, "--wait");
  int modes = 0;
  for (const char* m : {"report", "list", "status", "prepare", "cell", "shard"}) modes += args.Has(m);
  COPYCAT_CHECK_ARG(modes <= 1 && (launcher == "local" || modes == 0),
                    "copycat experiment: --report, --list, --status, --prepare, --cell, --shard and "
                    "--launcher slurm exclude each other");

  if (args.Has("list") || args.Has("status")) {
    const auto status = experiment::GridStatus(o, out);
    std::cout << (args.Has("list") ? experiment::GridListText(status) : experiment::GridStatusText(status));
    return 0;
  }
  if (launcher == "slurm") return LaunchSlurm(o, out, args);

  experiment::CellSelection selection;
  if (args.Has("shard")) selection = experiment::ParseShard(args.Get("shard"));
  if (args.Has("cell")) {
    selection.cell = args.GetInt("cell");
    COPYCAT_CHECK_ARG(selection.cell >= 0, "copycat experiment: --cell is ", selection.cell,
                      "; expected a cell index >= 0 (see --list)");
  }
  selection.prepare_only = args.Has("prepare");
  selection.label = SlurmLabel();
  MakeDirs(out + "/demos");

  experiment::ExperimentHooks hooks;
  hooks.demos_ready = [&](const std::string& robot, const std::string& expert, int64_t transitions,
                          uint64_t seed) {
    return FileExists(DemoBagPath(out, robot, expert, transitions, seed));
  };
  hooks.demos = [&](const std::string& robot, const std::string& expert, int64_t transitions, uint64_t seed) {
    const std::string bag = DemoBagPath(out, robot, expert, transitions, seed);
    if (!FileExists(bag)) {
      std::cerr << "experiment: recording " << transitions << " " << robot << " transitions of " << expert
                << " -> " << bag << std::endl;
      copycat_ros::WriteDemoBag(bag,
                                RecordExpertDemos(robot, expert, sim::Protocol::kPaper, transitions, seed));
    }
    return copycat_ros::ReadDemoBag(bag);
  };
  hooks.log = [](const std::string& line) { std::cerr << line << std::endl; };
  const experiment::ExperimentSummary s = args.Has("report")
                                              ? experiment::CollectExperiment(o, out)
                                              : experiment::RunExperiment(o, out, hooks, selection);
  if (!args.Has("no-plot")) Plot(out);
  if (selection.cell < 0 && !selection.prepare_only) std::cout << experiment::ResultsMarkdown(s);
  std::cerr << Format(
      "experiment: %d cells run, %d already finished, %d failed, %d held by other processes -> %s\n", s.ran,
      s.skipped, s.failed, s.busy, out.c_str());
  return s.failed == 0 ? 0 : 1;
}

}  // namespace copycat::cli
