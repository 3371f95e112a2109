// `copycat experiment --launcher slurm`: writes the grid's job array (core experiment/slurm.h)
// under <out>/slurm/, submits it with sbatch (a preparation job first when a robot's
// demonstrations or expert reference are missing, the array depending on it), and with
// --wait polls squeue until the jobs end, then builds the report.
#pragma once

#include <string>

#include "cli_args.h"
#include "copycat/experiment/experiment.h"

namespace copycat::cli {

int LaunchSlurm(const experiment::ExperimentOptions& options, const std::string& out, const Args& args);

}  // namespace copycat::cli
