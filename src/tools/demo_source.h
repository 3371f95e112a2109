// Recording expert demonstrations for the commands (record, pipeline, experiment): the
// shipped expert rolled out under the paper protocol, clipped actions, the DemoSet with the
// expert's checksum and path.
#pragma once

#include <cstdint>
#include <string>

#include "copycat/data/demonstrations.h"

namespace copycat::cli {

// experts/<robot>/expert.ckpt in the data root.
std::string DefaultExpertPath(const std::string& robot);

// Throws InvalidArgument if the expert is for another robot.
data::DemoSet RecordExpertDemos(const sim::EnvOptions& env, const std::string& expert_path, int64_t transitions,
                                uint64_t seed);
// One of the six robots under `protocol`, clipped actions.
data::DemoSet RecordExpertDemos(const std::string& robot, const std::string& expert_path,
                                sim::Protocol protocol, int64_t transitions, uint64_t seed);

}  // namespace copycat::cli
