#include "copycat/sim/vec_env.h"

#include <gtest/gtest.h>

#include "copycat/common/check.h"
#include "test_util.h"

namespace copycat::sim::testing {
namespace {

// Steps a VecEnv with seeded random actions and returns everything it observed.
std::vector<double> VecTrace(const std::string& robot, int copies, int threads, int steps) {
  VecEnv vec(Options(robot), copies, threads);
  vec.Reset(99);
  Rng rng(5);
  std::vector<double> trace, actions(copies * vec.action_dim());
  for (int t = 0; t < steps; ++t) {
    for (double& a : actions) a = rng.Uniform(-1, 1);
    vec.Step(actions.data(), static_cast<int>(actions.size()));
    const auto& obs = vec.obs(ObsMode::kFull);
    trace.insert(trace.end(), obs.begin(), obs.end());
    for (const auto& r : vec.results()) trace.push_back(r.reward + (r.done() ? 1000 : 0));
  }
  return trace;
}

TEST(VecEnv, ResultsDoNotDependOnTheThreadCount) {
  for (const std::string robot : {"hopper", "ant"}) {
    const auto one = VecTrace(robot, 5, 1, 300);
    EXPECT_EQ(one, VecTrace(robot, 5, 2, 300)) << robot;
    EXPECT_EQ(one, VecTrace(robot, 5, 3, 300)) << robot;
  }
}

TEST(VecEnv, EachCopyEqualsASerialEnvWithItsOwnSeed) {
  const int copies = 3;
  VecEnv vec(Options("hopper"), copies, 2);
  vec.Reset(7);
  std::vector<Env> serial;
  for (int i = 0; i < copies; ++i) {
    serial.emplace_back(Options("hopper"));
    serial.back().Reset(MixSeed(7, i));
  }
  Rng rng(1);
  std::vector<double> actions(copies * 3);
  int resets = 0;
  for (int t = 0; t < 1500; ++t) {
    for (double& a : actions) a = rng.Uniform(-1, 1);
    vec.Step(actions.data(), static_cast<int>(actions.size()));
    for (int i = 0; i < copies; ++i) {
      const StepResult r = serial[i].Step(&actions[3 * i], 3);
      ASSERT_EQ(r.reward, vec.results()[i].reward);
      ASSERT_EQ(r.done(), vec.results()[i].done());
      if (r.done()) {
        // final_obs holds the terminal observation, obs the first one of the next episode.
        const std::vector<double> last = serial[i].Observe(ObsMode::kPositions);
        ASSERT_TRUE(std::equal(last.begin(), last.end(), vec.final_obs(ObsMode::kPositions).begin() + 5 * i));
        serial[i].Reset();
        ++resets;
      }
      const std::vector<double> now = serial[i].Observe(ObsMode::kPositions);
      ASSERT_TRUE(std::equal(now.begin(), now.end(), vec.obs(ObsMode::kPositions).begin() + 5 * i));
    }
  }
  EXPECT_GT(resets, 0);  // auto-reset was exercised
}

TEST(VecEnv, WrongActionSizeAndBadActionsNameTheCopy) {
  VecEnv vec(Options("hopper"), 2, 2);
  vec.Reset(0);
  std::vector<double> actions(5, 0.0);
  EXPECT_THROW(vec.Step(actions.data(), 5), InvalidArgument);
  actions.assign(6, 0.0);
  actions[4] = std::nan("");
  try {
    vec.Step(actions.data(), 6);
    FAIL();
  } catch (const InvalidArgument& e) {
    EXPECT_NE(std::string(e.what()).find("copy 1"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace copycat::sim::testing
