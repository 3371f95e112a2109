// What bounds Adam's step: its arithmetic (one sqrt and one division an entry) or its memory
// traffic (4 streams read, 3 written)? Times three loops over the same 64-byte-aligned
// arrays (as Eigen allocates them), alternated, at three working-set sizes: in L1, in L2, and
// the FCA iteration's 303k weights (4.8 MB, in L3):
//   adam     the update of nn/adam.cpp, the same expression compiled with the same flags;
//   no root  the same loop with the sqrt and the division replaced by a multiplication;
//   traffic  the same loads and stores with one add an entry.
// Prints the best time of each as cycles per 16 entries (one zmm vector), at the clock that a
// chain of dependent integer adds measures, and as microseconds per 303k entries.
// Built beside copycat (devel/lib/copycat_imitation/adam_bound); docs/performance.md has its
// readings (issue 41, the evening of 2026-12-24: "What bounds Adam").
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>

namespace {

struct Arrays {
  float *p, *g, *m, *v;
  long n;
};

struct Coefficients {
  float b1 = 0.5f, b2 = 0.999f, one_minus_b1 = 0.5f, one_minus_b2 = 0.001f, step = 2e-4f,
        inv_sqrt_bc2 = 1.02f, eps = 1e-8f;
};

enum class Loop { kAdam, kNoRoot, kTraffic };

// The three loops of the header: adam, no root, traffic.
template <Loop kLoop>
__attribute__((noinline)) void Run(const Arrays& a, const Coefficients& c) {
  float* __restrict p = a.p;
  const float* __restrict g = a.g;
  float* __restrict m = a.m;
  float* __restrict v = a.v;
  for (long k = 0; k < a.n; ++k) {
    const float gk = g[k];
    if constexpr (kLoop == Loop::kTraffic) {
      m[k] += gk;
      v[k] += gk;
      p[k] -= gk;
      continue;
    }
    const float mk = c.b1 * m[k] + c.one_minus_b1 * gk;
    const float vk = c.b2 * v[k] + c.one_minus_b2 * gk * gk;
    m[k] = mk;
    v[k] = vk;
    if constexpr (kLoop == Loop::kAdam) {
      p[k] -= c.step * mk / (std::sqrt(vk) * c.inv_sqrt_bc2 + c.eps);
    } else {
      p[k] -= c.step * mk * (vk * c.inv_sqrt_bc2 + c.eps);
    }
  }
}

double Seconds(std::chrono::steady_clock::time_point since) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - since).count();
}

double ClockGhz() {
  long x = 0;
  const long n = 400000000;
  const auto t0 = std::chrono::steady_clock::now();
  for (long i = 0; i < n; ++i) asm volatile("add $1, %0\n\tadd $1, %0\n\tadd $1, %0\n\tadd $1, %0" : "+r"(x));
  return 4.0 * static_cast<double>(n) / Seconds(t0) / 1e9;
}

float* Aligned(long n, float value) {
  auto* out = static_cast<float*>(std::aligned_alloc(64, static_cast<size_t>((n + 15) / 16 * 64)));
  std::fill(out, out + n, value);
  return out;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc > 1) {
    std::fprintf(stderr,
                 "adam_bound: takes no arguments, got '%s'. It prints what bounds Adam's update loop "
                 "(bench/adam_bound.cpp says how).\n",
                 argv[1]);
    return 2;
  }
  const double ghz = ClockGhz();
  std::printf("clock (dependent adds): %.2f GHz\n", ghz);
  std::printf("| entries | working set | adam cycles/16 | no root | traffic | adam us per 303k |\n");
  std::printf("| --- | --- | --- | --- | --- | --- |\n");
  const Coefficients c;
  void (*const loops[])(const Arrays&, const Coefficients&) = {Run<Loop::kAdam>, Run<Loop::kNoRoot>,
                                                               Run<Loop::kTraffic>};
  for (long n : {2048L, 32768L, 303104L}) {
    Arrays a{Aligned(n, 1.0f), Aligned(n, 0.01f), Aligned(n, 0.0f), Aligned(n, 0.0f), n};
    const long reps = std::max(20L, 60000000L / n);
    double best[3] = {1e30, 1e30, 1e30};
    for (int round = 0; round < 15; ++round) {
      for (int i = 0; i < 3; ++i) {
        loops[i](a, c);
        const auto t0 = std::chrono::steady_clock::now();
        for (long r = 0; r < reps; ++r) loops[i](a, c);
        best[i] = std::min(best[i], Seconds(t0) / static_cast<double>(reps * n));
      }
    }
    auto cycles = [&](double s) { return s * 16 * ghz * 1e9; };
    std::printf("| %ld | %.0f KB | %.1f | %.1f | %.1f | %.1f |\n", n, 16.0 * static_cast<double>(n) / 1024,
                cycles(best[0]), cycles(best[1]), cycles(best[2]), best[0] * 303104 * 1e6);
    for (float* q : {a.p, a.g, a.m, a.v}) std::free(q);
  }
  return 0;
}
