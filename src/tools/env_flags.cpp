#include "env_flags.h"

#include "copycat/common/check.h"
#include "copycat/common/options.h"

namespace copycat::cli {

Args::Spec EnvFlag() { return {"env", "one of the six gym robots", true, ""}; }
Args::Spec RobotFileFlag() {
  return {"robot", "or a robot file: any MuJoCo robot (docs/your_robot.md)", true, ""};
}
Args::Spec ProtocolFlag() { return {"protocol", "--env: paper or gym", true, "paper"}; }

sim::EnvOptions EnvFromFlags(const Args& args, const std::string& command) {
  COPYCAT_CHECK_ARG(args.Has("env") != args.Has("robot"), "copycat ", command,
                    ": one of --env (a gym robot) or --robot (a robot file) is required");
  sim::EnvOptions env;
  env.clip_actions = true;
  if (args.Has("robot")) {
    args.GoesWith({"protocol"}, "--env (a gym robot); a robot file sets its own control rate");
    env.robot_file = args.Get("robot");
  } else {
    env.robot = args.Get("env");
    env.protocol = EnumFromString<sim::Protocol>(args.Get("protocol"), "--protocol");
  }
  return sim::Env(env).options();  // names an unknown robot or a bad file; the robot file's name
}

}  // namespace copycat::cli
