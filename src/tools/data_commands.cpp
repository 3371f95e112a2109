// `copycat record`: expert demonstrations into a bag (the same bag the recorder node writes).
#include <iostream>

#include "cli_args.h"
#include "commands.h"
#include "copycat/common/check.h"
#include "copycat/common/table.h"
#include "copycat/rl/trpo.h"
#include "copycat_ros/demo_bag.h"

namespace copycat::cli {
namespace {

class ExpertPolicy : public data::FullStatePolicy {
 public:
  explicit ExpertPolicy(rl::Expert& e) : e_(e) {}
  void Act(const double* full_obs, double* action) override { e_.Act(full_obs, action); }

 private:
  rl::Expert& e_;
};

}  // namespace

int RunRecord(const std::vector<std::string>& argv) {
  Args args("record",
            "Rolls a TRPO expert out (deterministic, full state) and writes a demonstration bag:\n"
            "per step the positions-only observation, the full state, the action and the\n"
            "step outcome, plus metadata (see include/copycat_ros/demo_bag.h). Whole episodes\n"
            "until at least --transitions steps; episode e is seeded MixSeed(seed, e).",
            {{"env", "robot (must match the expert)", true, ""},
             {"expert", "expert checkpoint", true, "experts/<robot>/expert.ckpt"},
             {"transitions", "minimum number of recorded steps", true, "20000"},
             {"protocol", "gym or paper", true, "paper"},
             {"seed", "random seed", true, "0"},
             {"out", "bag to write", true, "demos.bag"}});
  args.Parse(argv);
  if (args.help()) {
    std::cout << args.Usage();
    return 0;
  }
  COPYCAT_CHECK_ARG(args.Has("env"), "copycat record: --env is required");
  const std::string robot = args.Get("env");
  const std::string expert_path = args.Has("expert") ? args.Get("expert") : "experts/" + robot + "/expert.ckpt";
  auto expert = rl::Expert::Load(expert_path);
  COPYCAT_CHECK_ARG(expert->robot() == robot, "copycat record: expert '", expert_path, "' is for '", expert->robot(),
                    "', not '", robot, "'");
  sim::EnvOptions env;
  env.robot = robot;
  env.protocol = EnumFromString<sim::Protocol>(args.Get("protocol"), "--protocol");
  env.clip_actions = true;
  ExpertPolicy policy(*expert);
  data::DemoSet set = data::Record(env, policy, args.GetInt("transitions"), static_cast<uint64_t>(args.GetInt("seed")));
  set.expert_checksum = expert->checksum();
  set.expert_path = expert_path;
  copycat_ros::WriteDemoBag(args.Get("out"), set);
  std::cout << Format("recorded %s: %zu episodes, %lld transitions, mean return %.1f -> %s\n", robot.c_str(),
                      set.episodes.size(), static_cast<long long>(set.transitions()), set.mean_return(),
                      args.Get("out").c_str());
  return 0;
}

}  // namespace copycat::cli
