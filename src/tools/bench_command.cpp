// `copycat bench <name>`: the benchmarks (bench/), each ending with one RESULT line.
#include <iostream>
#include <string>
#include <vector>

#include "cli_args.h"
#include "commands.h"
#include "copycat/common/check.h"
#include "env_bench.h"
#include "nn_bench.h"
#include "ros_bench.h"
#include "train_bench.h"
#include "trpo_bench.h"

namespace copycat::cli {

namespace {
// The options each benchmark takes: one given to a benchmark that does not use it is an error,
// not silently ignored.
struct BenchOptions {
  const char* name;
  std::vector<std::string> options;
};
const BenchOptions kBenchOptions[] = {
    {"envs", {"seconds", "repeats", "seed", "robots"}},
    {"nn", {"seconds", "repeats", "no-torch", "no-hscic"}},
    {"trpo", {"gym-steps", "minutes"}},
    {"train", {"iterations", "rates-out", "precision"}},
    {"ros", {"seconds", "realtime-priority"}},
};

// A duration option, > 0 (0 or a negative duration would measure nothing, or never end).
double PositiveDuration(const Args& args, const std::string& option) {
  const double x = args.GetDouble(option);
  COPYCAT_CHECK_ARG(x > 0, "copycat bench: --", option, " is ", x, "; expected > 0");
  return x;
}
}  // namespace

int RunBench(const std::vector<std::string>& argv) {
  Args args(
      "bench",
      "Runs a benchmark. Names: envs (wrapper vs raw mj_step, vectorised speed-up),\n"
      "nn (the paper's networks vs PyTorch from bench/torch_peer.py, GEMM fraction),\n"
      "trpo (TRPO on Hopper: steps/s, minutes to the paper's expert row; gym-protocol curves vs\n"
      "Baselines),\n"
      "train (the offline methods' training rates, alone and two at once; one Table-1 row's hours),\n"
      "ros (the control loop: lock-step and 1 kHz real time, two processes and one; reaction times).\n"
      "Each option below says which benchmarks take it.\n"
      "Progress goes to stderr; tables and the final RESULT line to stdout.",
      {{"seconds", "envs, nn, ros: target seconds per measured side and repeat (envs 0.5, nn 2, ros 5)", true,
        ""},
       {"no-torch", "nn: skip the PyTorch peer", false, ""},
       {"no-hscic", "nn: skip PALR's penalty", false, ""},
       {"repeats", "envs, nn: alternating A/B repeats, the median reported (envs 5, nn 3)", true, ""},
       {"robots", "envs: comma-separated robots (default: all)", true, ""},
       {"seed", "envs: random seed", true, "0"},
       {"gym-steps", "trpo: env steps of each gym-protocol curve (0: skip them)", true, "1000000"},
       {"minutes", "trpo: wall-time budget for the Hopper recipe", true, "15"},
       {"realtime-priority", "ros: SCHED_FIFO priority of the sims and policies (0: normal)", true, "0"},
       {"iterations", "train: iterations per measurement", true, "3000"},
       {"rates-out", "train: also write the rates for experiment --launcher slurm --rates to this file", true,
        ""},
       {"precision", "train: every training's train.precision (fp32 or bf16)", true, ""}});
  args.Parse(argv);
  if (args.help() || args.positional().empty()) {
    std::cout << args.Usage();
    return args.help() ? 0 : 2;
  }
  const std::string name = args.positional()[0];
  COPYCAT_CHECK_ARG(args.positional().size() == 1, "copycat bench: one benchmark at a time; got '", name,
                    "' and '", args.positional()[1], "'");
  for (const BenchOptions& b : kBenchOptions) {
    if (name == b.name) args.OnlyThese(StrCat("benchmark ", name), b.options);
  }
  if (name == "envs") {
    bench::EnvBenchOptions o;
    if (args.Has("seconds")) o.seconds = PositiveDuration(args, "seconds");
    if (args.Has("repeats")) o.repeats = static_cast<int>(args.GetInt("repeats"));
    o.seed = static_cast<uint64_t>(args.GetInt("seed"));
    o.robots = args.Get("robots");
    return bench::RunEnvBench(o, std::cout, std::cerr);
  }
  if (name == "nn") {
    bench::NnBenchOptions o;
    if (args.Has("seconds")) o.seconds = PositiveDuration(args, "seconds");
    if (args.Has("repeats")) o.repeats = static_cast<int>(args.GetInt("repeats"));
    o.torch = !args.Has("no-torch");
    o.hscic = !args.Has("no-hscic");
    return bench::RunNnBench(o, std::cout, std::cerr);
  }
  if (name == "trpo") {
    bench::TrpoBenchOptions o;
    if (args.Has("gym-steps")) o.gym_curve_steps = args.GetInt("gym-steps");
    if (args.Has("minutes")) o.max_minutes = PositiveDuration(args, "minutes");
    return bench::RunTrpoBench(o, std::cout, std::cerr);
  }
  if (name == "train") {
    bench::TrainBenchOptions o;
    if (args.Has("iterations")) o.iterations = args.GetInt("iterations");
    o.rates_out = args.Get("rates-out");
    if (args.Has("precision"))
      o.precision = EnumFromString<nn::Precision>(args.Get("precision"), "copycat bench train --precision");
    return bench::RunTrainBench(o, std::cout, std::cerr);
  }
  if (name == "ros") {
    bench::RosBenchOptions o;
    if (args.Has("seconds")) o.seconds = PositiveDuration(args, "seconds");
    if (args.Has("realtime-priority"))
      o.realtime_priority = static_cast<int>(args.GetInt("realtime-priority"));
    return bench::RunRosBench(o, std::cout, std::cerr);
  }
  throw InvalidArgument(
      StrCat("copycat bench: unknown benchmark '", name, "'; expected: envs, nn, trpo, train, ros"));
}

}  // namespace copycat::cli
