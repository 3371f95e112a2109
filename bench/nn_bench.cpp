#include "nn_bench.h"

#include <immintrin.h>

#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

#include "bench_util.h"
#include "copycat/common/paths.h"
#include "copycat/common/subprocess.h"
#include "copycat/common/table.h"
#include "copycat/il/fca.h"
#include "copycat/nn/gemm.h"
#include "copycat/nn/hscic.h"
#include "copycat/nn/profile.h"

namespace copycat::bench {
namespace {

using nn::Mat;

// Hopper: positions observation 5, history 2, 3 actions; batch 64 (DESIGN §5).
constexpr int kObs = 5, kHistory = 2, kAct = 3, kBatch = 64, kData = 4096;
// The register-only peak loop's length: 20M steps of 16 chains, about 50 ms at 3.4 GHz; 4M
// (about 10 ms) before each kSliceSeconds of an iteration that is paired with it.
constexpr long kPeakIters = 20000000, kSlicePeakIters = 4000000;
constexpr double kSliceSeconds = 0.1;

il::FcaOptions FcaConfig() { return il::FcaOptions{}; }
il::FcaOptions BcConfig() {
  il::FcaOptions o;
  o.bottleneck = false;
  o.adversary = false;
  return o;
}

double LinearFlops(int in, int out, int b) { return 2.0 * in * out * b; }

// FLOPs of the GEMMs one iteration performs (elementwise work not counted).
double IterationFlops(const il::FcaOptions& o, int in, int act, int b) {
  const int w = o.width, emb_out = o.bottleneck ? 2 * o.embedding : o.embedding;
  double f = 0;
  // E: forward, weight grads, input grads (not for the first layer).
  std::vector<std::pair<int, int>> e_layers = {{in, w}};
  for (int i = 1; i < o.encoder_depth; ++i) e_layers.push_back({w, w});
  e_layers.push_back({w, emb_out});
  for (size_t i = 0; i < e_layers.size(); ++i) {
    const double l = LinearFlops(e_layers[i].first, e_layers[i].second, b);
    f += 2 * l + (i > 0 ? l : 0);
  }
  // F: forward + weight grads + input grads.
  f += 3 * (LinearFlops(o.embedding, w, b) + LinearFlops(w, act, b));
  if (o.adversary) {
    const int din = o.embedding + (o.target_conditioned ? act : 0);
    const double d = LinearFlops(din, w, b) + LinearFlops(w, act, b);
    f += 2 * d;  // D step: forward + weight grads
    f += 2 * d;  // E/F step: forward + input grads
  }
  return f;
}

struct Data {
  Mat x, a, a_prev;
  Mat bx, ba, bp;
  Rng rng{123};
  Data() {
    x = Mat::Random(kObs * kHistory, kData);
    a = Mat::Random(kAct, kData);
    a_prev = Mat::Random(kAct, kData);
    bx.resize(x.rows(), kBatch);
    ba.resize(kAct, kBatch);
    bp.resize(kAct, kBatch);
  }
  void Sample() {
    const nn::profile::Scope scope("batch gather");
    for (int j = 0; j < kBatch; ++j) {
      const auto i = static_cast<Eigen::Index>(rng.Below(kData));
      bx.col(j) = x.col(i);
      ba.col(j) = a.col(i);
      bp.col(j) = a_prev.col(i);
    }
  }
};

double FmaPeak(long iters = kPeakIters);

// The fp32 peak sampled next to the iteration: GFLOP the peak would have done in the time the
// iteration ran, from a short peak measurement before each slice of it.
struct PeakPairing {
  double available_gflop = 0;
  long iterations = 0;
  double min_peak = 1e30, max_peak = 0;  // over the slices
  // The run's fraction of the peak, at `flops` an iteration.
  double Fraction(double flops) const {
    return static_cast<double>(iterations) * flops / 1e9 / available_gflop;
  }
};

// Iterations per second of `options`' training step. With `pairing`, the run is cut into
// slices of kSliceSeconds, each preceded by a short peak measurement (off the clock): on this
// VM kind the core's speed moves within seconds (docs/performance.md, 2026-12-24 evening).
double OursItersPerSecond(const il::FcaOptions& options, double seconds, PeakPairing* pairing = nullptr) {
  il::FcaModel model(kObs * kHistory, kAct, options, 0);
  Data data;
  for (int i = 0; i < 20; ++i) {
    data.Sample();
    model.TrainStep(data.bx, data.ba, data.bp);
  }
  int iters = 0;
  double elapsed = 0;
  while (elapsed < seconds) {
    const double peak = pairing != nullptr ? FmaPeak(kSlicePeakIters) : 0;
    const double slice = pairing != nullptr ? kSliceSeconds : seconds;
    const double start = NowSeconds();
    double now = start;
    while (now - start < slice && elapsed + (now - start) < seconds) {
      for (int k = 0; k < 10; ++k) {
        data.Sample();
        model.TrainStep(data.bx, data.ba, data.bp);
      }
      iters += 10;
      now = NowSeconds();
    }
    elapsed += now - start;
    if (pairing != nullptr) {
      pairing->available_gflop += peak * (now - start);
      pairing->min_peak = std::min(pairing->min_peak, peak),
      pairing->max_peak = std::max(pairing->max_peak, peak);
    }
  }
  if (pairing != nullptr) pairing->iterations = iters;
  return iters / elapsed;
}

void OursInference(double seconds, double* p50, double* p99) {
  il::FcaModel model(kObs * kHistory, kAct, FcaConfig(), 0);
  Mat x = Mat::Random(kObs * kHistory, 1);
  for (int i = 0; i < 200; ++i) model.Act(x);
  std::vector<double> lat;
  const double end = NowSeconds() + seconds;
  while (NowSeconds() < end) {
    const double t0 = NowSeconds();
    model.Act(x);
    lat.push_back((NowSeconds() - t0) * 1e6);
  }
  std::sort(lat.begin(), lat.end());
  *p50 = lat[lat.size() / 2];
  *p99 = lat[static_cast<size_t>(lat.size() * 0.99)];
}

double GemmRate() {
  constexpr int n = 1024;
  Mat a = Mat::Random(n, n), b = Mat::Random(n, n), c(n, n);
  c.noalias() = a * b;
  double best = 0;
  for (int r = 0; r < 3; ++r) {
    const double t0 = NowSeconds();
    c.noalias() = a * b;
    best = std::max(best, 2.0 * n * n * n / (NowSeconds() - t0) / 1e9);
  }
  return best;
}

// The core's arithmetic peak: 16 independent multiply-add chains held in registers (no
// memory), enough to fill both pipes (bf16's vdpbf16ps needs more than 12). Each chain starts
// from its own value and all of them pass through an empty asm statement every step, so the compiler can
// neither merge equal chains nor drop lanes nobody reads. (Until 2026-12-22 the chains started equal and only
// six were pinned: GCC merged the other six into one, ran 7 of the 12 counted FMAs and reported 1.36x the
// real peak; docs/performance.md.) `step(acc, b, c)` is one instruction doing `flops_per_instruction`.
template <class V, class Step>
double ChainPeak(V (*make)(float), Step step, double flops_per_instruction, float b_value = 0.9999999f,
                 long iters = kPeakIters) {
  // (Named variables, not an array: an array pinned by asm lives in memory.)
  V a0 = make(1.00f), a1 = make(1.01f), a2 = make(1.02f), a3 = make(1.03f), a4 = make(1.04f),
    a5 = make(1.05f), a6 = make(1.06f), a7 = make(1.07f), a8 = make(1.08f), a9 = make(1.09f),
    a10 = make(1.10f), a11 = make(1.11f), a12 = make(1.12f), a13 = make(1.13f), a14 = make(1.14f),
    a15 = make(1.15f);
  const V b = make(b_value), c = make(1e-8f);
  const double t0 = NowSeconds();
  for (long k = 0; k < iters; ++k) {
    a0 = step(a0, b, c), a1 = step(a1, b, c), a2 = step(a2, b, c), a3 = step(a3, b, c);
    a4 = step(a4, b, c), a5 = step(a5, b, c), a6 = step(a6, b, c), a7 = step(a7, b, c);
    a8 = step(a8, b, c), a9 = step(a9, b, c), a10 = step(a10, b, c), a11 = step(a11, b, c);
    a12 = step(a12, b, c), a13 = step(a13, b, c), a14 = step(a14, b, c), a15 = step(a15, b, c);
    __asm__ volatile("" : "+v"(a0), "+v"(a1), "+v"(a2), "+v"(a3), "+v"(a4), "+v"(a5), "+v"(a6), "+v"(a7));
    __asm__ volatile(""
                     : "+v"(a8), "+v"(a9), "+v"(a10), "+v"(a11), "+v"(a12), "+v"(a13), "+v"(a14), "+v"(a15));
  }
  const double s = NowSeconds() - t0;
  volatile float sink = 0;
  for (const V& v : {a0, a1, a2, a3, a4, a5, a6, a7, a8, a9, a10, a11, a12, a13, a14, a15}) {
    float lane;
    std::memcpy(&lane, &v, sizeof(lane));
    sink = sink + lane;
  }
  return 16 * flops_per_instruction * static_cast<double>(iters) / s / 1e9;
}

// The AVX2 kernel's peak: ymm FMAs.
double Avx2FmaPeak(long iters = kPeakIters) {
#if defined(__FMA__)
  return ChainPeak<__m256>([](float x) { return _mm256_set1_ps(x); },
                           [](__m256 a, __m256 b, __m256 c) { return _mm256_fmadd_ps(a, b, c); }, 2.0 * 8,
                           0.9999999f, iters);
#else
  return 0;
#endif
}

// fp32 FMA peak of the widest vectors the own kernel uses (zmm with AVX-512, else ymm).
double FmaPeak(long iters) {
#if defined(__AVX512F__)
  return ChainPeak<__m512>([](float x) { return _mm512_set1_ps(x); },
                           [](__m512 a, __m512 b, __m512 c) { return _mm512_fmadd_ps(a, b, c); }, 2.0 * 16,
                           0.9999999f, iters);
#elif defined(__FMA__)
  return Avx2FmaPeak(iters);
#else
  return 0;
#endif
}

// bf16 peak: vdpbf16ps, 16 lanes of two bf16 products each added into fp32 (4 FLOPs a lane).
double Bf16Peak() {
#if defined(__AVX512BF16__)
  return ChainPeak<__m512>(
      [](float x) { return _mm512_set1_ps(x); },
      [](__m512 a, __m512 b, __m512 c) { return _mm512_dpbf16_ps(a, (__m512bh)b, (__m512bh)c); }, 4.0 * 16,
      /*b_value=*/1.0f);  // as two bf16: 1 and 0
#else
  return 0;
#endif
}

// The three products of E's 300-wide Linear layer at batch 64 (forward W X, weight gradient
// dY X^T, input gradient W^T dY), each repeated for `seconds` / 3: their combined GFLOP/s
// (total FLOPs over total time) on the active kernel and the calling thread's precision.
double LayerGemmRate(double seconds = 0.6) {
  Mat w = Mat::Random(300, 300), x = Mat::Random(300, kBatch), dy = Mat::Random(300, kBatch), y, dw, dx;
  nn::TransAScratch scratch;
  const double flops = 2.0 * 300 * 300 * kBatch;
  double total_s = 0, total_flops = 0;
  for (int product = 0; product < 3; ++product) {
    auto run = [&] {
      if (product == 0) nn::MatMul(w, x, &y);
      if (product == 1) nn::MatMulTransB(dy, x, &dw);
      if (product == 2) nn::MatMulTransA(w, dy, &dx, &scratch);
    };
    run();
    int n = 0;
    const double t0 = NowSeconds();
    while (NowSeconds() - t0 < seconds / 3) {
      for (int i = 0; i < 20; ++i) run();
      n += 20;
    }
    total_s += NowSeconds() - t0;
    total_flops += flops * n;
  }
  return total_flops / total_s / 1e9;
}

// Where the FCA iteration's time goes: nn/profile.h's tally over `seconds` of iterations,
// one row a part (each product by its shape), the most expensive first. `peak` in GFLOP/s.
Table Breakdown(const il::FcaOptions& options, double seconds, double peak, double* profiled_rate,
                nn::Precision precision = nn::Precision::kFp32) {
  const nn::ScopedPrecision scope(precision);
  nn::profile::SetEnabled(true);
  nn::profile::Reset();
  *profiled_rate = OursItersPerSecond(options, seconds);
  nn::profile::SetEnabled(false);
  std::vector<nn::profile::Part> parts = nn::profile::Parts();
  double iters = 0, total = 0, gemm_s = 0, gemm_flops = 0;
  for (const auto& p : parts) {
    if (p.name == "fca step: copies and the rest") iters = static_cast<double>(p.calls);
  }
  std::sort(parts.begin(), parts.end(), [](const auto& a, const auto& b) { return a.seconds > b.seconds; });
  Table t({"part", "us / iteration", "share", "calls / iteration", "GFLOP/s", "of FMA peak"});
  for (const auto& p : parts) total += p.seconds;
  for (const auto& p : parts) {
    if (p.calls == 0) continue;
    if (p.gemm) gemm_s += p.seconds, gemm_flops += p.flops;
    const double gf = p.gemm ? p.flops / p.seconds / 1e9 : 0;
    t.AddRow({p.name, Format("%.1f", 1e6 * p.seconds / iters), Format("%.3f", p.seconds / total),
              Format("%.0f", static_cast<double>(p.calls) / iters), p.gemm ? Format("%.1f", gf) : "-",
              p.gemm ? Format("%.2f", gf / peak) : "-"});
  }
  t.AddRow({"all products", Format("%.1f", 1e6 * gemm_s / iters), Format("%.3f", gemm_s / total), "-",
            Format("%.1f", gemm_flops / gemm_s / 1e9), Format("%.2f", gemm_flops / gemm_s / 1e9 / peak)});
  t.AddRow({"outside the products", Format("%.1f", 1e6 * (total - gemm_s) / iters),
            Format("%.3f", (total - gemm_s) / total), "-", "-", "-"});
  return t;
}

// The value of "key" in a peer's JSON line, without quotes; "" if it has none.
std::string JsonField(const std::string& text, const std::string& key) {
  const auto pos = text.find("\"" + key + "\":");
  if (pos == std::string::npos) return "";
  size_t begin = text.find_first_not_of(' ', pos + key.size() + 3);
  if (begin == std::string::npos) return "";
  if (text[begin] == '"') ++begin;
  return text.substr(begin, text.find_first_of(",\"}\n", begin) - begin);
}

// The reference: oneDNN's matmul on the layer's three products (bench/onednn_peer.cpp, beside
// this executable), one thread; GFLOP/s, 0 if it fails. *implementations gets oneDNN's names
// of the primitives it chose.
double OneDnnLayerRate(const std::string& isa, const std::string& precision, std::string* implementations) {
  const std::string self = ExecutablePath();
  const std::string peer = self.substr(0, self.rfind('/')) + "/onednn_peer";
  std::string text;
  if (RunProcessCapture(
          {"env", "OMP_NUM_THREADS=1", peer, "--isa", isa, "--precision", precision, "--seconds", "0.6"},
          &text) != 0)
    return 0;
  *implementations = JsonField(text, "implementations");
  return std::atof(JsonField(text, "gflops").c_str());
}

// The FCA iteration and the layer's three products under each GEMM kernel built into this
// binary, alternated `repeats` times (medians), the products against the peak of the
// kernel's vectors (ymm for AVX2), measured right after them in each repeat (the median of
// the repeats' ratios); then, in the same repeats, the bf16 kernel's products and oneDNN's
// matmul on the same products (fp32, fp32 capped at AVX2, bf16) as the reference. Sets
// *speedup to the active kernel's FCA rate over Eigen's and *avx2_fraction to the AVX2
// kernel's layer products over the AVX2 peak (0 without it), and *vs_onednn[0, 1] to the
// active kernel's and the AVX2 kernel's layer products over oneDNN's fp32 and fp32-on-AVX2
// (0 where either is missing). Leaves the active kernel as it found it.
Table KernelTable(const NnBenchOptions& o, std::ostream& log, double* speedup, double* avx2_fraction,
                  double vs_onednn[2]) {
  const auto kernels = nn::AvailableGemmKernels();
  const nn::GemmKernel active = nn::ActiveGemmKernel();
  std::vector<std::vector<double>> fca(kernels.size()), layer(kernels.size()), of_peak(kernels.size());
  // The references: [0] oneDNN fp32, [1] oneDNN fp32 capped at AVX2, [2] ours bf16, [3] oneDNN bf16.
  const bool bf16 = nn::Bf16Available();
  std::vector<double> ref[4], ref_of_peak[4];
  std::string ref_impl[4];
  for (int r = 0; r < o.repeats; ++r) {
    for (size_t k = 0; k < kernels.size(); ++k) {
      log << "bench nn: GEMM kernel " << nn::Name(kernels[k]) << ", repeat " << r + 1 << "/" << o.repeats
          << " ..." << std::endl;
      nn::SetGemmKernel(kernels[k]);
      fca[k].push_back(OursItersPerSecond(FcaConfig(), o.seconds));
      layer[k].push_back(LayerGemmRate());
      of_peak[k].push_back(layer[k].back() /
                           (kernels[k] == nn::GemmKernel::kAvx2 ? Avx2FmaPeak() : FmaPeak()));
    }
    nn::SetGemmKernel(active);
    log << "bench nn: oneDNN matmul, repeat " << r + 1 << "/" << o.repeats << " ..." << std::endl;
    for (int i = 0; i < 4; ++i) {
      if (i >= 2 && !bf16) continue;
      double rate = 0;
      if (i == 2) {
        const nn::ScopedPrecision scope(nn::Precision::kBf16);
        rate = LayerGemmRate();
      } else {
        rate = OneDnnLayerRate(i == 1 ? "avx2" : "native", i == 3 ? "bf16" : "fp32", &ref_impl[i]);
      }
      if (rate <= 0) continue;
      ref[i].push_back(rate);
      ref_of_peak[i].push_back(rate / (i == 1 ? Avx2FmaPeak() : i >= 2 ? Bf16Peak() : FmaPeak()));
    }
  }
  Table t({"GEMM kernel", "FCA it/s", "FCA vs eigen", "layer's products GFLOP/s", "layer vs eigen",
           "of the kernel's FMA peak"});
  *speedup = 1;
  *avx2_fraction = 0;
  for (size_t k = 0; k < kernels.size(); ++k) {
    const double f = Median(fca[k]), l = Median(layer[k]);
    const double f0 = Median(fca[0]), l0 = Median(layer[0]);
    if (kernels[k] == active) *speedup = f / f0;
    if (kernels[k] == nn::GemmKernel::kAvx2) *avx2_fraction = Median(of_peak[k]);
    t.AddRow({std::string(nn::Name(kernels[k])) + (kernels[k] == active ? " (active)" : ""),
              Format("%.0f [%.0f..%.0f]", f, Min(fca[k]), Max(fca[k])), Format("%.2f", f / f0),
              Format("%.1f", l), Format("%.2f", l / l0), Format("%.2f", Median(of_peak[k]))});
  }
  const char* names[4] = {
      "oneDNN matmul, fp32 (reference)", "oneDNN matmul, fp32 capped at AVX2 (reference)",
      "bf16 kernel (precision bf16, operands packed in each product), against the bf16 peak",
      "oneDNN matmul, bf16 operands converted beforehand (reference)"};
  const double l0 = Median(layer[0]);
  vs_onednn[0] = vs_onednn[1] = 0;
  for (size_t k = 0; k < kernels.size(); ++k) {
    if (kernels[k] == active && !ref[0].empty()) vs_onednn[0] = Median(layer[k]) / Median(ref[0]);
    if (kernels[k] == nn::GemmKernel::kAvx2 && !ref[1].empty())
      vs_onednn[1] = Median(layer[k]) / Median(ref[1]);
  }
  for (int i = 0; i < 4; ++i) {
    if (i >= 2 && !bf16) continue;
    if (ref[i].empty()) {
      if (i != 2) t.AddRow({names[i], "-", "-", "failed: run onednn_peer by hand to see why", "-", "-"});
      continue;
    }
    const double l = Median(ref[i]);
    t.AddRow({ref_impl[i].empty() ? std::string(names[i]) : std::string(names[i]) + ": " + ref_impl[i], "-",
              "-", Format("%.1f [%.1f..%.1f]", l, Min(ref[i]), Max(ref[i])), Format("%.2f", l / l0),
              Format("%.2f", Median(ref_of_peak[i]))});
  }
  return t;
}

// The FCA iteration in fp32 and in bf16 (where the CPU has it), alternated `repeats` times:
// medians into *fp32 and *bf16 (0 without bf16).
void PrecisionRates(const NnBenchOptions& o, std::ostream& log, std::vector<double>* fp32,
                    std::vector<double>* bf16) {
  for (int r = 0; r < o.repeats; ++r) {
    log << "bench nn: fp32 / bf16, repeat " << r + 1 << "/" << o.repeats << " ..." << std::endl;
    fp32->push_back(OursItersPerSecond(FcaConfig(), o.seconds));
    if (nn::Bf16Available()) {
      const nn::ScopedPrecision scope(nn::Precision::kBf16);
      bf16->push_back(OursItersPerSecond(FcaConfig(), o.seconds));
    }
  }
}

// PALR's penalty at its batch: HSCIC(x, y | z) with the gradient in x, x 100 x 1024 (E's
// output), y and z 3 x 1024 (Hopper's actions, a_{t-1} correlated with a_t), as
// torch_peer.py --mode hscic builds them. Evaluations per second. `keep_buffers`: one
// nn::HscicWorkspace for every call, as the trainer keeps it; else every call allocates its
// n x n matrices afresh. `from` > 0: the batch drawn with replacement from that many samples,
// as PALR's 1024 from HalfCheetah's and Reacher's 1000 training windows (about 645 distinct),
// with the repeats merged or not (nn::HscicOptions::merge_repeats).
constexpr int kHscicBatch = 1024, kHscicFrom = 1000;
double OursHscicPerSecond(bool double_precision, bool keep_buffers, double seconds, int from = 0,
                          bool merge = true) {
  Rng rng(7);
  const int distinct = from > 0 ? from : kHscicBatch;
  Mat xd(100, distinct), yd(kAct, distinct), zd(kAct, distinct), grad;
  for (int j = 0; j < distinct; ++j) {
    for (int i = 0; i < kAct; ++i) {
      zd(i, j) = static_cast<float>(rng.Normal());
      yd(i, j) = static_cast<float>(0.8 * zd(i, j) + 0.6 * rng.Normal());
    }
    for (int i = 0; i < xd.rows(); ++i) xd(i, j) = static_cast<float>(0.1 * rng.Normal());
  }
  Mat x(100, kHscicBatch), y(kAct, kHscicBatch), z(kAct, kHscicBatch);
  for (int j = 0; j < kHscicBatch; ++j) {
    const int k = from > 0 ? static_cast<int>(rng.Below(static_cast<uint64_t>(from))) : j;
    x.col(j) = xd.col(k);
    y.col(j) = yd.col(k);
    z.col(j) = zd.col(k);
  }
  nn::HscicOptions o;
  o.double_precision = double_precision;
  o.merge_repeats = merge;
  nn::HscicWorkspace kept;
  nn::HscicWorkspace* workspace = keep_buffers ? &kept : nullptr;
  nn::Hscic(x, y, z, o, &grad, 1.0, workspace);
  int evals = 0;
  const double start = NowSeconds();
  while (NowSeconds() - start < seconds || evals < 3) {
    nn::Hscic(x, y, z, o, &grad, 1.0, workspace);
    ++evals;
  }
  return evals / (NowSeconds() - start);
}

// One PyTorch peer run; returns the number after `key` in its JSON line (0 on failure).
double TorchRun(const std::string& mode, int threads, bool unset_openblas_env, double seconds,
                const std::string& key, const std::vector<std::string>& extra_args = {}) {
  std::vector<std::string> argv = {"env"};
  if (unset_openblas_env) argv.insert(argv.end(), {"-u", "OPENBLAS_CORETYPE", "-u", "OPENBLAS_L2_SIZE"});
  argv.insert(argv.end(), {"/usr/bin/python3", FindDataFile("bench/torch_peer.py"), "--mode", mode,
                           "--threads", std::to_string(threads), "--seconds", std::to_string(seconds)});
  argv.insert(argv.end(), extra_args.begin(), extra_args.end());
  std::string text;
  if (RunProcessCapture(argv, &text) != 0) return 0;
  return std::atof(JsonField(text, key).c_str());
}

struct TorchConfig {
  int threads = 1;
  bool unset_env = false;
  std::string Describe() const {
    return Format("%d thread%s, OPENBLAS_CORETYPE/L2_SIZE %s", threads, threads > 1 ? "s" : "",
                  unset_env ? "unset" : (std::getenv("OPENBLAS_CORETYPE") ? "as set" : "not set"));
  }
};

// PALR's penalty at n = 1024, ours and PyTorch (one thread: a grid cell has one core) in
// both precisions, alternated `repeats` times (medians). Sets *speedup to ours over PyTorch
// in float32 (PALR's precision), 0 without the peer.
Table HscicTable(const NnBenchOptions& o, std::ostream& log, double* speedup) {
  const std::vector<std::string> extra = {"--batch", std::to_string(kHscicBatch), "--emb", "100",
                                          "--act",   std::to_string(kAct)};
  std::vector<double> ours[2], fresh[2], peer[2], merged[2], unmerged[2];  // [0] float32, [1] float64
  for (int r = 0; r < o.repeats; ++r) {
    log << "bench nn: HSCIC at n = " << kHscicBatch << ", repeat " << r + 1 << "/" << o.repeats << " ..."
        << std::endl;
    for (int d = 0; d < 2; ++d) {
      ours[d].push_back(OursHscicPerSecond(d == 1, true, o.seconds));
      fresh[d].push_back(OursHscicPerSecond(d == 1, false, o.seconds));
      merged[d].push_back(OursHscicPerSecond(d == 1, true, o.seconds, kHscicFrom, true));
      unmerged[d].push_back(OursHscicPerSecond(d == 1, true, o.seconds, kHscicFrom, false));
      if (o.torch) {
        std::vector<std::string> args = extra;
        args.insert(args.end(), {"--dtype", d == 1 ? "float64" : "float32"});
        peer[d].push_back(TorchRun("hscic", 1, false, o.seconds, "evals_per_s", args));
      }
    }
  }
  Table t({"precision", "ours eval+grad/s", "ours, buffers allocated per call", "kept vs per call",
           "PyTorch eval+grad/s (autograd, 1 thread)", "ours vs PyTorch",
           Format("%d from %d: repeats merged", kHscicBatch, kHscicFrom), "not merged", "merged vs not"});
  const auto range = [](const std::vector<double>& v) {
    return Format("%.2f [%.2f..%.2f]", Median(v), Min(v), Max(v));
  };
  for (int d = 0; d < 2; ++d) {
    const double a = Median(ours[d]), b = o.torch ? Median(peer[d]) : 0, c = Median(fresh[d]);
    t.AddRow({d == 1 ? "float64" : "float32", range(ours[d]), range(fresh[d]), Format("%.2f", a / c),
              o.torch ? range(peer[d]) : "-", o.torch ? Format("%.2f", a / b) : "-", range(merged[d]),
              range(unmerged[d]), Format("%.2f", Median(merged[d]) / Median(unmerged[d]))});
    if (d == 0) *speedup = o.torch ? a / b : 0;
  }
  return t;
}

}  // namespace

int RunNnBench(const NnBenchOptions& o, std::ostream& out, std::ostream& log) {
  log << "bench nn: GEMM rate ..." << std::endl;
  const double gemm = GemmRate();
  const double fca_flops = IterationFlops(FcaConfig(), kObs * kHistory, kAct, kBatch);
  const double bc_flops = IterationFlops(BcConfig(), kObs * kHistory, kAct, kBatch);

  // Pick PyTorch's best configuration per mode (1 or 2 threads, OpenBLAS variables or not).
  std::vector<TorchConfig> configs = {{1, false}, {2, false}, {1, true}, {2, true}};
  TorchConfig best_fca, best_bc, best_infer;
  double torch_fca = 0, torch_bc = 0, torch_p50 = 0, torch_p99 = 1e18;
  Table torch_table({"PyTorch configuration", "FCA it/s", "BC-OH it/s", "infer p50 us", "infer p99 us"});
  if (o.torch) {
    for (const auto& c : configs) {
      log << "bench nn: PyTorch peer, " << c.Describe() << " ..." << std::endl;
      const double f = TorchRun("fca", c.threads, c.unset_env, o.seconds, "iters_per_s");
      const double b = TorchRun("bc_oh", c.threads, c.unset_env, o.seconds, "iters_per_s");
      const double p99 = TorchRun("infer", c.threads, c.unset_env, o.seconds, "p99_us");
      const double p50 = TorchRun("infer", c.threads, c.unset_env, 1.0, "p50_us");
      torch_table.AddRow(
          {c.Describe(), Format("%.1f", f), Format("%.1f", b), Format("%.0f", p50), Format("%.0f", p99)});
      if (f > torch_fca) torch_fca = f, best_fca = c;
      if (b > torch_bc) torch_bc = b, best_bc = c;
      if (p99 > 0 && p99 < torch_p99) torch_p99 = p99, torch_p50 = p50, best_infer = c;
    }
  }

  // Alternate ours and PyTorch's best configuration.
  // The FCA iteration's fraction of the fp32 peak is the median of the repeats' fractions, and
  // each repeat's peak is sampled before every 0.1 s slice of its run (PeakPairing): a VM's core
  // can run the same register-only loop 1.4x faster or slower an hour later, and its samples
  // moved 5-6 % within one 2 s run (docs/performance.md, 2026-12-24), so a peak measured once
  // at the start is not quite the peak the iteration ran at. The peaks measured once before each
  // repeat are kept, and so is the fraction against them, for comparison.
  std::vector<double> ours_fca, ours_bc, peer_fca, peer_bc, peaks, avx2_peaks, bf16_peaks, fca_of_peak,
      fca_of_peak_before, layer_rates, layer_of_peak;
  double slice_peak_min = 1e30, slice_peak_max = 0;
  for (int r = 0; r < o.repeats; ++r) {
    log << "bench nn: repeat " << r + 1 << "/" << o.repeats << " ..." << std::endl;
    peaks.push_back(FmaPeak()), avx2_peaks.push_back(Avx2FmaPeak()), bf16_peaks.push_back(Bf16Peak());
    PeakPairing pairing;
    ours_fca.push_back(OursItersPerSecond(FcaConfig(), o.seconds, &pairing));
    fca_of_peak.push_back(pairing.Fraction(fca_flops));
    slice_peak_min = std::min(slice_peak_min, pairing.min_peak);
    slice_peak_max = std::max(slice_peak_max, pairing.max_peak);
    fca_of_peak_before.push_back(ours_fca.back() * fca_flops / 1e9 / peaks.back());
    layer_rates.push_back(LayerGemmRate());
    layer_of_peak.push_back(layer_rates.back() / peaks.back());
    if (o.torch)
      peer_fca.push_back(TorchRun("fca", best_fca.threads, best_fca.unset_env, o.seconds, "iters_per_s"));
    ours_bc.push_back(OursItersPerSecond(BcConfig(), o.seconds));
    if (o.torch)
      peer_bc.push_back(TorchRun("bc_oh", best_bc.threads, best_bc.unset_env, o.seconds, "iters_per_s"));
  }
  double p50 = 0, p99 = 0;
  OursInference(o.seconds, &p50, &p99);
  double kernel_speedup = 1, avx2_fraction = 0, vs_onednn[2] = {0, 0};
  const double peak = Median(peaks), avx2_peak = Median(avx2_peaks), bf16_peak = Median(bf16_peaks);
  const Table kernels = KernelTable(o, log, &kernel_speedup, &avx2_fraction, vs_onednn);
  std::vector<double> fp32_rates, bf16_rates;
  PrecisionRates(o, log, &fp32_rates, &bf16_rates);
  const bool has_bf16 = !bf16_rates.empty();
  const double bf16_speedup = has_bf16 ? Median(bf16_rates) / Median(fp32_rates) : 0;
  double profiled_rate = 0, profiled_bf16 = 0;
  const Table breakdown = Breakdown(FcaConfig(), o.seconds, peak, &profiled_rate);
  const Table breakdown_bf16 =
      has_bf16 ? Breakdown(FcaConfig(), o.seconds, bf16_peak, &profiled_bf16, nn::Precision::kBf16)
               : Table({"bf16"});
  double hscic_speedup = 0;
  const Table hscic = o.hscic ? HscicTable(o, log, &hscic_speedup) : Table({"HSCIC"});

  const double fca = Median(ours_fca), bc = Median(ours_bc);
  const double tf = o.torch ? Median(peer_fca) : 0, tb = o.torch ? Median(peer_bc) : 0;
  const double fca_gflops = fca * fca_flops / 1e9, bc_gflops = bc * bc_flops / 1e9;

  out << "## Neural-network core vs PyTorch (Hopper sizes: in 10, act 3, batch 64, width 300)\n\n";
  if (o.torch) out << "PyTorch configurations tried (one run each):\n\n" << torch_table.ToMarkdown() << "\n";
  Table t({"iteration", "ours it/s (1 thread)", "PyTorch it/s (best config)", "speed-up", "ours GFLOP/s",
           "fraction of GEMM rate", "fraction of FMA peak", "GEMM MFLOP/iter"});
  t.AddRow(
      {"FCA (D step + E/F step, bottleneck)", Format("%.0f [%.0f..%.0f]", fca, Min(ours_fca), Max(ours_fca)),
       o.torch
           ? Format("%.1f [%.1f..%.1f] (%s)", tf, Min(peer_fca), Max(peer_fca), best_fca.Describe().c_str())
           : "-",
       o.torch ? Format("%.2f", fca / tf) : "-", Format("%.1f", fca_gflops),
       Format("%.2f", fca_gflops / gemm),
       Format("%.2f [%.2f..%.2f]", Median(fca_of_peak), Min(fca_of_peak), Max(fca_of_peak)),
       Format("%.1f", fca_flops / 1e6)});
  t.AddRow(
      {"BC-OH (E/F step)", Format("%.0f [%.0f..%.0f]", bc, Min(ours_bc), Max(ours_bc)),
       o.torch ? Format("%.1f [%.1f..%.1f] (%s)", tb, Min(peer_bc), Max(peer_bc), best_bc.Describe().c_str())
               : "-",
       o.torch ? Format("%.2f", bc / tb) : "-", Format("%.1f", bc_gflops), Format("%.2f", bc_gflops / gemm),
       Format("%.2f", bc_gflops / peak), Format("%.1f", bc_flops / 1e6)});
  out << t.ToMarkdown() << "\n";
  out << Format(
      "Single-core GEMM rate (Eigen, 1024^3 float): %.1f GFLOP/s. The 300-wide layer's three products "
      "(forward, weight and input gradients, batch 64): %.1f GFLOP/s (%.2f of peak). Peaks "
      "(register-only chains, one core, measured before each of the %d FCA repeats: median [min..max]): "
      "fp32 FMA %.1f [%.1f..%.1f] GFLOP/s, AVX2 (ymm) FMA %.1f, bf16 vdpbf16ps %s. The FCA row's fraction "
      "of FMA peak is against the fp32 peak sampled before each %.1f s slice of its runs (%.1f..%.1f "
      "GFLOP/s over the slices); against the peak measured once before each run it is %.2f "
      "[%.2f..%.2f].\n\n",
      gemm, Median(layer_rates), Median(layer_of_peak), o.repeats, peak, Min(peaks), Max(peaks), avx2_peak,
      bf16_peak > 0 ? Format("%.1f", bf16_peak).c_str() : "- (no AVX512_BF16)", kSliceSeconds, slice_peak_min,
      slice_peak_max, Median(fca_of_peak_before), Min(fca_of_peak_before), Max(fca_of_peak_before));
  out << Format("Where the FCA iteration's time goes (nn/profile.h, %.0f it/s while tallied):\n\n",
                profiled_rate)
      << breakdown.ToMarkdown() << "\n";
  if (has_bf16) {
    out << Format(
               "The FCA iteration in bf16 (train.precision: bf16), alternated with fp32: %.0f [%.0f..%.0f] "
               "against %.0f [%.0f..%.0f] it/s, %.2fx. Where its time goes (%.0f it/s while tallied; the "
               "products against the bf16 peak, their FLOPs the fp32 count):\n\n",
               Median(bf16_rates), Min(bf16_rates), Max(bf16_rates), Median(fp32_rates), Min(fp32_rates),
               Max(fp32_rates), bf16_speedup, profiled_bf16)
        << breakdown_bf16.ToMarkdown() << "\n";
  } else {
    out << "bf16: not on this machine (no AVX512_BF16).\n\n";
  }
  out << "The GEMM kernels built in (nn/gemm.h), same FCA iteration, alternated; then oneDNN's matmul on the "
         "layer's products (bench/onednn_peer.cpp, one thread) in the same repeats:\n\n"
      << kernels.ToMarkdown() << "\n";
  if (o.hscic)
    out << Format(
               "PALR's penalty HSCIC(x, y | z) with its gradient at PALR's batch of %d (x 100-d, y and z "
               "3-d; nn/hscic.h against torch_peer.py --mode hscic), alternated:\n\n",
               kHscicBatch)
        << hscic.ToMarkdown() << "\n";
  out << Format("Policy inference at batch 1 (E eval + F): ours p50 %.1f us, p99 %.1f us", p50, p99);
  if (o.torch)
    out << Format("; PyTorch p50 %.0f us, p99 %.0f us (%s)", torch_p50, torch_p99,
                  best_infer.Describe().c_str());
  out << "\n\n";
  const double bf16_fca = has_bf16 ? Median(bf16_rates) / Median(fp32_rates) * fca : 0;
  out << Format(
      "RESULT fca_peak_fraction=%.2f bf16_speedup=%.2f avx2_peak_fraction=%.2f fca_speedup_vs_torch=%.2f "
      "bf16_fca_speedup_vs_torch=%.2f bc_speedup_vs_torch=%.2f gemm_fraction=%.2f infer_p99_us=%.1f "
      "kernel=%s "
      "kernel_speedup_vs_eigen=%.2f layer_vs_onednn=%.2f avx2_layer_vs_onednn_avx2=%.2f "
      "hscic_f32_speedup_vs_torch=%.2f\n",
      Median(fca_of_peak), bf16_speedup, avx2_fraction, o.torch ? fca / tf : 0.0,
      o.torch && has_bf16 ? bf16_fca / tf : 0.0, o.torch ? bc / tb : 0.0, fca_gflops / gemm, p99,
      nn::Name(nn::ActiveGemmKernel()), kernel_speedup, vs_onednn[0], vs_onednn[1], hscic_speedup);
  return 0;
}

}  // namespace copycat::bench
