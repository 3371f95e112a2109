// `onednn_peer`: oneDNN's matmul (Debian's libdnnl, 2.6) on the products of E's 300-wide
// Linear layer at batch 64, the reference `copycat bench nn` puts next to its own kernels.
// The same three products and the same column-major matrices as bench/nn_bench.cpp's
// LayerGemmRate: Y = W X, dW = dY X^T, dX = W^T dY, each for a third of --seconds, one
// thread (OMP_NUM_THREADS=1, set by the caller); their combined GFLOP/s.
//
//   onednn_peer --isa native|avx2 --precision fp32|bf16 --seconds S
//
// --isa avx2 caps oneDNN at AVX2 (dnnl::set_max_cpu_isa, before anything else runs), as on
// a machine without AVX-512. --precision bf16 gives oneDNN bf16 operands converted (by its
// reorder) before the clock starts (its best case; the own kernel rounds and packs inside each product) and
// an fp32 result. Prints one JSON line: {"gflops": X, "isa": "<oneDNN's effective ISA>",
// "implementations": "<the three primitives' oneDNN names>", ...}.
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "oneapi/dnnl/dnnl.hpp"

namespace {

using dnnl::memory;

double Now() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

const char* IsaName(dnnl::cpu_isa isa) {
  switch (isa) {
    case dnnl::cpu_isa::avx2:
      return "avx2";
    case dnnl::cpu_isa::avx512_core:
      return "avx512_core";
    case dnnl::cpu_isa::avx512_core_vnni:
      return "avx512_core_vnni";
    case dnnl::cpu_isa::avx512_core_bf16:
      return "avx512_core_bf16";
    case dnnl::cpu_isa::avx512_core_amx:
      return "avx512_core_amx";
    case dnnl::cpu_isa::avx2_vnni:
      return "avx2_vnni";
    default:
      return "other";
  }
}

int Usage(const char* why) {
  std::fprintf(stderr,
               "onednn_peer: %s\nusage: onednn_peer --isa native|avx2 --precision fp32|bf16 --seconds S\n",
               why);
  return 2;
}

}  // namespace

int main(int argc, char** argv) {
  std::string isa = "native", precision = "fp32";
  double seconds = 0.6;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (i + 1 >= argc) return Usage(("missing the value of " + a).c_str());
    const std::string v = argv[++i];
    if (a == "--isa") {
      isa = v;
    } else if (a == "--precision") {
      precision = v;
    } else if (a == "--seconds") {
      seconds = std::atof(v.c_str());
    } else {
      return Usage(("unknown option " + a).c_str());
    }
  }
  if (isa != "native" && isa != "avx2")
    return Usage(("--isa is '" + isa + "'; expected native or avx2").c_str());
  if (precision != "fp32" && precision != "bf16")
    return Usage(("--precision is '" + precision + "'; expected fp32 or bf16").c_str());
  if (!(seconds > 0)) return Usage("--seconds must be > 0");
  if (isa == "avx2" && precision == "bf16") return Usage("bf16 needs AVX512_BF16: not with --isa avx2");
  try {
    if (isa == "avx2") dnnl::set_max_cpu_isa(dnnl::cpu_isa::avx2);
    dnnl::engine engine(dnnl::engine::kind::cpu, 0);
    dnnl::stream stream(engine);
    const memory::dim n = 300, b = 64;
    const memory::data_type in_type = precision == "bf16" ? memory::data_type::bf16 : memory::data_type::f32;
    const auto f32 = memory::data_type::f32;
    // oneDNN's fast matmul (brgemm) wants its result row-major, so each product runs as its
    // transpose: a column-major matrix is the row-major ("ab") view of its transpose, and a
    // row-major view of a column-major buffer is "ba". C^T = B^T A^T:
    //   Y = W X:       Y^T = X^T W^T    (X^T ab, W^T ab, Y^T ab)
    //   dW = dY X^T:   dW^T = X dY^T    (X ba, dY^T ab, dW^T ab)
    //   dX = W^T dY:   dX^T = dY^T W    (dY^T ab, W ba, dX^T ab)
    using tag = memory::format_tag;
    struct Product {
      memory::desc src, weights, dst;
    };
    const Product products[3] = {
        {memory::desc({b, n}, in_type, tag::ab), memory::desc({n, n}, in_type, tag::ab),
         memory::desc({b, n}, f32, tag::ab)},
        {memory::desc({n, b}, in_type, tag::ba), memory::desc({b, n}, in_type, tag::ab),
         memory::desc({n, n}, f32, tag::ab)},
        {memory::desc({b, n}, in_type, tag::ab), memory::desc({n, n}, in_type, tag::ba),
         memory::desc({b, n}, f32, tag::ab)}};
    double total_s = 0, total_flops = 0;
    std::string impls;
    for (const Product& p : products) {
      memory a(p.src, engine), bm(p.weights, engine), c(p.dst, engine);
      for (memory* m : {&a, &bm}) {  // values in [-1, 1], as the own kernel's bench uses
        // Filled in f32, then converted to the operand's type by oneDNN's own reorder.
        const memory::desc f32_desc(m->get_desc().dims(), f32, memory::format_tag::ab);
        memory values(f32_desc, engine);
        auto* v = static_cast<float*>(values.get_data_handle());
        for (size_t i = 0; i < f32_desc.get_size() / sizeof(float); ++i)
          v[i] = static_cast<float>(std::rand()) / RAND_MAX * 2.0f - 1.0f;
        dnnl::reorder(values, *m).execute(stream, values, *m);
        stream.wait();
      }
      const dnnl::matmul::primitive_desc pd(dnnl::matmul::desc(p.src, p.weights, p.dst), engine);
      const dnnl::matmul matmul(pd);
      impls += std::string(impls.empty() ? "" : ",") + pd.impl_info_str();
      const auto run = [&] {
        matmul.execute(stream, {{DNNL_ARG_SRC, a}, {DNNL_ARG_WEIGHTS, bm}, {DNNL_ARG_DST, c}});
        stream.wait();
      };
      run();
      const double flops = 2.0 * p.src.dims()[0] * p.src.dims()[1] * p.weights.dims()[1];
      int count = 0;
      const double t0 = Now();
      while (Now() - t0 < seconds / 3) {
        for (int i = 0; i < 20; ++i) run();
        count += 20;
      }
      total_s += Now() - t0;
      total_flops += flops * count;
    }
    std::printf(
        "{\"gflops\": %.2f, \"isa\": \"%s\", \"precision\": \"%s\", \"implementations\": \"%s\", "
        "\"onednn\": \"%d.%d.%d\"}\n",
        total_flops / total_s / 1e9, IsaName(dnnl::get_effective_cpu_isa()), precision.c_str(), impls.c_str(),
        dnnl_version()->major, dnnl_version()->minor, dnnl_version()->patch);
  } catch (const dnnl::error& e) {
    std::fprintf(stderr, "onednn_peer: oneDNN: %s (status %d)\n", e.what(), static_cast<int>(e.status));
    return 1;
  }
  return 0;
}
