// `copycat bench nn`: the paper's networks on the nn core against PyTorch (bench/torch_peer.py)
// in the same invocation, and against the machine's single-core GEMM rate.
#pragma once

#include <cstdint>
#include <ostream>

namespace copycat::bench {

struct NnBenchOptions {
  double seconds = 2.0;  // per measured run
  int repeats = 3;       // alternating ours / PyTorch runs (medians reported)
  bool torch = true;     // run the PyTorch peer
  bool hscic = true;     // time PALR's penalty
};

// Ends with `RESULT fca_peak_fraction=<x> bf16_speedup=<y> avx2_peak_fraction=<z>
// fca_speedup_vs_torch=<s> ... hscic_f32_speedup_vs_torch=<v>` on `out`.
int RunNnBench(const NnBenchOptions& options, std::ostream& out, std::ostream& log);

}  // namespace copycat::bench
