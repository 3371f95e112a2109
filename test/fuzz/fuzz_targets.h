// The inputs a user or an attacker controls, each behind one function that must never crash,
// hang or allocate without bound, whatever the bytes: it either accepts them or throws
// copycat::InvalidArgument / FailedPrecondition. libFuzzer drives them (test/fuzz/*_fuzz.cpp,
// scripts/fuzz.sh); the corpus replay test runs every saved input through them in CI.
#pragma once

#include <cstddef>
#include <cstdint>

namespace copycat::fuzz {

// A checkpoint file's bytes: parsed, then loaded as whatever kind it claims (policy, expert).
void Checkpoint(const uint8_t* data, size_t size);
// A demonstration bag's bytes (written to a temporary file, then read as `copycat train`
// reads it). In the ROS glue: test/fuzz/bag_target.cpp, linked with copycat_ros.
void Bag(const uint8_t* data, size_t size);
// A YAML config's text: loaded as each options struct a user writes (env, train, TRPO,
// experiment, source, DAgger).
void Options(const uint8_t* data, size_t size);

}  // namespace copycat::fuzz
