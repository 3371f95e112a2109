// After the first iteration, a training step allocates nothing: this binary replaces the
// global operator new with a counting one.
#include <gtest/gtest.h>

#include <atomic>
#include <cstdlib>
#include <new>

#include "copycat/il/fca.h"

namespace {
std::atomic<long> g_allocations{0};
}

void* operator new(std::size_t n) {
  ++g_allocations;
  if (void* p = std::malloc(n == 0 ? 1 : n)) return p;
  throw std::bad_alloc();
}
void* operator new[](std::size_t n) { return operator new(n); }
void operator delete(void* p) noexcept { std::free(p); }
void operator delete[](void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t) noexcept { std::free(p); }

namespace copycat::il {
namespace {

void ExpectNoAllocationAfterWarmUp(const FcaOptions& options) {
  FcaModel model(10, 3, options, 0);
  nn::Mat x = nn::Mat::Random(10, 64), a = nn::Mat::Random(3, 64), ap = nn::Mat::Random(3, 64);
  model.TrainStep(x, a, ap);
  const long before = g_allocations.load();
  for (int i = 0; i < 10; ++i) model.TrainStep(x, a, ap);
  EXPECT_EQ(g_allocations.load() - before, 0);
  // The counter works: a heap allocation is seen.
  const long probe = g_allocations.load();
  auto* v = new std::vector<int>(100);
  delete v;
  EXPECT_GE(g_allocations.load() - probe, 2);
}

TEST(NoAllocation, FcaTrainingStep) { ExpectNoAllocationAfterWarmUp(FcaOptions{}); }

TEST(NoAllocation, FcaWithEmbeddingNoise) {
  FcaOptions o;
  o.d_noise_std = 1.5;
  ExpectNoAllocationAfterWarmUp(o);
}

TEST(NoAllocation, BcStep) {
  FcaOptions o;
  o.bottleneck = false;
  o.adversary = false;
  ExpectNoAllocationAfterWarmUp(o);
}

}  // namespace
}  // namespace copycat::il
