// `copycat experiment`: the robot x method x seed grid (core experiment/), with the
// demonstrations recorded once per robot into bags through the ROS glue and the plots drawn
// by scripts/plot_results.py.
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
#include "copycat_ros/demo_bag.h"
#include "demo_source.h"

namespace copycat::cli {

int RunExperiment(const std::vector<std::string>& argv) {
  Args args("experiment",
            "Runs a grid robot x method x seed (section `experiment` of --config, keys:\n"
            "copycat::experiment::ExperimentOptions): for each cell, trains the method on the\n"
            "robot's demonstrations, evaluates the kept checkpoints (the paper's averaging),\n"
            "measures action predictability and the adversary probe, and writes\n"
            "<out>/<robot>/<method>/seed<k>/result.json. Finished cells are never redone, so\n"
            "re-running resumes. Demonstrations are recorded once per robot into\n"
            "<out>/demos/ (paper protocol, the expert of the grid's demonstration source,\n"
            "experiment.source: config/sources/<name>.yaml; default `paper`). Ends by writing\n"
            "results.csv, results.json, results.md and the plots, and prints results.md.",
            {{"config", "grid YAML", true, "config/experiments/table1.yaml"},
             {"out", "output directory", true, "runs/experiment"},
             {"jobs", "override experiment.jobs (cells at once)", true, ""},
             {"source", "override experiment.source (config/sources/<name>.yaml)", true, ""},
             {"methods", "override experiment.methods (comma-separated)", true, ""},
             {"iterations", "override experiment.iterations", true, ""},
             {"report", "run nothing: rebuild the results and plots from the finished cells", false, ""},
             {"no-plot", "skip scripts/plot_results.py", false, ""}});
  if (!args.ParseOrPrintHelp(argv)) return 0;
  const std::string config = args.Has("config") ? args.Get("config") : FindDataFile(args.Get("config"));
  experiment::ExperimentOptions o = LoadOptionsFile<experiment::ExperimentOptions>(config, "experiment");
  if (args.Has("jobs")) o.jobs = static_cast<int>(args.GetInt("jobs"));
  if (args.Has("iterations")) o.iterations = args.GetInt("iterations");
  if (args.Has("source")) o.source = args.Get("source");
  if (args.Has("methods")) {
    o.methods.clear();
    std::stringstream list(args.Get("methods"));
    for (std::string m; std::getline(list, m, ',');) o.methods.push_back(m);
  }
  const std::string out = args.Get("out");
  MakeDirs(out + "/demos");

  experiment::ExperimentHooks hooks;
  hooks.demos = [&](const std::string& robot, const std::string& expert, int64_t transitions, uint64_t seed) {
    const std::string stem = expert.substr(expert.find_last_of('/') + 1);
    const std::string bag = Format("%s/demos/%s_%s_%lld_seed%llu.bag", out.c_str(), robot.c_str(),
                                   stem.substr(0, stem.size() - 5).c_str(), static_cast<long long>(transitions),
                                   static_cast<unsigned long long>(seed));
    if (!FileExists(bag)) {
      std::cerr << "experiment: recording " << transitions << " " << robot << " transitions of " << expert
                << " -> " << bag << std::endl;
      copycat_ros::WriteDemoBag(bag, RecordExpertDemos(robot, expert, sim::Protocol::kPaper, transitions, seed));
    }
    return copycat_ros::ReadDemoBag(bag);
  };
  hooks.log = [](const std::string& line) { std::cerr << line << std::endl; };
  const experiment::ExperimentSummary s =
      args.Has("report") ? experiment::CollectExperiment(o, out) : experiment::RunExperiment(o, out, hooks);

  if (!args.Has("no-plot")) {
    const std::string script = DataRoot() + "/scripts/plot_results.py";
    const std::vector<std::string> cmd = {"/usr/bin/python3", script, out + "/results.csv", out};
    if (FileExists(script) && RunProcess(cmd) != 0) {
      std::cerr << "experiment: plotting failed (results are written; run: " << QuoteCommand(cmd) << ")" << std::endl;
    }
  }
  std::cout << experiment::ResultsMarkdown(s);
  std::cerr << Format("experiment: %d cells run, %d already finished, %d failed -> %s\n", s.ran, s.skipped,
                      s.failed, out.c_str());
  return s.failed == 0 ? 0 : 1;
}

}  // namespace copycat::cli
