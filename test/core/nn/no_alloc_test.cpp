// After the first iteration, a training step allocates nothing. This binary counts every heap
// allocation of the process: it defines malloc and its relatives over glibc's __libc_*
// entry points, which the dynamic linker binds for the core library too. Eigen's matrices
// allocate with malloc and operator new goes through it, so both are seen.
#include <gtest/gtest.h>

#include <atomic>
#include <cerrno>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <vector>

#include "copycat/il/fca.h"
#include "copycat/nn/gemm.h"

// Under AddressSanitizer (-DCOPYCAT_SANITIZE=ON) the sanitizer owns malloc: nothing is counted
// and the tests skip.
#if defined(__SANITIZE_ADDRESS__)
#define COPYCAT_COUNT_MALLOC 0
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
#define COPYCAT_COUNT_MALLOC 0
#endif
#endif
#ifndef COPYCAT_COUNT_MALLOC
#define COPYCAT_COUNT_MALLOC 1
#endif

#if COPYCAT_COUNT_MALLOC
extern "C" {
void* __libc_malloc(size_t);
void* __libc_calloc(size_t, size_t);
void* __libc_realloc(void*, size_t);
void* __libc_memalign(size_t, size_t);
void __libc_free(void*);
}

namespace {
std::atomic<long> g_allocations{0};
}

extern "C" {
void* malloc(size_t n) {
  ++g_allocations;
  return __libc_malloc(n);
}
void* calloc(size_t n, size_t size) {
  ++g_allocations;
  return __libc_calloc(n, size);
}
void* realloc(void* p, size_t n) {
  ++g_allocations;
  return __libc_realloc(p, n);
}
void* memalign(size_t alignment, size_t n) {
  ++g_allocations;
  return __libc_memalign(alignment, n);
}
void* aligned_alloc(size_t alignment, size_t n) { return memalign(alignment, n); }
int posix_memalign(void** out, size_t alignment, size_t n) {
  void* p = memalign(alignment, n);
  if (p == nullptr) return ENOMEM;
  *out = p;
  return 0;
}
void free(void* p) { __libc_free(p); }
}
#endif

namespace copycat::il {
namespace {

class NoAllocation : public ::testing::Test {
 protected:
  void SetUp() override {
    if (!COPYCAT_COUNT_MALLOC) GTEST_SKIP() << "AddressSanitizer owns malloc: allocations are not counted";
  }
};

long AllocationsOf(const std::function<void()>& f) {
  const long before = g_allocations.load();
  f();
  return g_allocations.load() - before;
}

// A model of history 2 on 10 inputs (two observations of 5). `stage2_after`: a two-stage model
// goes to stage 2 after that many warm-up steps.
void ExpectNoAllocationAfterWarmUp(const FcaOptions& options, bool with_weights = false,
                                   int stage2_after = -1) {
  FcaModel model(10, 3, options, 0, /*history=*/2);
  nn::Mat x = nn::Mat::Random(10, 64), a = nn::Mat::Random(3, 64), ap = nn::Mat::Random(3, 64);
  const nn::Mat w = nn::Mat::Constant(1, 64, 1.5);
  const nn::Mat* weights = with_weights ? &w : nullptr;
  for (int i = 0; i <= stage2_after; ++i) model.TrainStep(x, a, ap, weights);
  if (stage2_after >= 0) model.BeginStage2();
  model.TrainStep(x, a, ap, weights);
  EXPECT_EQ(AllocationsOf([&] {
              for (int i = 0; i < 10; ++i) model.TrainStep(x, a, ap, weights);
            }),
            0);
}

// The model without FCA's parts: what BC-OH trains, and what the other methods add theirs to.
FcaOptions Bc() {
  FcaOptions o;
  o.bottleneck = false;
  o.adversary = false;
  return o;
}

TEST_F(NoAllocation, TheCounterSeesEigenAndOperatorNew) {
  // The volatile sinks keep the compiler from eliding the allocations.
  static volatile float value_sink = 0;
  EXPECT_GE(AllocationsOf([] {
              nn::Mat m(300, 300);
              m.setConstant(2);
              value_sink = m.sum();
            }),
            1);
  EXPECT_EQ(value_sink, 2.0f * 300 * 300);
  static std::vector<int>* volatile sink = nullptr;
  EXPECT_GE(AllocationsOf([] {
              sink = new std::vector<int>(100);
              delete sink;
            }),
            2);
}

TEST_F(NoAllocation, FcaTrainingStep) { ExpectNoAllocationAfterWarmUp(FcaOptions{}); }

// bf16 (train.precision): the packed operands live in per-thread buffers sized once.
TEST_F(NoAllocation, FcaTrainingStepInBf16) {
  if (!nn::Bf16Available()) GTEST_SKIP() << "this CPU has no AVX512_BF16";
  const nn::ScopedPrecision bf16(nn::Precision::kBf16);
  ExpectNoAllocationAfterWarmUp(FcaOptions{});
}

TEST_F(NoAllocation, FcaWithEmbeddingNoise) {
  FcaOptions o;
  o.d_noise_std = 1.5;
  ExpectNoAllocationAfterWarmUp(o);
}

TEST_F(NoAllocation, BcStep) { ExpectNoAllocationAfterWarmUp(Bc()); }

TEST_F(NoAllocation, KeyframeWeightedBcStep) { ExpectNoAllocationAfterWarmUp(Bc(), /*with_weights=*/true); }

TEST_F(NoAllocation, TwoStageRecipeInBothStages) {
  FcaOptions o;
  o.ib_recipe = IbRecipe::kTwoStage;
  ExpectNoAllocationAfterWarmUp(o);                                              // stage 1
  ExpectNoAllocationAfterWarmUp(o, /*with_weights=*/false, /*stage2_after=*/2);  // stage 2
}

TEST_F(NoAllocation, GruEncoderStep) {
  FcaOptions o = Bc();
  o.encoder = EncoderType::kGru;
  ExpectNoAllocationAfterWarmUp(o);
}

TEST_F(NoAllocation, PalrStepInBothPrecisions) {
  for (bool double_precision : {true, false}) {
    FcaOptions o = Bc();
    o.hscic_weight = 10;
    o.hscic_double = double_precision;
    ExpectNoAllocationAfterWarmUp(o);
  }
}

// The baselines' and the successors' own parts: BC-SO's mask, Dropout-BC's dropout, RAP's
// two branches, CCIL's graph mask.
TEST_F(NoAllocation, TheOtherMethodsParts) {
  FcaOptions o = Bc();
  o.mask_history = true;
  ExpectNoAllocationAfterWarmUp(o);
  o = Bc();
  o.input_dropout = 0.5;
  ExpectNoAllocationAfterWarmUp(o);
  o = Bc();
  o.residual_branches = true;
  ExpectNoAllocationAfterWarmUp(o);
  o = Bc();
  o.graph_mask = true;
  ExpectNoAllocationAfterWarmUp(o);
}

}  // namespace
}  // namespace copycat::il
