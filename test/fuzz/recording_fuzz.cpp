// libFuzzer target: plain rosbag record bytes imported for a robot file (scripts/fuzz.sh).
#include "fuzz_targets.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  copycat::fuzz::RecordingBag(data, size);
  return 0;
}
