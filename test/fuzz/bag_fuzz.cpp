// libFuzzer target: demonstration bag bytes (scripts/fuzz.sh builds it with clang -fsanitize=fuzzer).
#include "fuzz_targets.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  copycat::fuzz::Bag(data, size);
  return 0;
}
