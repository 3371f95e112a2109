// The `copycat` subcommands. Each takes the arguments after its name, writes results to
// stdout and logs to stderr, and returns the process exit code.
#pragma once

#include <string>
#include <vector>

namespace copycat::cli {

int RunEnvs(const std::vector<std::string>& args);
int RunBench(const std::vector<std::string>& args);
int RunTrainExpert(const std::vector<std::string>& args);
int RunEvaluate(const std::vector<std::string>& args);
int RunImportExpert(const std::vector<std::string>& args);
int RunRecord(const std::vector<std::string>& args);
int RunImportBag(const std::vector<std::string>& args);
int RunExport(const std::vector<std::string>& args);
int RunImportDataset(const std::vector<std::string>& args);
int RunTrain(const std::vector<std::string>& args);
int RunPipeline(const std::vector<std::string>& args);
int RunExperiment(const std::vector<std::string>& args);
int RunRender(const std::vector<std::string>& args);
int RunRobot(const std::vector<std::string>& args);

}  // namespace copycat::cli
