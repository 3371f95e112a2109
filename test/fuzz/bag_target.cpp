#include <unistd.h>

#include <cstdio>
#include <fstream>
#include <string>

#include "copycat/common/check.h"
#include "copycat_ros/demo_bag.h"
#include "fuzz_targets.h"

namespace copycat::fuzz {

void Bag(const uint8_t* data, size_t size) {
  const std::string path = "/tmp/copycat_fuzz_bag_" + std::to_string(::getpid()) + ".bag";
  {
    std::ofstream out(path, std::ios::binary | std::ios::trunc);
    out.write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
  }
  try {
    copycat_ros::ReadDemoBag(path);
  } catch (const InvalidArgument&) {
  } catch (const FailedPrecondition&) {
  }
  std::remove(path.c_str());
}

}  // namespace copycat::fuzz
