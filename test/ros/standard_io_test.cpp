// The standard-I/O adapter (copycat_ros/standard_io.h) on the test robots: JointState by name,
// Float64MultiArray and JointTrajectory commands, and what each refuses.
#include "copycat_ros/standard_io.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "copycat/sim/mujoco_handle.h"

namespace copycat_ros {
namespace {

std::string Data(const std::string& name) {
  return std::string(COPYCAT_SOURCE_DIR) + "/test/data/robots/" + name;
}

sensor_msgs::JointState State(double stamp, std::vector<std::string> names, std::vector<double> positions) {
  sensor_msgs::JointState m;
  m.header.stamp = ros::Time(stamp);
  m.name = std::move(names);
  m.position = std::move(positions);
  return m;
}

TEST(StandardIo, JointStatesMatchByNameAndRefuseWhatIsWrongNamingIt) {
  copycat::control::JointStateBuffer b({"shoulder", "elbow", "wrist"}, 1.0);
  std::string why;
  // Shuffled, with an extra joint, and one missing: not complete, and it says which.
  ASSERT_TRUE(AddJointState(State(1.0, {"wrist", "target_x", "shoulder"}, {3, 9, 1}), 0, &b, &why)) << why;
  EXPECT_FALSE(b.complete());
  EXPECT_EQ(b.Missing(), "elbow");
  ASSERT_TRUE(AddJointState(State(1.0, {"elbow"}, {2}), 0, &b, &why)) << why;
  std::vector<double> q(3);
  ASSERT_TRUE(b.At(1.0, q.data()));
  EXPECT_EQ(q, (std::vector<double>{1, 2, 3}));
  // A NaN position is refused, naming the joint.
  EXPECT_FALSE(AddJointState(State(1.1, {"elbow", "shoulder", "wrist"}, {2, std::nan(""), 3}), 0, &b, &why));
  EXPECT_NE(why.find("joint 'shoulder' has position nan"), std::string::npos) << why;
  // Positions that do not match the names.
  EXPECT_FALSE(AddJointState(State(1.2, {"elbow", "shoulder"}, {2}), 0, &b, &why));
  EXPECT_EQ(why, "joint_states with 2 names but 1 positions");
  // A zero stamp takes the receive time.
  ASSERT_TRUE(AddJointState(State(0, {"elbow", "shoulder", "wrist"}, {5, 4, 6}), 7.5, &b, &why)) << why;
  EXPECT_EQ(b.latest_stamp(), 7.5);
}

TEST(StandardIo, AGroupCommandNeedsItsLengthAndFiniteValues) {
  std::vector<double> c;
  std::string why;
  ASSERT_TRUE(CommandFromArray(CommandArrayMsg({0.1, -0.2}), 2, &c, &why));
  EXPECT_EQ(c, (std::vector<double>{0.1, -0.2}));
  EXPECT_FALSE(CommandFromArray(CommandArrayMsg({0.1}), 2, &c, &why));
  EXPECT_EQ(why, "a command of 1 values; expected 2");
  EXPECT_FALSE(CommandFromArray(CommandArrayMsg({0.1, INFINITY}), 2, &c, &why));
  EXPECT_EQ(why, "command element 1 is inf");
}

// The legged robot's servos: positions for the position servos, velocities for the velocity
// one, each matched by the joint it drives, whatever the message's joint order.
TEST(StandardIo, AJointTrajectoryCarriesEachCommandInItsKindsFieldByJointName) {
  const copycat::sim::RobotFile r =
      copycat::sim::InitRobotFile(Data("planar_walker.xml"), ::testing::TempDir() + "/w.yaml", "w", 1);
  const copycat::sim::UniqueMjModel m = copycat::sim::LoadMjModel(Data("planar_walker.xml"));
  const TrajectoryLayout layout = MakeTrajectoryLayout(r, *m);
  EXPECT_EQ(layout.joints, (std::vector<std::string>{"left_hip", "left_knee", "right_hip", "right_knee"}));
  const std::vector<double> command = {0.1, -0.5, 0.2, 1.5};
  trajectory_msgs::JointTrajectory t = CommandTrajectoryMsg(layout, command, 0.02, ros::Time(0));
  ASSERT_EQ(t.points.size(), 1u);
  EXPECT_EQ(t.points[0].positions, (std::vector<double>{0.1, -0.5, 0.2, 0}));
  EXPECT_EQ(t.points[0].velocities, (std::vector<double>{0, 0, 0, 1.5}));
  EXPECT_TRUE(t.points[0].effort.empty());
  std::vector<double> back;
  std::string why;
  ASSERT_TRUE(CommandFromTrajectory(t, layout, &back, &why)) << why;
  EXPECT_EQ(back, command);
  // Reversed joint order in the message: matched by name.
  std::reverse(t.joint_names.begin(), t.joint_names.end());
  std::reverse(t.points[0].positions.begin(), t.points[0].positions.end());
  std::reverse(t.points[0].velocities.begin(), t.points[0].velocities.end());
  ASSERT_TRUE(CommandFromTrajectory(t, layout, &back, &why)) << why;
  EXPECT_EQ(back, command);
  // A joint it needs is missing: refused, naming it.
  t.joint_names[0] = "tail";
  EXPECT_FALSE(CommandFromTrajectory(t, layout, &back, &why));
  EXPECT_EQ(why, "the joint trajectory lacks joint 'right_knee'");
  t.points.clear();
  EXPECT_FALSE(CommandFromTrajectory(t, layout, &back, &why));
  EXPECT_EQ(why, "a joint trajectory with no point");
}

}  // namespace
}  // namespace copycat_ros
