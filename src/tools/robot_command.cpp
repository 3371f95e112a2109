// `copycat robot init|check|urdf`: robot files (sim/robot_file.h) for any MuJoCo robot.
#include <iostream>

#include "cli_args.h"
#include "commands.h"
#include "copycat/common/check.h"
#include "copycat/common/paths.h"
#include "copycat/common/table.h"
#include "copycat/sim/mujoco_handle.h"
#include "copycat/sim/robot_file.h"
#include "copycat/sim/urdf_export.h"

namespace copycat::cli {
namespace {

void PrintSummary(const sim::RobotFile& r, const mjModel& m) {
  std::cout << "robot " << r.name << ": model " << r.ModelPath() << " (timestep " << m.opt.timestep
            << " s), control period " << sim::ControlPeriod(r, m) << " s, " << r.episode_steps
            << "-step episodes, " << (r.has_task() ? "a task" : "no task (imitation only)") << "\n";
  Table t({"observed joint", "velocity too"});
  for (const auto& j : r.observe) {
    bool v = false;
    for (const auto& k : r.observe_velocities) v = v || k == j;
    t.AddRow({j, v ? "yes" : "no"});
  }
  std::cout << t.ToMarkdown() << "\n";
  Table c({"command", "actuator", "kind", "low", "high"});
  for (size_t i = 0; i < r.command.size(); ++i) {
    const auto& s = r.command[i];
    c.AddRow(
        {std::to_string(i), s.actuator, EnumToString(s.kind), Format("%g", s.low), Format("%g", s.high)});
  }
  std::cout << c.ToMarkdown();
}

int RunInit(const std::vector<std::string>& argv) {
  Args args("robot init",
            "Writes a starting robot file for a MuJoCo model (MJCF, or URDF where MuJoCo's compiler\n"
            "loads it): every hinge and slide joint observed, every actuator commanded with its kind\n"
            "(motor: effort; position or velocity servo) and its ctrlrange as limits, the control\n"
            "period timestep x --frame-skip, no task. Edit it, then `copycat robot check`.",
            {{"model", "the MJCF or URDF file", true, ""},
             {"out", "robot file to write", true, "robot.yaml"},
             {"name", "the robot's name", true, "the model file's stem"},
             {"frame-skip", "physics steps per control step", true, "1"},
             {"force", "overwrite --out if it exists", false, ""}});
  if (!args.ParseOrPrintHelp(argv)) return 0;
  COPYCAT_CHECK_ARG(args.Has("model"), "--model is required");
  const std::string out = args.Get("out");
  COPYCAT_CHECK_ARG(!FileExists(out) || args.Has("force"), "--out '", out,
                    "' exists; pass --force to overwrite it");
  CheckWritableFile(out, "copycat robot init: --out");
  const sim::RobotFile r =
      sim::InitRobotFile(args.Get("model"), out, args.Has("name") ? args.Get("name") : "",
                         static_cast<int>(args.GetInt("frame-skip")));
  WriteFileAtomic(out, RobotFileYaml(r), "robot file");
  const sim::UniqueMjModel m = sim::LoadMjModel(r.ModelPath());
  PrintSummary(sim::LoadRobotFile(out), *m);
  std::cerr << "copycat robot init: wrote " << out << "\n";
  return 0;
}

int RunCheck(const std::vector<std::string>& argv) {
  Args args("robot check",
            "Reads a robot file, compiles its model and checks every key against it (joints,\n"
            "actuators, kinds, limits, control period, task bodies and sites); prints what the\n"
            "policy observes and commands.",
            {{"robot", "the robot file", true, ""}});
  if (!args.ParseOrPrintHelp(argv)) return 0;
  COPYCAT_CHECK_ARG(args.Has("robot"), "--robot is required");
  const sim::RobotFile r = sim::LoadRobotFile(args.Get("robot"));
  const sim::UniqueMjModel m = sim::LoadMjModel(r.ModelPath());
  PrintSummary(r, *m);
  return 0;
}

}  // namespace

int RunUrdf(const std::vector<std::string>& argv) {
  Args args("robot urdf",
            "Prints the URDF of a robot file's model (its bodies as links, its joints, the geoms as\n"
            "visuals): the robot_description that robot_state_publisher and RViz take\n"
            "(robot.launch reads it so).",
            {{"robot", "the robot file", true, ""}});
  if (!args.ParseOrPrintHelp(argv)) return 0;
  COPYCAT_CHECK_ARG(args.Has("robot"), "--robot is required");
  const sim::RobotFile r = sim::LoadRobotFile(args.Get("robot"));
  const sim::UniqueMjModel m = sim::LoadMjModel(r.ModelPath());
  std::cout << sim::ExportUrdf(*m, r.name);
  return 0;
}

int RunRobot(const std::vector<std::string>& argv) {
  const std::string usage =
      "usage: copycat robot init --model X.xml [--out robot.yaml]   a starting robot file\n"
      "       copycat robot check --robot robot.yaml                 check it against its model\n"
      "       copycat robot urdf --robot robot.yaml                  print its model's URDF\n";
  if (argv.empty() || argv[0] == "--help" || argv[0] == "-h") {
    std::cout << usage;
    return argv.empty() ? 2 : 0;
  }
  const std::vector<std::string> rest(argv.begin() + 1, argv.end());
  if (argv[0] == "init") return RunInit(rest);
  if (argv[0] == "check") return RunCheck(rest);
  if (argv[0] == "urdf") return RunUrdf(rest);
  throw InvalidArgument(StrCat("unknown subcommand '", argv[0], "'; expected init, check or urdf\n", usage));
}

}  // namespace copycat::cli
