// Log throttling on wall time (copycat_ros::WallThrottle): it keeps running while a lock-step
// sim's /clock stands still, so a warning about refused actions still prints.
#include "copycat_ros/node_params.h"

#include <gtest/gtest.h>

#include <chrono>
#include <thread>

namespace copycat_ros {
namespace {

TEST(WallThrottle, OncePerPeriodOfWallTimeWithoutRosTime) {
  // No ros::init and no /clock here: ros::Time does not run, wall time does.
  WallThrottle t(0.2);
  EXPECT_TRUE(t.Ready());   // the first one prints
  EXPECT_FALSE(t.Ready());  // then not within the period
  EXPECT_FALSE(t.Ready());
  std::this_thread::sleep_for(std::chrono::milliseconds(250));
  EXPECT_TRUE(t.Ready());  // and again after it
  EXPECT_FALSE(t.Ready());
}

}  // namespace
}  // namespace copycat_ros
