#include "test_util.h"

#include <cstdlib>

#include "copycat/common/paths.h"

namespace copycat::sim::testing {

std::string ReferenceAssetDir() {
  if (const char* env = std::getenv("COPYCAT_REFERENCE_ASSETS")) return env;
  const std::string dir = std::string(COPYCAT_SOURCE_DIR) + "/../shared/reference/gym_mujoco_assets";
  return FileExists(dir + "/hopper.xml") ? dir : "";
}

}  // namespace copycat::sim::testing
