// `copycat bench envs`: the environment wrapper against raw mj_step on the same model, in
// the same run, and the vectorised runner on 2 threads against 1.
#pragma once

#include <cstdint>
#include <ostream>
#include <string>

namespace copycat::bench {

struct EnvBenchOptions {
  double seconds = 0.5;  // per measured side and repeat
  int repeats = 5;       // alternating wrapper/raw repeats; medians are reported
  uint64_t seed = 0;
  std::string robots;  // comma-separated; empty = all
};

// Writes tables and a final `RESULT env_overhead_worst_ratio=<x> vec_speedup_2t=<y>` line
// to `out`, progress to `log`. Returns the exit code.
int RunEnvBench(const EnvBenchOptions& options, std::ostream& out, std::ostream& log);

}  // namespace copycat::bench
