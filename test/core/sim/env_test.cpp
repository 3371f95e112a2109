#include "copycat/sim/env.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <limits>

#include "copycat/common/check.h"
#include "test_util.h"

namespace copycat::sim::testing {
namespace {

class EveryRobot : public ::testing::TestWithParam<std::tuple<std::string, Protocol>> {};

TEST_P(EveryRobot, ResetsAndStepsWithFiniteObservations) {
  const auto& [robot, protocol] = GetParam();
  Env env(Options(robot, protocol));
  EXPECT_EQ(env.obs_dim(ObsMode::kFull), env.spec().full_obs_dim);
  EXPECT_EQ(env.obs_dim(ObsMode::kPositions), env.spec().positions_obs_dim);
  Rng rng(1);
  env.Reset(7);
  int episodes = 0;
  for (int t = 0; t < 600; ++t) {
    const StepResult r = env.Step(RandomAction(env, rng));
    ASSERT_TRUE(std::isfinite(r.reward));
    ASSERT_FALSE(r.unstable) << robot << " step " << t;
    for (ObsMode mode : {ObsMode::kFull, ObsMode::kPositions}) {
      const std::vector<double> obs = env.Observe(mode);
      ASSERT_EQ(static_cast<int>(obs.size()), env.obs_dim(mode));
      for (double x : obs) ASSERT_TRUE(std::isfinite(x));
    }
    if (r.done()) {
      ++episodes;
      env.Reset();
    }
  }
  EXPECT_EQ(env.unstable_steps(), 0u);
}

TEST_P(EveryRobot, SameSeedGivesBitIdenticalTrajectories) {
  const auto& [robot, protocol] = GetParam();
  auto run = [&, robot = robot, protocol = protocol](uint64_t seed) {
    Env env(Options(robot, protocol));
    Rng rng(seed + 1);
    std::vector<double> trace;
    env.Reset(seed);
    for (int t = 0; t < 300; ++t) {
      const StepResult r = env.Step(RandomAction(env, rng));
      const std::vector<double> obs = env.Observe(ObsMode::kFull);
      trace.insert(trace.end(), obs.begin(), obs.end());
      trace.push_back(r.reward);
      if (r.done()) env.Reset();
    }
    return trace;
  };
  const std::vector<double> a = run(11), b = run(11), c = run(12);
  EXPECT_EQ(a, b);  // bit-identical
  EXPECT_NE(a, c);
}

INSTANTIATE_TEST_SUITE_P(
    AllRobots, EveryRobot,
    ::testing::Combine(::testing::Values("hopper", "walker2d", "half_cheetah", "ant", "humanoid", "reacher"),
                       ::testing::Values(Protocol::kGym, Protocol::kPaper)),
    [](const auto& info) { return std::get<0>(info.param) + "_" + EnumToString(std::get<1>(info.param)); });

// Expects `fn` to throw E with a message containing every one of `parts`.
template <typename E, typename Fn>
void ExpectError(Fn fn, std::vector<std::string> parts) {
  try {
    fn();
    FAIL() << "expected an exception mentioning " << parts[0];
  } catch (const E& e) {
    for (const auto& p : parts) EXPECT_NE(std::string(e.what()).find(p), std::string::npos) << e.what();
  }
}

TEST(EnvErrors, WrongActionSizeNamesTheSizes) {
  Env env(Options("hopper"));
  env.Reset(0);
  ExpectError<InvalidArgument>([&] { env.Step({0.1, 0.2}); }, {"hopper", "2 elements", "expected 3"});
  // The failed call left the episode usable.
  EXPECT_FALSE(env.Step({0.0, 0.0, 0.0}).done());
}

TEST(EnvErrors, NonFiniteActionNamesTheElement) {
  Env env(Options("walker2d"));
  env.Reset(0);
  std::vector<double> a(6, 0.0);
  a[4] = std::numeric_limits<double>::quiet_NaN();
  ExpectError<InvalidArgument>([&] { env.Step(a); }, {"walker2d", "action[4]", "nan", "finite"});
  a[4] = std::numeric_limits<double>::infinity();
  ExpectError<InvalidArgument>([&] { env.Step(a); }, {"action[4]", "inf"});
  EXPECT_EQ(env.episode_step(), 0);  // nothing was applied
}

TEST(EnvErrors, StepAfterTheEpisodeEndedAsksForReset) {
  EnvOptions o = Options("reacher");
  o.max_episode_steps = 2;
  Env env(o);
  ExpectError<FailedPrecondition>([&] { env.Step({0, 0}); }, {"Reset"});
  env.Reset(0);
  env.Step({0, 0});
  EXPECT_TRUE(env.Step({0, 0}).truncated);
  ExpectError<FailedPrecondition>([&] { env.Step({0, 0}); }, {"reacher", "Reset"});
}

TEST(EnvErrors, UnknownRobotListsTheKnownOnes) {
  ExpectError<InvalidArgument>([] { Env env(Options("hoppr")); }, {"hoppr", "hopper", "humanoid"});
}

TEST(EnvErrors, MissingModelFileIsNamed) {
  EnvOptions o = Options("hopper");
  o.model_path = "/nonexistent/hopper.xml";
  ExpectError<InvalidArgument>([&] { Env env(o); }, {"/nonexistent/hopper.xml", "does not exist"});
}

TEST(EnvErrors, MalformedModelFileCarriesMujocosMessage) {
  const std::string path = ::testing::TempDir() + "/malformed_model.xml";
  std::ofstream(path) << "<mujoco><worldbody><body pos=\"0 0 oops\"></body></worldbody>";
  EnvOptions o = Options("hopper");
  o.model_path = path;
  ExpectError<InvalidArgument>([&] { Env env(o); }, {path, "could not be loaded"});
  std::remove(path.c_str());
}

TEST(EnvErrors, ModelOfAnotherRobotIsRejected) {
  EnvOptions o = Options("hopper");
  o.model_path = ResolveModelPath(Options("walker2d"));
  ExpectError<InvalidArgument>([&] { Env env(o); }, {"hopper", "nq=9", "expected nq=6"});
}

TEST(EnvErrors, NegativeFrameSkipIsRejected) {
  EnvOptions o = Options("hopper");
  o.frame_skip = -1;
  ExpectError<InvalidArgument>([&] { Env env(o); }, {"frame_skip", "-1"});
}

TEST(Env, FrameSkipCanBeSetOnItsOwn) {
  EnvOptions o = Options("hopper", Protocol::kPaper);
  o.frame_skip = 3;
  Env env(o);
  EXPECT_EQ(env.timing().frame_skip, 3);
  EXPECT_DOUBLE_EQ(env.timing().dt_s, 0.006);
  EXPECT_DOUBLE_EQ(env.timing().reward_scale, 0.25);  // still the paper's scaling
  env.Reset(0);
  env.Step({0, 0, 0});
  EXPECT_NEAR(env.data()->time, 0.006, 1e-12);
}

TEST(Env, PaperProtocolScalesTheGymRewardByTheGymSkip) {
  // Same physics (frame skip forced to 1 in both) so only the scale differs.
  EnvOptions gym = Options("walker2d", Protocol::kGym), paper = Options("walker2d", Protocol::kPaper);
  gym.frame_skip = 1;
  Env a(gym), b(paper);
  a.Reset(4);
  b.Reset(4);
  for (int t = 0; t < 20; ++t) {
    const std::vector<double> act(6, 0.3);
    EXPECT_DOUBLE_EQ(b.Step(act).reward, a.Step(act).reward / 4.0);
  }
}

}  // namespace
}  // namespace copycat::sim::testing
