// libFuzzer target: HDF5 file bytes read as robomimic's layout (scripts/fuzz.sh).
#include "fuzz_targets.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  copycat::fuzz::Robomimic(data, size);
  return 0;
}
