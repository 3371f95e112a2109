// Joint states merged by name and read back by stamp (control/joint_state_buffer.h).
#include "copycat/control/joint_state_buffer.h"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

namespace copycat::control {
namespace {

std::vector<double> At(const JointStateBuffer& b, double t) {
  std::vector<double> out(b.joints().size(), -99);
  if (!b.At(t, out.data())) return {};
  return out;
}

// Any order, an extra joint, partial messages from two publishers merged by name.
TEST(JointStateBuffer, MatchesByNameInAnyOrderAndMergesPartialMessages) {
  JointStateBuffer b({"shoulder", "elbow", "wrist"}, 1.0);
  std::string why;
  EXPECT_TRUE(b.Add(0.0, {"wrist", "gripper", "shoulder"}, {3, 7, 1}, &why));  // gripper: not observed
  EXPECT_FALSE(b.complete());
  EXPECT_EQ(b.Missing(), "elbow");
  EXPECT_TRUE(At(b, 0.0).empty());                // nothing complete yet
  EXPECT_TRUE(b.Add(0.0, {"elbow"}, {2}, &why));  // the other publisher, same stamp
  EXPECT_TRUE(b.complete());
  EXPECT_EQ(At(b, 0.0), (std::vector<double>{1, 2, 3}));
  EXPECT_EQ(b.samples(), 1u);  // one merged sample at that stamp
  EXPECT_TRUE(b.Add(0.01, {"elbow", "wrist", "shoulder"}, {20, 30, 10}, &why));
  EXPECT_EQ(At(b, 0.01), (std::vector<double>{10, 20, 30}));
  // A message with none of the observed joints changes nothing.
  EXPECT_TRUE(b.Add(0.02, {"gripper"}, {1}, &why));
  EXPECT_EQ(b.latest_stamp(), 0.01);
}

// A joint that stops arriving keeps its value but not its freshness: the state is as fresh as
// its stalest joint, which is named.
TEST(JointStateBuffer, TheStateIsAsFreshAsItsStalestJoint) {
  JointStateBuffer b({"shoulder", "elbow"}, 1.0);
  std::string why;
  EXPECT_EQ(b.fresh_stamp(), -INFINITY);
  ASSERT_TRUE(b.Add(1.0, {"shoulder", "elbow"}, {1, 2}, &why));
  EXPECT_EQ(b.fresh_stamp(), 1.0);
  ASSERT_TRUE(b.Add(1.1, {"shoulder"}, {3}, &why));  // elbow lost from here on
  ASSERT_TRUE(b.Add(1.2, {"shoulder"}, {4}, &why));
  EXPECT_EQ(b.latest_stamp(), 1.2);
  EXPECT_EQ(b.fresh_stamp(), 1.0);
  EXPECT_EQ(b.Stalest(), "elbow");
  EXPECT_EQ(At(b, 1.2), (std::vector<double>{4, 2}));
  ASSERT_TRUE(b.Add(1.3, {"elbow"}, {5}, &why));
  EXPECT_EQ(b.fresh_stamp(), 1.2);
  EXPECT_EQ(b.Stalest(), "shoulder");
}

// A NaN, a length mismatch and a late message are refused, named, and change nothing.
TEST(JointStateBuffer, RefusesNonFiniteValuesAndLateMessagesNamingThem) {
  JointStateBuffer b({"a", "b"}, 1.0);
  std::string why;
  ASSERT_TRUE(b.Add(1.0, {"a", "b"}, {1, 2}, &why));
  EXPECT_FALSE(b.Add(1.1, {"a", "b"}, {std::nan(""), 2}, &why));
  EXPECT_NE(why.find("joint 'a' has position nan at 1.1 s"), std::string::npos) << why;
  EXPECT_FALSE(b.Add(1.2, {"a", "b"}, {1}, &why));
  EXPECT_EQ(why, "2 names but 1 positions");
  EXPECT_FALSE(b.Add(0.5, {"a"}, {9}, &why));
  EXPECT_NE(why.find("before the latest one taken, 1 s (a late message)"), std::string::npos) << why;
  EXPECT_EQ(At(b, 2.0), (std::vector<double>{1, 2}));  // none of them got in
  EXPECT_EQ(b.samples(), 1u);
}

// The window is read by stamps: jittered arrivals and a late one never shift it; "hold" takes
// the latest state at or before each tick.
TEST(JointStateBuffer, AWindowIsTheHeldStateAtEachTickOfThePeriod) {
  JointStateBuffer b({"q"}, 10.0);
  std::string why;
  // 500 Hz states with jitter of up to +-0.4 ms; the value is the true time in ms.
  const double jitter[] = {0.0, 0.3e-3, -0.2e-3, 0.4e-3, -0.4e-3, 0.1e-3};
  for (int k = 0; k < 60; ++k) {
    const double t = k * 2e-3 + jitter[k % 6];
    ASSERT_TRUE(b.Add(t, {"q"}, {k * 2.0}, &why)) << why;
  }
  std::vector<double> w(3);
  // now = 100 ms, period 20 ms, history 3: the states at 60, 80 and 100 ms (or the one before
  // each where jitter put it just after the tick).
  ASSERT_TRUE(b.Window(0.100, 0.020, 3, w.data()));
  EXPECT_EQ(w, (std::vector<double>{60, 80, 100}));
  ASSERT_TRUE(b.Window(0.1001, 0.020, 3, w.data()));
  EXPECT_EQ(w, (std::vector<double>{60, 80, 100}));
  // The state of 102 ms is stamped 102.4 ms (jitter +0.4 ms) and the one of 100 ms 99.8 ms: at a
  // tick of 102.2 ms the hold gives the 100 ms state.
  ASSERT_TRUE(b.Window(0.1022, 0.001, 1, w.data()));
  EXPECT_EQ(w[0], 100);
  // Before the first sample there is no window.
  EXPECT_FALSE(b.Window(0.01, 0.020, 3, w.data()));
}

TEST(JointStateBuffer, KeepsOnlyItsHistoryButAlwaysTheNewestSample) {
  JointStateBuffer b({"q"}, 0.05);
  std::string why;
  for (int k = 0; k <= 100; ++k) ASSERT_TRUE(b.Add(k * 0.01, {"q"}, {double(k)}, &why));
  EXPECT_LE(b.samples(), 7u);
  EXPECT_EQ(At(b, 0.955), (std::vector<double>{95}));  // within keep_s of the newest: still there
  EXPECT_TRUE(At(b, 0.5).empty());                     // long gone
  b.Clear();
  EXPECT_FALSE(b.complete());
  EXPECT_TRUE(std::isnan(b.latest_stamp()));
}

}  // namespace
}  // namespace copycat::control
