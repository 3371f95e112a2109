// libFuzzer target: YAML options text (scripts/fuzz.sh builds it with clang -fsanitize=fuzzer).
#include "fuzz_targets.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  copycat::fuzz::Options(data, size);
  return 0;
}
