// The grid on a robot file's recording (experiment/recording_grid.h) and the closed-loop
// tracking it scores with (eval/tracking.h), on demonstrations made here in the sim by a PD
// law to a posture: a trained policy tracks them far better than a zero command, the open-loop
// replay of a sim's own demonstration is exact, cells resume, and the report ranks.
#include "copycat/experiment/recording_grid.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>

#include "copycat/common/check.h"
#include "copycat/eval/tracking.h"
#include "copycat/il/policy.h"
#include "copycat/il/trainer.h"
#include "copycat/sim/env.h"
#include "copycat/sim/mujoco_handle.h"

namespace copycat::experiment {
namespace {

const std::string kRobot = std::string(COPYCAT_SOURCE_DIR) + "/test/data/robots/three_link_arm_short.yaml";

// Episodes of the short arm driven to the posture (shoulder 0.8, elbow -0.6) by a PD law, as
// the scripted expert would with test/data/robots/three_link_arm_posture.yaml.
data::DemoSet PostureDemos(int episodes, int steps) {
  sim::EnvOptions o;
  o.robot_file = kRobot;
  sim::Env env(o);
  data::DemoSet set;
  set.env = env.options();
  set.rewards_known = false;
  const mjModel& m = *env.model();
  const int qs = m.jnt_qposadr[mj_name2id(&m, mjOBJ_JOINT, "shoulder")];
  const int qe = m.jnt_qposadr[mj_name2id(&m, mjOBJ_JOINT, "elbow")];
  const int vs = m.jnt_dofadr[mj_name2id(&m, mjOBJ_JOINT, "shoulder")];
  const int ve = m.jnt_dofadr[mj_name2id(&m, mjOBJ_JOINT, "elbow")];
  for (int e = 0; e < episodes; ++e) {
    env.Reset(static_cast<uint64_t>(e));
    data::Episode ep;
    ep.positions.resize(env.obs_dim(sim::ObsMode::kPositions), steps);
    ep.full.resize(env.obs_dim(sim::ObsMode::kFull), steps);
    ep.actions.resize(2, steps);
    ep.rewards.setZero(steps);
    for (int t = 0; t < steps; ++t) {
      env.Observe(sim::ObsMode::kPositions, ep.positions.col(t).data());
      env.Observe(sim::ObsMode::kFull, ep.full.col(t).data());
      const mjData& d = *env.data();
      const double u[2] = {std::clamp(1.5 * (0.8 - d.qpos[qs]) - 0.1 * d.qvel[vs], -1.0, 1.0),
                           std::clamp(1.5 * (-0.6 - d.qpos[qe]) - 0.1 * d.qvel[ve], -1.0, 1.0)};
      ep.actions.col(t) << u[0], u[1];
      env.Step(u, 2);
    }
    set.episodes.push_back(ep);
  }
  return set;
}

TEST(Tracking, APolicyTracksItsDemonstrationsAndTheReplayOfASimsOwnIsExact) {
  const data::DemoSet demos = PostureDemos(6, 200);
  il::TrainOptions t = il::ResolveTrainOptions("bc_oh", "", demos.env.robot, 2000);
  t.test_fraction = 0;
  const std::string out = ::testing::TempDir() + "/tracking_" + std::to_string(::getpid()) + ".ckpt";
  il::Train(demos, t, out);
  auto policy = il::Policy::Load(out);
  EXPECT_EQ(policy->info().joints, (std::vector<std::string>{"shoulder", "elbow", "wrist"}));
  EXPECT_EQ(policy->info().commands, (std::vector<std::string>{"shoulder_motor", "elbow_motor"}));
  const eval::TrackingResult r = eval::EvaluateTracking(demos, {0, 1, 2, 3, 4, 5}, *policy, /*record=*/true);
  ASSERT_EQ(r.episodes.size(), 6u);
  EXPECT_LT(r.replay_rmse, 1e-12);  // the sim from the same state with the same commands
  EXPECT_GT(r.zero_rmse, 0.3);      // the arm stays at its reset, the posture is ~0.7 away
  EXPECT_LT(r.policy_rmse, 0.5 * r.zero_rmse) << r.policy_rmse << " vs " << r.zero_rmse;
  EXPECT_EQ(r.episodes[0].observations.cols(), r.episodes[0].ticks);
  EXPECT_EQ(r.max_ticks, 300);  // the short arm's episode_steps
  // A policy of another robot is refused by name.
  data::DemoSet hopper;
  EXPECT_THROW(eval::EvaluateTracking(hopper, {0}, *policy), InvalidArgument);
  for (const auto& p : il::NumberedCheckpoints(out)) std::remove(p.c_str());
  std::remove(out.c_str());
}

TEST(RecordingGrid, RanksMethodsByClosedLoopRmseAndResumes) {
  const data::DemoSet demos = PostureDemos(6, 150);
  RecordingGridOptions o;
  o.robot_file = kRobot;
  o.demos = "posture_demos (in memory)";
  o.methods = {"bc_so", "bc_oh"};
  o.seeds = {0, 1};
  o.iterations = 600;
  const std::string out = ::testing::TempDir() + "/recording_grid_" + std::to_string(::getpid());
  std::filesystem::remove_all(out);
  int trained = 0;
  const auto cells = RunRecordingGrid(o, demos, out, [&](const std::string&) { ++trained; });
  ASSERT_EQ(cells.size(), 4u);
  EXPECT_EQ(trained, 4);
  for (const TrackingCell& c : cells) {
    EXPECT_EQ(c.held_out, 1) << c.method;  // 20% of 6 trajectories
    EXPECT_LT(c.replay_rmse, 1e-12);
    EXPECT_TRUE(std::isfinite(c.policy_rmse) && std::isfinite(c.test_bc));
    EXPECT_TRUE(
        std::filesystem::exists(out + "/" + c.method + "/seed" + std::to_string(c.seed) + "/result.yaml"));
  }
  // A rerun reads the finished cells back: nothing trains, the numbers are the same.
  trained = 0;
  const auto again = RunRecordingGrid(o, demos, out, [&](const std::string&) { ++trained; });
  EXPECT_EQ(trained, 0);
  ASSERT_EQ(again.size(), cells.size());
  for (size_t i = 0; i < cells.size(); ++i) EXPECT_EQ(again[i].policy_rmse, cells[i].policy_rmse);
  const std::string md = RecordingGridMarkdown(o, cells);
  EXPECT_NE(md.find("| rank | method"), std::string::npos) << md;
  EXPECT_NE(md.find("minus bc_oh"), std::string::npos) << md;
  // Demonstrations of one of the six robots are not a recording.
  data::DemoSet hopper;
  EXPECT_THROW(RunRecordingGrid(o, hopper, out, nullptr), InvalidArgument);
  std::filesystem::remove_all(out);
}

}  // namespace
}  // namespace copycat::experiment
