// The lock-step matching of arriving actions (control/action_matcher.h).
#include "copycat/control/action_matcher.h"

#include <gtest/gtest.h>

#include <cmath>

namespace copycat::control {
namespace {

TEST(ActionMatcher, TakesTheAwaitedStepOnlyAndNamesWhatItRefuses) {
  ActionMatcher m(2, /*realtime=*/false);
  std::string why;
  m.Await(0, 0);
  EXPECT_EQ(m.Numbered(0, 0, {0.1, 0.2}, "arm", &why), ActionVerdict::kTaken);
  EXPECT_TRUE(m.has_action());
  EXPECT_EQ(m.action(), (std::vector<double>{0.1, 0.2}));
  EXPECT_EQ(m.Numbered(0, 0, {0.3, 0.4}, "arm", &why), ActionVerdict::kDuplicate);  // one per step
  EXPECT_EQ(m.action(), (std::vector<double>{0.1, 0.2}));
  m.Clear();
  m.Await(0, 1);
  EXPECT_FALSE(m.has_action());
  EXPECT_EQ(m.Numbered(0, 0, {0.1, 0.2}, "arm", &why), ActionVerdict::kDuplicate);  // the step just taken
  EXPECT_EQ(m.Numbered(0, 5, {0.1, 0.2}, "arm", &why), ActionVerdict::kRefused);
  EXPECT_EQ(why, "action answers episode 0 step 5; the current one is episode 0 step 1");
  EXPECT_EQ(m.Numbered(0, 1, {0.1}, "arm", &why), ActionVerdict::kRefused);
  EXPECT_EQ(why, "action for episode 0 step 1 has 1 values; arm expects 2");
  EXPECT_EQ(m.Numbered(0, 1, {0.1, NAN}, "arm", &why), ActionVerdict::kRefused);
  EXPECT_EQ(why, "action for episode 0 step 1 has a non-finite value at [1]");
  EXPECT_FALSE(m.has_action());  // nothing refused is ever held
  // A standard command answers the awaited step, once in lock-step.
  EXPECT_EQ(m.Unnumbered({0.5, 0.6}, &why), ActionVerdict::kTaken);
  EXPECT_EQ(m.Unnumbered({0.7, 0.8}, &why), ActionVerdict::kDuplicate);
  EXPECT_EQ(m.action(), (std::vector<double>{0.5, 0.6}));
  // A new episode forgets what was held for the old one.
  m.Await(1, 0);
  EXPECT_FALSE(m.has_action());
}

TEST(ActionMatcher, InRealTimeTheNewestCommandHolds) {
  ActionMatcher m(1, /*realtime=*/true);
  std::string why;
  m.Await(0, 0);
  EXPECT_EQ(m.Unnumbered({0.1}, &why), ActionVerdict::kTaken);
  EXPECT_EQ(m.Unnumbered({0.2}, &why), ActionVerdict::kTaken);
  EXPECT_EQ(m.action(), (std::vector<double>{0.2}));
}

}  // namespace
}  // namespace copycat::control
