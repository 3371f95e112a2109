// `copycat bench train`: training speed of every offline method on Hopper-sized data
// (20k windows of 5 positions x history 2, 3 actions; the iteration cost does not depend on
// the values), one at a time and two at a time (the grid's two cores), the per-cell
// evaluation overhead (averaging, predictability, probe), and from those the wall time of
// one full Table-1 row: 8 methods x 5 seeds x 300k iterations on this machine.
#pragma once

#include <cstdint>
#include <ostream>
#include <string>

#include "copycat/nn/gemm.h"

namespace copycat::bench {

struct TrainBenchOptions {
  int64_t iterations = 3000;  // measured per method
  int jobs = 2;               // the grid's concurrency
  std::string rates_out;      // non-empty: write the "at once" rates there (experiment/slurm.h TrainRates)
  nn::Precision precision = nn::Precision::kFp32;  // every training's train.precision
};

// Ends with `RESULT table1_row_hours=<x> fca_its_per_s=<y> bc_oh_its_per_s=<z> precision=<p>` on
// `out`.
int RunTrainBench(const TrainBenchOptions& options, std::ostream& out, std::ostream& log);

}  // namespace copycat::bench
