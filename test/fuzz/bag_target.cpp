#include <string>

#include "copycat_ros/demo_bag.h"
#include "copycat_ros/recording.h"
#include "fuzz_targets.h"

namespace copycat::fuzz {

void Bag(const uint8_t* data, size_t size) {
  WithTempFile(data, size, ".bag", [](const std::string& path) { copycat_ros::ReadDemoBag(path); });
}

void RecordingBag(const uint8_t* data, size_t size) {
  static const std::string robot = std::string(COPYCAT_SOURCE_DIR) + "/test/data/robots/three_link_arm.yaml";
  WithTempFile(data, size, "_recording.bag", [](const std::string& path) {
    copycat_ros::ImportRecording(path, robot, copycat::data::ImportOptions());
  });
}

}  // namespace copycat::fuzz
