// The command guard (control/command_guard.h): each safety feature on its own, with the time
// passed in.
#include "copycat/control/command_guard.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "copycat/common/check.h"

namespace copycat::control {
namespace {

GuardOptions Two(OnStale on_stale = OnStale::kStop, double max_delta = 0) {
  GuardOptions o;
  o.low = {-1, 0};
  o.high = {1, 2};
  o.max_delta = max_delta;
  o.stale_after_s = 0.1;
  o.on_stale = on_stale;
  return o;
}

TEST(CommandGuard, ClampsToTheLimitsAndCountsIt) {
  CommandGuard g(Two());
  g.StateReceived(0.0);
  const double in[] = {3.0, -1.0};
  const GuardDecision d = g.Tick(0.01, in);
  ASSERT_TRUE(d.send);
  EXPECT_EQ(d.command, (std::vector<double>{1.0, 0.0}));
  EXPECT_EQ(g.health().clamped, 1u);
  const double ok[] = {0.5, 1.0};
  EXPECT_EQ(g.Tick(0.02, ok).command, (std::vector<double>{0.5, 1.0}));
  EXPECT_EQ(g.health().clamped, 1u);
}

TEST(CommandGuard, MovesAtMostMaxDeltaPerTick) {
  CommandGuard g(Two(OnStale::kStop, 0.25));
  g.StateReceived(0.0);
  const double start[] = {0.0, 1.0};
  g.Tick(0.01, start);
  const double jump[] = {1.0, 0.0};
  EXPECT_EQ(g.Tick(0.02, jump).command, (std::vector<double>{0.25, 0.75}));
  EXPECT_EQ(g.Tick(0.03, jump).command, (std::vector<double>{0.5, 0.5}));
  EXPECT_EQ(g.health().rate_limited, 2u);
}

TEST(CommandGuard, NeverSendsANonFiniteCommand) {
  CommandGuard g(Two());
  g.StateReceived(0.0);
  for (double bad : {std::nan(""), std::numeric_limits<double>::infinity()}) {
    const double in[] = {0.1, bad};
    EXPECT_FALSE(g.Tick(0.01, in).send);
  }
  EXPECT_EQ(g.health().refused_nonfinite, 2u);
  EXPECT_NE(g.health().last_event.find("element 1 is inf"), std::string::npos) << g.health().last_event;
}

// With no fresh state for stale_after_s: stop (the default), hold the last command, or zero
// (clamped into the limits: 0 for the first, 0 is inside [0, 2] for the second), each saying so.
TEST(CommandGuard, TheWatchdogStopsHoldsOrZeroesOnStaleState) {
  const double in[] = {0.5, 1.5};
  for (OnStale mode : {OnStale::kStop, OnStale::kHold, OnStale::kZero}) {
    CommandGuard g(Two(mode));
    EXPECT_FALSE(g.Tick(0.0, in).send) << "no state yet: " << EnumToString(mode);
    g.StateReceived(1.0);
    ASSERT_TRUE(g.Tick(1.05, in).send);
    EXPECT_FALSE(g.health().stale);
    const GuardDecision late = g.Tick(1.2, in);  // 0.2 s since the state
    EXPECT_TRUE(g.health().stale);
    EXPECT_EQ(g.health().watchdog_trips, 1u);
    EXPECT_NE(g.health().last_event.find("no fresh state for 0.2"), std::string::npos)
        << g.health().last_event;
    if (mode == OnStale::kStop) EXPECT_FALSE(late.send);
    if (mode == OnStale::kHold) EXPECT_EQ(late.command, (std::vector<double>{0.5, 1.5}));
    if (mode == OnStale::kZero) EXPECT_EQ(late.command, (std::vector<double>{0.0, 0.0}));
    g.StateReceived(1.25);  // fresh again: the proposal goes through
    EXPECT_EQ(g.Tick(1.26, in).command, (std::vector<double>{0.5, 1.5}));
    EXPECT_EQ(g.health().watchdog_trips, 1u);
  }
}

TEST(CommandGuard, TheEstopStopsCommandingUntilReleased) {
  CommandGuard g(Two(OnStale::kHold));
  g.StateReceived(0.0);
  const double in[] = {0.5, 1.0};
  EXPECT_TRUE(g.Tick(0.01, in).send);
  g.SetEstop(true);
  g.StateReceived(0.02);
  EXPECT_FALSE(g.Tick(0.03, in).send);
  EXPECT_TRUE(g.health().estop);
  EXPECT_NE(g.health().last_event.find("e-stop engaged"), std::string::npos);
  g.SetEstop(false);
  EXPECT_TRUE(g.Tick(0.04, in).send);
}

TEST(CommandGuard, BadOptionsAreRefused) {
  GuardOptions o = Two();
  o.high = {1};
  EXPECT_THROW(CommandGuard{o}, InvalidArgument);
  o = Two();
  o.stale_after_s = 0;
  EXPECT_THROW(CommandGuard{o}, InvalidArgument);
}

}  // namespace
}  // namespace copycat::control
