// The robot flags of the commands, written once: --env ROBOT [--protocol paper|gym] for one of
// the six gym robots, or --robot ROBOT_FILE for any MuJoCo robot (docs/your_robot.md).
#pragma once

#include <string>

#include "cli_args.h"
#include "copycat/sim/env.h"

namespace copycat::cli {

// The flags' specs, for a command's Args (protocol only where `with_protocol`).
Args::Spec EnvFlag();
Args::Spec RobotFileFlag();
Args::Spec ProtocolFlag();

// The environment the flags name, clip_actions on; an unknown robot or a bad robot file is
// refused here, naming it. InvalidArgument unless exactly one of --env and --robot is given.
sim::EnvOptions EnvFromFlags(const Args& args, const std::string& command);

}  // namespace copycat::cli
