// `copycat`: every job of the package in-process, no roscore (DESIGN §1a).
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <string>
#include <vector>

#include "commands.h"
#include "copycat/nn/gemm.h"

namespace {

struct Command {
  const char* name;
  const char* summary;
  int (*run)(const std::vector<std::string>&);
};

const Command kCommands[] = {
    {"envs", "list the robots; --check self-checks them; --rollout prints a CSV rollout",
     &copycat::cli::RunEnvs},
    {"train-expert", "train a TRPO expert on the full state (checkpoints, --resume)",
     &copycat::cli::RunTrainExpert},
    {"import-expert", "turn an expert trained elsewhere (CS294 weights as YAML) into an expert checkpoint",
     &copycat::cli::RunImportExpert},
    {"record", "record expert demonstrations into a bag", &copycat::cli::RunRecord},
    {"import-bag", "turn a `rosbag record` (standard topics with --robot) into a demonstration bag",
     &copycat::cli::RunImportBag},
    {"export", "write a demonstration bag as another dataset format (robomimic HDF5)", &copycat::cli::RunExport},
    {"import-dataset", "read a dataset (robomimic HDF5) into a demonstration bag", &copycat::cli::RunImportDataset},
    {"train", "train an offline imitation method from a demonstration bag", &copycat::cli::RunTrain},
    {"pipeline", "record -> train -> evaluate on one robot, in-process; prints the comparison",
     &copycat::cli::RunPipeline},
    {"experiment", "a robot x method x seed grid: train, evaluate, tables (resumable)",
     &copycat::cli::RunExperiment},
    {"evaluate", "roll a policy out; mean and std return, or tracking of demos with --robot (--json)",
     &copycat::cli::RunEvaluate},
    {"render", "tiled MP4 (or PNG frames) of policies' rollouts, headless", &copycat::cli::RunRender},
    {"robot", "robot files for any MuJoCo robot: init (a starting file from a model), check",
     &copycat::cli::RunRobot},
    {"bench", "run a benchmark (envs, nn, trpo, train, ros); ends with one RESULT line", &copycat::cli::RunBench},
};

void PrintUsage(std::FILE* out) {
  std::fprintf(out,
               "usage: copycat <command> [options]\n\n"
               "Imitation learning from observation histories on MuJoCo (copycat_imitation).\n\n"
               "commands:\n");
  for (const auto& c : kCommands) std::fprintf(out, "  %-12s %s\n", c.name, c.summary);
  std::fprintf(out, "\nRun `copycat <command> --help` for a command's options.\n");
  std::fprintf(out,
               "\nCOPYCAT_GEMM_KERNEL=eigen|avx2|avx512 picks the matrix-product kernel (default: the\n"
               "best built in). The same seed gives the same bits only on the same kernel (and a\n"
               "build for the same instruction set); a grid cell records its kernel as gemm_kernel.\n");
}

}  // namespace

int main(int argc, char** argv) {
  // Past a file-size limit a write then fails with EFBIG, which the writers report, instead of
  // the process dying of SIGXFSZ with no message.
  std::signal(SIGXFSZ, SIG_IGN);
  if (argc < 2) {
    PrintUsage(stderr);
    return 2;
  }
  const std::string name = argv[1];
  if (name == "--help" || name == "-h" || name == "help") {
    PrintUsage(stdout);
    return 0;
  }
  if (const char* kernel = std::getenv("COPYCAT_GEMM_KERNEL"); kernel != nullptr && *kernel != '\0') {
    try {
      copycat::nn::SetGemmKernel(copycat::nn::GemmKernelNamed(kernel));
    } catch (const std::exception& e) {
      std::fprintf(stderr, "copycat: COPYCAT_GEMM_KERNEL: %s\n", e.what());
      return 2;
    }
  }
  const std::vector<std::string> args(argv + 2, argv + argc);
  for (const auto& c : kCommands) {
    if (name != c.name) continue;
    try {
      return c.run(args);
    } catch (const std::exception& e) {
      // One prefix: a message that already names the command ("copycat train: ...") keeps its own.
      std::string what = e.what();
      const std::string own = std::string("copycat ") + c.name + ": ";
      if (what.rfind(own, 0) == 0) what = what.substr(own.size());
      std::fprintf(stderr, "copycat %s: error: %s\n", c.name, what.c_str());
      return 1;
    }
  }
  std::fprintf(stderr, "copycat: unknown command '%s'\n\n", name.c_str());
  PrintUsage(stderr);
  return 2;
}
