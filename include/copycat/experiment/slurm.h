// The experiment grid as a Slurm job array: the scripts and the cell table that `copycat
// experiment --launcher slurm` writes under <out>/slurm/ (submitting them with sbatch and
// waiting on squeue is the command's part). Slurm schedules, retries and accounts; every task
// runs one cell (`copycat experiment --cell I`), claimed like any other run's
// (experiment/claim.h), and writes its result into the shared output directory.
//
//   <out>/slurm/experiment.yaml   the grid's effective options, read by every task
//   <out>/slurm/prepare.sbatch    one job: the demonstrations and expert references
//   <out>/slurm/array.sbatch      the array; task t runs the t-th cell of the table
//   <out>/slurm/cells.tsv         the table: task, cell index, robot, method, seed
//   <out>/slurm/logs/             one log per job / array task
#pragma once

#include <map>
#include <string>
#include <vector>

#include "copycat/experiment/experiment.h"

namespace copycat::experiment {

// Iterations per second of one training on one core, per method, as `copycat bench train`
// measures them (its "at once" column), and a cell's time besides training.
struct TrainRates {
  std::map<std::string, double> its_per_s;
  double overhead_seconds = 300;
  // YAML: `train_rates: {its_per_s: {bc_oh: 1293, ...}, overhead_seconds: 300}`.
  static TrainRates Load(const std::string& path);
  std::string ToYaml(const std::string& comment) const;
};

struct SlurmOptions {
  std::string copycat;                  // absolute path of the `copycat` the tasks run
  std::string config;                   // the effective options file (<out>/slurm/experiment.yaml)
  std::string out;                      // absolute output directory, on a filesystem every node shares
  int max_parallel = 0;                 // the array's %M: tasks at once (0: as many as Slurm gives)
  std::string partition, account, mem;  // --partition, --account, --mem (empty: the cluster's default)
  std::vector<std::string> extra;       // more sbatch arguments, one #SBATCH line each
  double time_per_cell_minutes = 0;     // the array's --time (0: estimated, see PlanSlurm)
  double margin = 3;                    // estimate x margin
};

struct SlurmPlan {
  std::vector<GridCell> cells;  // array task t runs cells[t]
  bool prepare = false;         // some robot of these cells has no expert reference yet
  double minutes_per_task = 0;  // the array's time limit
  std::string array_script, prepare_script, cells_table;
};

// A cell's minutes: its iterations at the measured rate, plus the time besides training. The
// rate is the median of this grid's finished cells of the same robot and method, else of the
// same method, else `rates` (a method missing there takes the table's slowest rate). The time
// besides training is the median over finished cells, else rates.overhead_seconds.
double EstimateCellMinutes(const ExperimentOptions& options, const GridCell& cell,
                           const std::vector<CellStatus>& status, const TrainRates& rates);

// The plan for the cells that are neither finished nor running (failed ones are retried):
// one array task each, `--array=0-(n-1)%M`, `--cpus-per-task=1`, the time limit the largest
// estimate times the margin (at least 10 minutes) unless given. Throws if `status` leaves
// nothing to run.
SlurmPlan PlanSlurm(const ExperimentOptions& options, const std::vector<CellStatus>& status,
                    const SlurmOptions& slurm, const TrainRates& rates);

// "D-HH:MM:SS", rounded up to the minute.
std::string SlurmTimeLimit(double minutes);
// The job id in `sbatch --parsable`'s output ("123" or "123;cluster"); throws if there is none.
std::string ParseSbatchJobId(const std::string& output);

}  // namespace copycat::experiment
