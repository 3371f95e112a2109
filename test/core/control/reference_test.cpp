// Scripted references and their PD tracker (control/reference.h).
#include "copycat/control/reference.h"

#include <gtest/gtest.h>

#include <cmath>

#include "copycat/common/check.h"

namespace copycat::control {
namespace {

TEST(Reference, SinusoidsAndWaypointsGiveTheirTargets) {
  JointReference s;
  s.offset = 0.1;
  s.amplitude = 0.5;
  s.frequency_hz = 0.25;
  EXPECT_NEAR(s.Target(0.0), 0.1, 1e-12);
  EXPECT_NEAR(s.Target(1.0), 0.6, 1e-12);  // a quarter period
  JointReference w;
  w.times = {0, 2, 4};
  w.positions = {0, 1, -1};
  EXPECT_EQ(w.Target(-1), 0);
  EXPECT_NEAR(w.Target(1), 0.5, 1e-12);
  EXPECT_NEAR(w.Target(3), 0.0, 1e-12);
  EXPECT_EQ(w.Target(9), -1);  // held after the last
}

TEST(Reference, EachCommandFollowsItsKindAndUnreferencedJointsAreHeld) {
  sim::RobotFile robot;
  robot.command = {{"a", sim::CommandKind::kPosition, -1, 1},
                   {"b", sim::CommandKind::kVelocity, -1, 1},
                   {"c", sim::CommandKind::kEffort, -1, 1},
                   {"d", sim::CommandKind::kEffort, -1, 1}};
  Reference r;
  r.kp = 2;
  r.kd = 0.5;
  for (const char* j : {"ja", "jb", "jc"}) {
    JointReference x;
    x.joint = j;
    x.offset = 1.0;
    r.joints.push_back(x);
  }
  const ReferenceTracker t(robot, {"ja", "jb", "jc", "jd"}, r);
  const std::vector<double> c = t.Command(0, {0.5, 0.5, 0.5, 0.3}, {0, 0, 0.2, 0.1});
  EXPECT_EQ(c[0], 1.0);                  // position: the target
  EXPECT_EQ(c[1], 2 * 0.5);              // velocity: kp (target - q)
  EXPECT_EQ(c[2], 2 * 0.5 - 0.5 * 0.2);  // effort: kp (target - q) - kd qdot
  EXPECT_EQ(c[3], -0.5 * 0.1);           // no reference: held where it is (only the damping)
  // A reference joint that no command drives is named, with the ones they drive.
  r.joints[0].joint = "tail";
  try {
    ReferenceTracker bad(robot, {"ja", "jb", "jc", "jd"}, r);
    ADD_FAILURE() << "accepted";
  } catch (const InvalidArgument& e) {
    EXPECT_NE(std::string(e.what()).find("joint 'tail' is driven by none of the robot file's commands; they "
                                         "drive: ja, jb, jc, jd"),
              std::string::npos)
        << e.what();
  }
  r.joints[0].joint = "ja";
  r.joints[0].times = {0, 1};
  EXPECT_THROW(ReferenceTracker(robot, {"ja", "jb", "jc", "jd"}, r),
               InvalidArgument);  // 2 times, 0 positions
}

}  // namespace
}  // namespace copycat::control
