// The inputs a user or an attacker controls, each behind one function that must never crash,
// hang or allocate without bound, whatever the bytes: it either accepts them or throws
// copycat::InvalidArgument / FailedPrecondition. libFuzzer drives them (test/fuzz/*_fuzz.cpp,
// scripts/fuzz.sh); the corpus replay test runs every saved input through them in CI.
#pragma once

#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <fstream>
#include <functional>
#include <string>

#include "copycat/common/check.h"

namespace copycat::fuzz {

// The bytes into a temporary file (named with `suffix`) for `read`, which may accept them or
// refuse them with InvalidArgument / FailedPrecondition; anything else escapes.
inline void WithTempFile(const uint8_t* data, size_t size, const char* suffix,
                         const std::function<void(const std::string&)>& read) {
  const std::string path = "/tmp/copycat_fuzz_" + std::to_string(::getpid()) + suffix;
  {
    std::ofstream out(path, std::ios::binary | std::ios::trunc);
    out.write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
  }
  try {
    read(path);
  } catch (const InvalidArgument&) {
  } catch (const FailedPrecondition&) {
  }
  std::remove(path.c_str());
}

// A checkpoint file's bytes: parsed, then loaded as whatever kind it claims (policy, expert).
void Checkpoint(const uint8_t* data, size_t size);
// A demonstration bag's bytes (written to a temporary file, then read as `copycat train`
// reads it). In the ROS glue: test/fuzz/bag_target.cpp, linked with copycat_ros.
void Bag(const uint8_t* data, size_t size);
// A plain `rosbag record` bag's bytes, imported as `copycat import-bag --robot` does for the
// test arm (test/data/robots/three_link_arm.yaml). In the ROS glue: test/fuzz/bag_target.cpp.
void RecordingBag(const uint8_t* data, size_t size);
// An HDF5 file's bytes, read as robomimic's layout for Hopper (test/fuzz/hdf5_target.cpp,
// linked with copycat_hdf5).
void Robomimic(const uint8_t* data, size_t size);
// A YAML config's text: loaded as each options struct a user writes (env, train, TRPO,
// experiment, source, DAgger).
void Options(const uint8_t* data, size_t size);

}  // namespace copycat::fuzz
