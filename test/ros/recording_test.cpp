// The import of a plain recording (copycat_ros/recording.h) on a bag written here the way
// `rosbag record` writes one: joint_states at 500 Hz with jittered stamps, in shuffled order
// with an extra joint, and a second publisher's messages naming none of the observed joints;
// Float64MultiArray commands at 100 Hz without stamps; two pauses, one lost burst, one jittered
// pair and one stale stamp, a NaN position and a command of the wrong length. Every tick of
// every episode is checked against a computation written here from the bag's own samples.
#include "copycat_ros/recording.h"

#include <gtest/gtest.h>
#include <rosbag/bag.h>
#include <sensor_msgs/JointState.h>
#include <std_msgs/Float64MultiArray.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <functional>
#include <string>
#include <vector>

#include "copycat/common/check.h"
#include "copycat_ros/demo_bag.h"
#include "copycat_ros/standard_io.h"

namespace copycat_ros {
namespace {

const std::string kRobot = std::string(COPYCAT_SOURCE_DIR) + "/test/data/robots/three_link_arm.yaml";
constexpr double kT0 = 100.0;

// Observed joint j's position at time s (the robot file's order: shoulder, elbow, wrist,
// target_x, target_y), and command element i at command k.
double Position(int j, double s) { return std::sin(3 * s + j); }
double Command(int i, int k) { return 0.1 * i + 0.001 * k; }
// Stamp jitter of state message i: -0.2 .. +0.2 ms.
double Jitter(int i) { return 0.0001 * static_cast<double>((i * 7919) % 5 - 2); }

struct StateSample {
  int i;  // the message's index: stamp kT0 + 0.002 i + jitter
  double stamp;
  bool nan = false, stale = false;
};

struct Recording {
  std::vector<StateSample> states;
  std::vector<double> command_times;
  std::vector<int> command_k;
  std::string path;
};

double StateStamp(int i) { return kT0 + 0.002 * i + Jitter(i); }
double CommandTime(int k) { return kT0 + 0.0003 + 0.01 * k; }

// State messages i, stamped StateStamp(i) and received 1 ms later, and commands k, received
// at CommandTime(k), in three attempts: [0, 1), [1.5, 2.5) and [3.2, 4) s after kT0.
Recording Write() {
  Recording r;
  r.path = ::testing::TempDir() + "/raw_recording_" + std::to_string(::getpid()) + ".bag";
  rosbag::Bag bag;
  bag.open(r.path, rosbag::bagmode::Write);
  for (int i = 0; i < 2000; ++i) {
    if (!(i < 500 || (i >= 750 && i < 1250) || i >= 1600)) continue;
    if (i >= 901 && i <= 914) continue;  // a lost burst of 30 ms (1.802 .. 1.828)
    StateSample s{i, StateStamp(i)};
    // Messages 100 and 101 arrive swapped (jitter: 2 ms back).
    const double receive = StateStamp(i == 100 ? 101 : i == 101 ? 100 : i) + 0.001;
    s.nan = i == 1000;  // 2.0: elbow is NaN
    if (i == 1100) {    // 2.2: a stale stamp, 0.3 s in the past
      s.stamp = kT0 + 1.9;
      s.stale = true;
    }
    sensor_msgs::JointState m;
    m.header.stamp = ros::Time(s.stamp);
    // Shuffled, with an extra joint.
    m.name = {"target_y", "gripper", "wrist", "shoulder", "elbow", "target_x"};
    const double t = s.stamp;
    m.position = {Position(4, t), 0.5, Position(2, t), Position(0, t), Position(1, t), Position(3, t)};
    if (s.nan) m.position[4] = std::nan("");
    r.states.push_back(s);
    bag.write("/joint_states", ros::Time(receive), m);
    if (i % 50 == 0) {  // another publisher: the gripper alone, ignored
      sensor_msgs::JointState g;
      g.header.stamp = ros::Time(s.stamp);
      g.name = {"gripper"};
      g.position = {0.25};
      bag.write("/joint_states", ros::Time(receive), g);
    }
  }
  for (int k = 0; k < 400; ++k) {
    if (!(k < 100 || (k >= 150 && k < 250) || k >= 320)) continue;
    std::vector<double> u = {Command(0, k), Command(1, k), Command(2, k)};
    if (k == 350) u.pop_back();  // 3.5: a command of 2 values
    bag.write("/command", ros::Time(CommandTime(k)), CommandArrayMsg(u));
    if (k != 350) {
      r.command_times.push_back(CommandTime(k));
      r.command_k.push_back(k);
    }
  }
  bag.close();
  return r;
}

// "At or before" within a microsecond (data/align.h). The latest good state at or before t among messages
// i_from .. i_to, or nullptr.
const StateSample* LatestState(const Recording& r, double t, int i_from, int i_to) {
  const StateSample* best = nullptr;
  for (const StateSample& s : r.states) {
    if (s.nan || s.stale || s.i < i_from || s.i > i_to || s.stamp > t + 1e-6) continue;
    if (best == nullptr || s.stamp >= best->stamp) best = &s;
  }
  return best;
}

// The latest command at or before t among commands k_from .. k_to, or -1.
int LatestCommand(const Recording& r, double t, int k_from, int k_to) {
  int best = -1;
  for (size_t j = 0; j < r.command_k.size(); ++j) {
    const int k = r.command_k[j];
    if (k < k_from || k > k_to || r.command_times[j] > t + 1e-6) continue;
    best = std::max(best, k);
  }
  return best;
}

TEST(ImportRecording, EveryTickMatchesAComputationFromTheSamples) {
  const Recording rec = Write();
  copycat::data::ImportOptions o;
  o.align.max_gap_s = 0.05;
  o.align.max_jitter_s = 0.01;
  const RecordingImport got = ImportRecording(rec.path, kRobot, o);
  const auto& r = got.report;

  // The episodes, by hand: the first tick, the end of the overlap, and the state messages and
  // commands that each one's runs hold.
  struct Expected {
    double a, b;
    int i_from, i_to, k_from, k_to;
  };
  const auto st = StateStamp;
  const auto ct = CommandTime;
  const std::vector<Expected> expected = {
      {ct(0), ct(99), 0, 499, 0, 99},              // attempt 1
      {ct(150), st(999), 750, 999, 150, 220},      // 1.5 .. the NaN at 2.0
      {st(1001), st(1099), 1001, 1099, 150, 220},  // .. the stale stamp, received at 2.201
      {ct(221), ct(249), 1101, 1249, 221, 249},    // .. 2.5
      {ct(320), ct(349), 1600, 1999, 320, 349},    // 3.2 .. the short command at 3.5
      {ct(351), ct(399), 1600, 1999, 351, 399},    // .. 4.0
  };
  ASSERT_EQ(got.set.episodes.size(), expected.size()) << r.Yaml(o.align);
  ASSERT_EQ(r.episodes.size(), expected.size());
  for (size_t e = 0; e < expected.size(); ++e) {
    const Expected& x = expected[e];
    const auto& ep = got.set.episodes[e];
    // Ticks a quarter period after the overlap's start (data/align.h).
    const double first = x.a + 0.0025;
    const int64_t ticks = static_cast<int64_t>(std::floor((x.b - first + 1e-6) / 0.01)) + 1;
    EXPECT_NEAR(r.episodes[e].start_s, first, 1e-9) << e;
    ASSERT_EQ(ep.length(), ticks) << e;
    int64_t holds = 0;
    const StateSample* prev = nullptr;
    for (int64_t k = 0; k < ticks; ++k) {
      const double t = first + 0.01 * static_cast<double>(k);
      const StateSample* s = LatestState(rec, t, x.i_from, x.i_to);
      ASSERT_NE(s, nullptr) << e << " " << k;
      holds += k > 0 && s == prev;
      prev = s;
      for (int j = 0; j < 5; ++j) ASSERT_EQ(ep.positions(j, k), Position(j, s->stamp)) << e << " " << k;
      const int c = LatestCommand(rec, t, x.k_from, x.k_to);
      ASSERT_GE(c, 0) << e << " " << k;
      for (int u = 0; u < 3; ++u) ASSERT_EQ(ep.actions(u, k), Command(u, c)) << e << " " << k;
      EXPECT_TRUE(ep.full.col(k).allFinite());
    }
    EXPECT_EQ(r.episodes[e].state_holds, holds) << e;
  }
  EXPECT_EQ(r.episodes[1].state_holds, 2);  // the lost burst: ticks 1.8128 and 1.8228
  EXPECT_NEAR(r.episodes[1].largest_gap_s, st(915) - st(900), 1e-9);
  // The drops, by topic, time and what.
  ASSERT_EQ(r.drops.size(), 2u);
  EXPECT_EQ(r.drops[0].topic, "/joint_states");
  EXPECT_NEAR(r.drops[0].time_s, st(1000), 1e-9);
  EXPECT_EQ(r.drops[0].why, "joint 'elbow' has position nan");
  EXPECT_EQ(r.drops[1].topic, "/command");
  EXPECT_NEAR(r.drops[1].time_s, ct(350), 1e-9);
  EXPECT_EQ(r.drops[1].why, "a command of 2 values; expected 3");
  EXPECT_EQ(r.reordered, 1);
  EXPECT_EQ(r.restarts, 1);
  // The pauses (2 per stream) and the stale sample's own gap to the next one.
  EXPECT_EQ(r.gaps, 5);
  EXPECT_EQ(got.ignored_state_messages, 28);
  EXPECT_NEAR(r.state_delay_s, 0.001, 1e-9);
  // The demonstrations carry the robot file and the report; written and read back, bit for bit.
  const std::string demos = rec.path + ".demos.bag";
  WriteDemoBag(demos, got.set);
  const auto back = ReadDemoBag(demos);
  EXPECT_EQ(back.env.robot_file, got.set.env.robot_file);
  EXPECT_FALSE(back.rewards_known);
  EXPECT_NE(back.provenance.find("joint 'elbow' has position nan"), std::string::npos);
  EXPECT_NE(back.provenance.find("three_link_arm"), std::string::npos);
  ASSERT_EQ(back.episodes.size(), got.set.episodes.size());
  for (size_t e = 0; e < back.episodes.size(); ++e) {
    EXPECT_EQ(back.episodes[e].positions, got.set.episodes[e].positions);
    EXPECT_EQ(back.episodes[e].actions, got.set.episodes[e].actions);
  }
  std::remove(demos.c_str());
  std::remove(rec.path.c_str());
}

TEST(ImportRecording, LinearAlignmentInterpolatesTheStates) {
  const Recording rec = Write();
  copycat::data::ImportOptions o;
  o.align.mode = copycat::data::AlignMode::kLinear;
  const RecordingImport got = ImportRecording(rec.path, kRobot, o);
  // Attempt 1, tick k: between the samples around it, on a smooth signal: close to the signal.
  const auto& ep = got.set.episodes.at(0);
  for (int k = 0; k < ep.length(); ++k) {
    const double t = kT0 + 0.0003 + 0.0025 + 0.01 * k;
    EXPECT_NEAR(ep.positions(0, k), Position(0, t), 2e-5) << k;
  }
  std::remove(rec.path.c_str());
}

TEST(ImportRecording, WrongTopicsAndUnusableBagsSayWhy) {
  const Recording rec = Write();
  auto message = [&](const std::function<void()>& f) {
    try {
      f();
    } catch (const copycat::InvalidArgument& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  copycat::data::ImportOptions o;
  o.state_topic = "/robot/joint_states";
  std::string m = message([&] { ImportRecording(rec.path, kRobot, o); });
  EXPECT_NE(m.find("no state topic '/robot/joint_states' (sensor_msgs/JointState); the bag has: /command "
                   "(std_msgs/Float64MultiArray), /joint_states (sensor_msgs/JointState)"),
            std::string::npos)
      << m;
  o = copycat::data::ImportOptions();
  o.command_topic = "joint_states";  // without the slash: found, but of the wrong type
  m = message([&] { ImportRecording(rec.path, kRobot, o); });
  EXPECT_NE(m.find("command topic '/joint_states' holds sensor_msgs/JointState; expected "
                   "std_msgs/Float64MultiArray or trajectory_msgs/JointTrajectory"),
            std::string::npos)
      << m;
  // Commands an hour after the states: nothing overlaps.
  const std::string late = rec.path + ".late.bag";
  {
    rosbag::Bag bag;
    bag.open(late, rosbag::bagmode::Write);
    for (int i = 0; i < 100; ++i) {
      sensor_msgs::JointState js;
      js.header.stamp = ros::Time(kT0 + 0.002 * i);
      js.name = {"shoulder", "elbow", "wrist", "target_x", "target_y"};
      js.position = {0, 0, 0, 0, 0};
      bag.write("/joint_states", ros::Time(kT0 + 0.002 * i), js);
    }
    for (int k = 0; k < 10; ++k)
      bag.write("/command", ros::Time(kT0 + 3600 + 0.01 * k), CommandArrayMsg({0, 0, 0}));
    bag.close();
  }
  m = message([&] { ImportRecording(late, kRobot, copycat::data::ImportOptions()); });
  EXPECT_NE(m.find("no usable episode for robot 'three_link_arm'"), std::string::npos) << m;
  std::remove(late.c_str());
  std::remove(rec.path.c_str());
}

}  // namespace
}  // namespace copycat_ros
