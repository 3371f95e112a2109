// Every robot's URDF parses with urdfdom, names the MJCF joints, and is exactly what the
// exporter produces from the compiled model (so the shipped files cannot drift).
#include <gtest/gtest.h>
#include <urdf_parser/urdf_parser.h>

#include <fstream>
#include <sstream>

#include "copycat/common/paths.h"
#include "copycat/sim/env.h"
#include "copycat/sim/urdf_export.h"

namespace {

class UrdfTest : public ::testing::TestWithParam<std::string> {};

TEST_P(UrdfTest, ParsesAndMatchesTheModel) {
  copycat::sim::EnvOptions options;
  options.robot = GetParam();
  const copycat::sim::Env env(options);
  const std::string path = copycat::FindDataFile(env.spec().urdf_file);
  std::ifstream in(path);
  std::stringstream text;
  text << in.rdbuf();
  EXPECT_EQ(text.str(), copycat::sim::ExportUrdf(*env.model(), GetParam()))
      << path << " is stale: regenerate with `copycat envs --urdf " << GetParam() << "`";

  const urdf::ModelInterfaceSharedPtr urdf = urdf::parseURDFFile(path);
  ASSERT_TRUE(urdf != nullptr) << path;
  EXPECT_EQ(urdf->getName(), GetParam());
  const mjModel& m = *env.model();
  for (int j = 0; j < m.njnt; ++j) {
    const char* name = mj_id2name(&m, mjOBJ_JOINT, j);
    ASSERT_NE(name, nullptr);
    const auto joint = urdf->getJoint(name);
    ASSERT_TRUE(joint != nullptr) << "URDF lacks joint " << name;
    if (m.jnt_type[j] == mjJNT_HINGE && m.jnt_limited[j]) {
      EXPECT_EQ(joint->type, urdf::Joint::REVOLUTE) << name;
      EXPECT_NEAR(joint->limits->lower, m.jnt_range[2 * j], 1e-8) << name;
      EXPECT_NEAR(joint->limits->upper, m.jnt_range[2 * j + 1], 1e-8) << name;
    }
  }
  for (int b = 1; b < m.nbody; ++b) {
    const auto link = urdf->getLink(copycat::sim::BodyFrameName(m, b));
    ASSERT_TRUE(link != nullptr) << copycat::sim::BodyFrameName(m, b);
    ASSERT_TRUE(link->inertial != nullptr);
    EXPECT_NEAR(link->inertial->mass, m.body_mass[b], 1e-8);
  }
}

INSTANTIATE_TEST_SUITE_P(AllRobots, UrdfTest,
                         ::testing::Values("hopper", "walker2d", "half_cheetah", "ant", "humanoid",
                                           "reacher"));

}  // namespace
