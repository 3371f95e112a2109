#include <string>

#include "copycat/hdf5/robomimic.h"
#include "fuzz_targets.h"

namespace copycat::fuzz {

void Robomimic(const uint8_t* data, size_t size) {
  WithTempFile(data, size, ".hdf5",
               [](const std::string& path) { hdf5::ReadRobomimic(path, sim::EnvOptions(), {}); });
}

}  // namespace copycat::fuzz
