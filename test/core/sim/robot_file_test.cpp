// Robot files (sim/robot_file.h) on two robots written for the tests, none of the six: a
// three-link arm with a target site (motors) and a legged robot with a free root (servos).
#include "copycat/sim/robot_file.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "copycat/common/check.h"
#include "copycat/common/paths.h"
#include "copycat/sim/env.h"

namespace copycat::sim {
namespace {

std::string Data(const std::string& name) {
  return std::string(COPYCAT_SOURCE_DIR) + "/test/data/robots/" + name;
}

std::string TempDir() {
  const std::string dir = ::testing::TempDir() + "/copycat_robot_" + std::to_string(::getpid());
  std::filesystem::create_directories(dir);
  return dir;
}

std::string Write(const std::string& name, const std::string& text) {
  const std::string path = TempDir() + "/" + name;
  std::ofstream(path) << text;
  return path;
}

std::string ErrorOf(const std::string& path) {
  try {
    LoadRobotFile(path);
  } catch (const InvalidArgument& e) {
    return e.what();
  }
  return "(accepted)";
}

// A valid arm file; `edit` replaces one line of it.
std::string ArmFile(const std::string& from = "", const std::string& to = "") {
  std::string text =
      "robot:\n"
      "  name: arm\n"
      "  model: " +
      Data("three_link_arm.xml") +
      "\n"
      "  control_period_s: 0.01\n"
      "  observe: [shoulder, elbow, wrist]\n"
      "  command:\n"
      "    - {actuator: shoulder_motor, kind: effort, low: -1, high: 1}\n"
      "    - {actuator: elbow_motor, kind: effort, low: -1, high: 1}\n"
      "  task:\n"
      "    site_distance: {from: fingertip, to: target, weight: 1}\n"
      "    control_cost: 0.1\n";
  if (!from.empty()) {
    const size_t at = text.find(from);
    EXPECT_NE(at, std::string::npos) << from;
    text.replace(at, from.size(), to);
  }
  return text;
}

TEST(RobotFile, InitListsTheModelsJointsAndActuatorsAndRoundTrips) {
  const std::string out = TempDir() + "/arm.yaml";
  const RobotFile r = InitRobotFile(Data("three_link_arm.xml"), out, "", 5);
  EXPECT_EQ(r.name, "three_link_arm");
  EXPECT_EQ(r.observe, (std::vector<std::string>{"shoulder", "elbow", "wrist", "target_x", "target_y"}));
  ASSERT_EQ(r.command.size(), 3u);
  EXPECT_EQ(r.command[2].actuator, "wrist_motor");
  EXPECT_EQ(r.command[2].kind, CommandKind::kEffort);
  EXPECT_EQ(r.command[2].low, -0.5);
  EXPECT_EQ(r.command[2].high, 0.5);
  EXPECT_DOUBLE_EQ(r.control_period_s, 0.01);  // 0.002 x 5
  EXPECT_FALSE(r.has_task());
  // The model path is relative to the file, and the file reads back as written.
  EXPECT_FALSE(std::filesystem::path(r.model).is_absolute()) << r.model;
  WriteFileAtomic(out, RobotFileYaml(r));
  const RobotFile back = LoadRobotFile(out);
  EXPECT_EQ(RobotFileYaml(back), RobotFileYaml(r));
  EXPECT_EQ(std::filesystem::canonical(back.ModelPath()),
            std::filesystem::canonical(Data("three_link_arm.xml")));
}

TEST(RobotFile, AFreeRootIsNotObservedAndServoKindsComeFromTheModel) {
  const RobotFile r = InitRobotFile(Data("planar_walker.xml"), TempDir() + "/walker.yaml", "walker", 1);
  EXPECT_EQ(r.observe, (std::vector<std::string>{"left_hip", "left_knee", "right_hip", "right_knee"}));
  ASSERT_EQ(r.command.size(), 4u);
  EXPECT_EQ(r.command[0].kind, CommandKind::kPosition);
  EXPECT_EQ(r.command[1].low, -1.5);
  EXPECT_EQ(r.command[1].high, 0.0);
  EXPECT_EQ(r.command[3].kind, CommandKind::kVelocity);
  EXPECT_DOUBLE_EQ(r.control_period_s, 0.004);
}

TEST(RobotFile, AValidFileWithATaskLoads) {
  const RobotFile r = LoadRobotFile(Write("arm_ok.yaml", ArmFile()));
  EXPECT_TRUE(r.has_task());
  EXPECT_EQ(r.task.site_distance.to, "target");
  // Without a task it is valid too.
  const RobotFile no_task = LoadRobotFile(Write(
      "arm_no_task.yaml", ArmFile("  task:\n    site_distance: {from: fingertip, to: target, weight: 1}\n"
                                  "    control_cost: 0.1\n",
                                  "")));
  EXPECT_FALSE(no_task.has_task());
}

// Each bad file is refused with one message that names the file, the key and what is expected.
TEST(RobotFile, BadFilesAreRefusedNamingTheKeyAndTheFile) {
  struct Case {
    std::string name, from, to, expected;
  };
  const std::vector<Case> cases = {
      {"joint", "[shoulder, elbow, wrist]", "[shoulder, nope]",
       "robot.observe[1]: the model has no joint 'nope'; its hinge and slide joints: shoulder, elbow, wrist, "
       "target_x, target_y"},
      {"actuator", "actuator: elbow_motor", "actuator: knee_motor",
       "robot.command[1]: the model has no actuator 'knee_motor'; its actuators: shoulder_motor, "
       "elbow_motor, "
       "wrist_motor"},
      {"key", "  control_period_s: 0.01\n", "  control_period_s: 0.01\n  speed: 3\n",
       ": robot: unknown key 'speed'; expected one of:"},
      {"period", "control_period_s: 0.01", "control_period_s: 0.003",
       "robot.control_period_s is 0.003 s; expected a multiple of the model's timestep 0.002 s"},
      {"kind", "actuator: elbow_motor, kind: effort", "actuator: elbow_motor, kind: position",
       "robot.command[1]: actuator 'elbow_motor' is a effort actuator in the model, not position"},
      {"limits", "actuator: elbow_motor, kind: effort, low: -1, high: 1",
       "actuator: elbow_motor, kind: effort, low: -3, high: 1",
       "robot.command[1]: limits -3..1 of actuator 'elbow_motor' leave its ctrlrange -1..1"},
      {"site", "to: target", "to: goal",
       "robot.task.site_distance.to: the model has no site 'goal'; its sites: fingertip, target"},
      {"type", "control_period_s: 0.01", "control_period_s: fast",
       "robot.control_period_s: expected a number"},
  };
  for (const Case& c : cases) {
    const std::string path = Write("bad_" + c.name + ".yaml", ArmFile(c.from, c.to));
    const std::string e = ErrorOf(path);
    EXPECT_NE(e.find(c.expected), std::string::npos) << c.name << ": " << e;
    EXPECT_NE(e.find(path), std::string::npos) << c.name << ": the file is not named: " << e;
  }
  // A free joint cannot be observed as one position.
  const std::string walker =
      Write("bad_free.yaml", "robot:\n  name: w\n  model: " + Data("planar_walker.xml") +
                                 "\n  observe: [root]\n  command: [{actuator: left_hip_servo, kind: "
                                 "position, low: -1, high: 1}]\n");
  EXPECT_NE(
      ErrorOf(walker).find("robot.observe[0]: joint 'root' is a free joint; expected a hinge or slide joint"),
      std::string::npos)
      << ErrorOf(walker);
  // A model MuJoCo refuses: MuJoCo's own message.
  const std::string broken =
      Write("broken.xml", "<mujoco><worldbody><body><joint type='bogus'/></body></worldbody></mujoco>");
  const std::string e =
      ErrorOf(Write("bad_model.yaml", ArmFile("model: " + Data("three_link_arm.xml"), "model: " + broken)));
  EXPECT_NE(e.find("robot.model: MuJoCo refuses the model"), std::string::npos) << e;
  EXPECT_NE(e.find("bogus"), std::string::npos) << e;
  // The top level, a missing model file, a missing robot file.
  EXPECT_NE(ErrorOf(Write("bad_top.yaml", "name: arm\n")).find("expected one top-level key, `robot:`"),
            std::string::npos);
  const std::string missing =
      ErrorOf(Write("bad_missing.yaml", ArmFile("model: " + Data("three_link_arm.xml"), "model: nope.xml")));
  const std::string beside = (std::filesystem::path(TempDir()) / "nope.xml").lexically_normal().string();
  EXPECT_NE(missing.find("robot.model: '" + beside + "' does not exist"), std::string::npos) << missing;
  EXPECT_NE(ErrorOf(TempDir() + "/none.yaml").find("does not exist"), std::string::npos);
}

}  // namespace
}  // namespace copycat::sim

namespace copycat::sim {
namespace {

// The robot of a robot file as an environment: its sizes, its commands into the actuators it
// names (the others stay 0), its timing under either protocol, and its task's reward and
// termination, each against a hand computation on the compiled model.
TEST(GenericTask, TheRobotFilesRobotStepsAsItsFileSays) {
  EnvOptions o;
  o.robot_file = Write("arm_env.yaml", ArmFile());
  Env env(o);
  EXPECT_EQ(env.spec().name, "arm");
  EXPECT_EQ(env.options().robot, "arm");  // not EnvOptions' default "hopper"
  EXPECT_EQ(env.action_dim(), 2);                  // shoulder and elbow; the wrist motor is not commanded
  EXPECT_EQ(env.obs_dim(ObsMode::kPositions), 3);  // shoulder, elbow, wrist
  EXPECT_EQ(env.obs_dim(ObsMode::kFull), env.model()->nq + env.model()->nv);
  EXPECT_EQ(env.timing().frame_skip, 5);  // 0.01 s / 0.002 s
  EXPECT_EQ(env.timing().max_episode_steps, 1000);
  EXPECT_DOUBLE_EQ(env.timing().reward_scale, 1.0);
  o.protocol = Protocol::kGym;
  EXPECT_EQ(Env(o).timing().frame_skip, 5);  // the file's timing under either protocol
  env.Reset(3);
  const std::vector<double> a = {0.5, -0.25};
  const StepResult r = env.Step(a);
  const mjModel* m = env.model();
  const mjData* d = env.data();
  EXPECT_EQ(d->ctrl[mj_name2id(m, mjOBJ_ACTUATOR, "shoulder_motor")], 0.5);
  EXPECT_EQ(d->ctrl[mj_name2id(m, mjOBJ_ACTUATOR, "elbow_motor")], -0.25);
  EXPECT_EQ(d->ctrl[mj_name2id(m, mjOBJ_ACTUATOR, "wrist_motor")], 0.0);
  const int tip = mj_name2id(m, mjOBJ_SITE, "fingertip"), target = mj_name2id(m, mjOBJ_SITE, "target");
  double sq = 0;
  for (int k = 0; k < 3; ++k) sq += std::pow(d->site_xpos[3 * tip + k] - d->site_xpos[3 * target + k], 2);
  EXPECT_DOUBLE_EQ(r.reward, -std::sqrt(sq) - 0.1 * (0.25 + 0.0625));
  EXPECT_FALSE(r.done());
  const std::vector<double> obs = env.Observe(ObsMode::kPositions);
  EXPECT_EQ(obs[1], d->qpos[m->jnt_qposadr[mj_name2id(m, mjOBJ_JOINT, "elbow")]]);
  EXPECT_THROW(env.Step(std::vector<double>{0.1, 0.2, 0.3}), InvalidArgument);  // 3 values for 2 commands
  // Clipping goes to the file's limits.
  o.clip_actions = true;
  o.protocol = Protocol::kPaper;
  Env clipped(o);
  clipped.Reset(3);
  clipped.Step(std::vector<double>{5.0, -5.0});
  EXPECT_EQ(clipped.data()->ctrl[mj_name2id(m, mjOBJ_ACTUATOR, "shoulder_motor")], 1.0);
  EXPECT_EQ(clipped.data()->ctrl[mj_name2id(m, mjOBJ_ACTUATOR, "elbow_motor")], -1.0);
}

TEST(GenericTask, ATerminationRangeEndsTheEpisode) {
  const std::string walker = Write(
      "walker_env.yaml", "robot:\n  name: walker\n  model: " + Data("planar_walker.xml") +
                             "\n  observe: [left_hip, left_knee, right_hip, right_knee]\n"
                             "  observe_velocities: [left_hip]\n"
                             "  command: [{actuator: left_hip_servo, kind: position, low: -1, high: 1}]\n"
                             "  task:\n    forward_velocity: {body: torso, weight: 1}\n"
                             "    alive_bonus: 1\n"
                             "    terminate_outside: [{body: torso, low: 0.8, high: 2}]\n");
  EnvOptions o;
  o.robot_file = walker;
  Env env(o);
  EXPECT_EQ(env.obs_dim(ObsMode::kPositions), 5);  // four positions and one velocity
  env.Reset(0);
  // Unpowered legs fold: the torso falls below 0.8 m and the episode ends, terminated.
  int steps = 0;
  StepResult r;
  do {
    r = env.Step(std::vector<double>{0.0});
    ++steps;
  } while (!r.done() && steps < 1000);
  EXPECT_TRUE(r.terminated) << "after " << steps << " steps the torso is at " << env.data()->xpos[3 * 1 + 2];
  EXPECT_LT(steps, 1000);
}

}  // namespace
}  // namespace copycat::sim
