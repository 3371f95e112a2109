#include "copycat/data/align.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "copycat/common/check.h"

namespace copycat::data {
namespace {

// A one-value stream whose value is 100 x its stamp, received `delay` after it.
StampedStream Ramp(const std::string& topic, const std::vector<double>& stamps, double delay = 0) {
  StampedStream s(topic, 1);
  for (double t : stamps) {
    const double v = 100 * t;
    s.Add(t, t + delay, &v);
  }
  return s;
}

AlignOptions Options(AlignMode mode = AlignMode::kHold) {
  AlignOptions o;
  o.period_s = 0.01;
  o.max_gap_s = 0.05;
  o.max_jitter_s = 0.01;
  o.min_ticks = 2;
  o.mode = mode;
  return o;
}

std::vector<double> Grid(double from, double to, double step) {
  std::vector<double> v;
  for (int k = 0; from + k * step <= to + 1e-12; ++k) v.push_back(from + k * step);
  return v;
}

TEST(Align, HoldTakesTheLatestSampleAtOrBeforeEachTick) {
  const StampedStream state = Ramp("js", {0, 0.004, 0.011, 0.019, 0.031});
  const StampedStream command = Ramp("cmd", {0, 0.01, 0.02, 0.03});
  AlignReport r;
  const auto eps = Align(state, command, {}, Options(), &r);
  ASSERT_EQ(eps.size(), 1u);
  // Ticks a quarter period in: .0025, .0125, .0225 (the command ends at .03).
  ASSERT_EQ(eps[0].state.cols(), 3);
  EXPECT_DOUBLE_EQ(eps[0].state(0, 0), 0);
  EXPECT_DOUBLE_EQ(eps[0].state(0, 1), 1.1);  // .011
  EXPECT_DOUBLE_EQ(eps[0].state(0, 2), 1.9);  // .019
  for (int k = 0; k < 3; ++k) EXPECT_DOUBLE_EQ(eps[0].command(0, k), k) << k;
  ASSERT_EQ(r.episodes.size(), 1u);
  EXPECT_EQ(r.episodes[0].ticks, 3);
  EXPECT_NEAR(r.episodes[0].start_s, 0.0025, 1e-12);
  EXPECT_EQ(r.episodes[0].state_holds, 0);
  EXPECT_EQ(r.episodes[0].command_holds, 0);
  EXPECT_NEAR(r.episodes[0].duration_s, 0.02, 1e-12);
  // The samples used: the states 0 .. .019 (gaps up to .008) and the commands (.01 apart).
  EXPECT_NEAR(r.episodes[0].largest_gap_s, 0.01, 1e-12);
  EXPECT_EQ(r.episodes[0].largest_gap_topic, "cmd");
}

TEST(Align, LinearInterpolatesBetweenTheSamplesAroundEachTick) {
  const StampedStream state = Ramp("js", {0, 0.004, 0.011, 0.019, 0.031});
  const StampedStream command = Ramp("cmd", {0, 0.01, 0.02, 0.03});
  const auto eps = Align(state, command, {}, Options(AlignMode::kLinear), nullptr);
  ASSERT_EQ(eps.size(), 1u);
  // The state is a straight line in time: interpolation gives it back at every tick.
  for (int k = 0; k < 3; ++k) EXPECT_NEAR(eps[0].state(0, k), 0.25 + k, 1e-9) << k;
}

TEST(Align, AGapLongerThanTheLimitStartsANewEpisode) {
  std::vector<double> s = Grid(0, 0.1, 0.002), more = Grid(0.2, 0.3, 0.002);
  s.insert(s.end(), more.begin(), more.end());
  // Commands at .0001 + .01 k: no tick falls on a state stamp, so no rounding decides a hold.
  AlignReport r;
  const auto eps = Align(Ramp("js", s), Ramp("cmd", Grid(0.0001, 0.2901, 0.01)), {}, Options(), &r);
  ASSERT_EQ(eps.size(), 2u);
  EXPECT_EQ(r.gaps, 1);
  ASSERT_EQ(r.gap_records.size(), 1u);
  EXPECT_EQ(r.gap_records[0].topic, "js");
  EXPECT_NEAR(r.gap_records[0].from_s, 0.1, 1e-12);
  EXPECT_NEAR(r.gap_records[0].to_s, 0.2, 1e-12);
  EXPECT_NEAR(r.episodes[0].start_s, 0.0026, 1e-12);
  EXPECT_EQ(r.episodes[0].ticks, 10);  // .0026 .. .0926 (the state ends at .1)
  EXPECT_NEAR(r.episodes[1].start_s, 0.2025, 1e-12);
  EXPECT_EQ(r.episodes[1].ticks, 9);               // .2025 .. .2825 (the command ends at .2901)
  EXPECT_NEAR(eps[1].command(0, 0), 20.01, 1e-9);  // the latest command at or before .2025
  // A shorter gap is held over, and counted as holds.
  std::vector<double> lossy = Grid(0, 0.1, 0.002);
  lossy.erase(std::remove_if(lossy.begin(), lossy.end(), [](double t) { return t > 0.031 && t < 0.059; }),
              lossy.end());
  const auto held = Align(Ramp("js", lossy), Ramp("cmd", Grid(0.0001, 0.1001, 0.01)), {}, Options(), &r);
  ASSERT_EQ(held.size(), 1u);
  EXPECT_EQ(r.gaps, 0);
  EXPECT_EQ(r.episodes[0].ticks, 10);
  EXPECT_EQ(r.episodes[0].state_holds, 2);  // ticks .0426 and .0526 see no new state
  EXPECT_NEAR(held[0].state(0, 3), 3.0, 1e-9);
  EXPECT_NEAR(held[0].state(0, 4), 3.0, 1e-9);
  EXPECT_NEAR(held[0].state(0, 5), 3.0, 1e-9);
  EXPECT_NEAR(held[0].state(0, 6), 6.2, 1e-9);
  EXPECT_NEAR(r.episodes[0].largest_gap_s, 0.03, 1e-9);
}

// Ramp() with the sample at `bad_at` unusable, for `why`.
StampedStream RampWithBad(const std::string& topic, const std::vector<double>& stamps, double bad_at,
                          const std::string& why) {
  StampedStream s(topic, 1);
  for (double t : stamps) {
    const double v = 100 * t;
    if (std::abs(t - bad_at) < 1e-9) {
      s.AddBad(t, t, why);
    } else {
      s.Add(t, t, &v);
    }
  }
  return s;
}

TEST(Align, ABadSampleCutsTheEpisodeAndIsReportedByTopicTimeAndReason) {
  const StampedStream state = RampWithBad("js", Grid(0, 0.2, 0.002), 0.1, "joint 'elbow' position is nan");
  AlignReport r;
  const auto eps = Align(state, Ramp("cmd", Grid(0.0001, 0.1901, 0.01)), {}, Options(), &r);
  ASSERT_EQ(eps.size(), 2u);
  ASSERT_EQ(r.drops.size(), 1u);
  EXPECT_EQ(r.drops[0].topic, "js");
  EXPECT_NEAR(r.drops[0].time_s, 0.1, 1e-12);
  EXPECT_EQ(r.drops[0].why, "joint 'elbow' position is nan");
  EXPECT_EQ(r.episodes[0].ticks, 10);                 // .0026 .. .0926 (the run ends at .098)
  EXPECT_NEAR(r.episodes[1].start_s, 0.1045, 1e-12);  // the run starts at .102
  EXPECT_EQ(r.episodes[1].ticks, 9);                  // .1045 .. .1845 (the command ends at .1901)
  for (const auto& e : eps) EXPECT_TRUE(e.state.allFinite());
  // A bad command sample cuts the same way.
  const StampedStream command =
      RampWithBad("cmd", Grid(0.0001, 0.1901, 0.01), 0.1001, "command has 2 values; expected 1");
  EXPECT_EQ(Align(Ramp("js", Grid(0, 0.2, 0.002)), command, {}, Options(), &r).size(), 2u);
  EXPECT_EQ(r.drops.at(0).topic, "cmd");
}

TEST(Align, JitterIsReorderedAndARewindRestarts) {
  // Two samples arrive swapped (back by 2 ms): sorted into place, same result as in order.
  std::vector<double> s = Grid(0, 0.1, 0.002);
  std::swap(s[10], s[11]);
  StampedStream swapped("js", 1);
  for (size_t i = 0; i < s.size(); ++i) {
    const double v = 100 * s[i];
    swapped.Add(s[i], 0.002 * static_cast<double>(i), &v);  // received in this order
  }
  AlignReport r;
  const StampedStream command_100hz = Ramp("cmd", Grid(0.0001, 0.0901, 0.01));
  const auto a = Align(swapped, command_100hz, {}, Options(), &r);
  const auto b = Align(Ramp("js", Grid(0, 0.1, 0.002)), command_100hz, {}, Options(), nullptr);
  EXPECT_EQ(r.reordered, 1);
  EXPECT_EQ(r.restarts, 0);
  ASSERT_EQ(a.size(), 1u);
  EXPECT_EQ(a[0].state, b[0].state);
  // The clock rewinds by 1 s (a sim reset) while the bag's time goes on: two epochs.
  StampedStream state("js", 1), command("cmd", 1);
  for (int i = 0; i <= 50; ++i) {
    const double t = 1.0 + 0.002 * i, v = 100 * t;
    state.Add(t, 10 + 0.002 * i, &v);
  }
  for (int i = 0; i <= 50; ++i) {
    const double t = 0.002 * i, v = 100 * t;
    state.Add(t, 10.2 + 0.002 * i, &v);
  }
  for (int i = 0; i <= 10; ++i) {
    const double t = 1.0 + 0.01 * i, v = 100 * t;
    command.Add(t, 10 + 0.01 * i, &v);
  }
  for (int i = 0; i <= 10; ++i) {
    const double t = 0.01 * i, v = 100 * t;
    command.Add(t, 10.2 + 0.01 * i, &v);
  }
  const auto eps = Align(state, command, {}, Options(), &r);
  EXPECT_EQ(r.restarts, 1);
  ASSERT_EQ(eps.size(), 2u);
  EXPECT_NEAR(r.episodes[0].start_s, 1.0025, 1e-12);
  EXPECT_NEAR(r.episodes[1].start_s, 0.0025, 1e-12);
  EXPECT_EQ(r.episodes[0].ticks, 10);
  EXPECT_EQ(r.episodes[1].ticks, 10);
}

TEST(Align, AMarkerStartsANewEpisodeAndShortOnesAreDroppedAndCounted) {
  AlignReport r;
  const auto eps =
      Align(Ramp("js", Grid(0, 0.2, 0.002)), Ramp("cmd", Grid(0, 0.2, 0.01)), {0.105, 0.195}, Options(), &r);
  EXPECT_EQ(r.markers, 2);
  // The state's runs [0, .104], [.106, .194], [.196, .2]; the command's [0, .1], [.11, .19], [.2].
  ASSERT_EQ(eps.size(), 2u);
  EXPECT_EQ(r.episodes[0].ticks, 10);                 // .0025 .. .0925
  EXPECT_NEAR(r.episodes[1].start_s, 0.1125, 1e-12);  // the command run starts at .11
  EXPECT_EQ(r.episodes[1].ticks, 8);                  // .1125 .. .1825
  EXPECT_EQ(r.short_episodes, 1);                     // the overlap at .2 alone holds no tick
  EXPECT_EQ(r.short_ticks, 0);
}

TEST(Align, TheReportGivesTheDelays) {
  // States received 3 ms after their stamp; each command 1 ms after the latest state.
  const StampedStream state = Ramp("js", Grid(0, 0.1, 0.002), 0.003);
  const StampedStream command = Ramp("cmd", Grid(0.005, 0.095, 0.01));
  AlignReport r;
  Align(state, command, {}, Options(), &r);
  EXPECT_NEAR(r.state_delay_s, 0.003, 1e-9);
  EXPECT_NEAR(r.command_after_state_s, 0.001, 1e-9);
  const std::string y = r.Yaml(Options());
  EXPECT_NE(y.find("state_delay_s"), std::string::npos);
  EXPECT_NE(y.find("episodes"), std::string::npos);
}

TEST(Align, BadOptionsAreRefusedByName) {
  const StampedStream s = Ramp("js", {0, 0.01});
  AlignOptions o = Options();
  o.max_gap_s = 0.001;
  EXPECT_THROW(Align(s, s, {}, o, nullptr), InvalidArgument);
  o = Options();
  o.period_s = 0;
  EXPECT_THROW(Align(s, s, {}, o, nullptr), InvalidArgument);
  o = Options();
  o.min_ticks = 0;
  EXPECT_THROW(Align(s, s, {}, o, nullptr), InvalidArgument);
}

TEST(Align, NothingUsableGivesNoEpisodeAndSaysWhyInTheReport) {
  StampedStream state("js", 1);
  for (double t : Grid(0, 0.1, 0.002)) state.AddBad(t, t, "joint 'elbow' missing");
  AlignReport r;
  EXPECT_TRUE(Align(state, Ramp("cmd", Grid(0, 0.1, 0.01)), {}, Options(), &r).empty());
  EXPECT_EQ(r.drops.size(), 51u);
}

}  // namespace
}  // namespace copycat::data
