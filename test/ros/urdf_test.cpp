// Every robot's URDF parses with urdfdom, names the MJCF joints, and is exactly what the
// exporter produces from the compiled model (so the shipped files cannot drift).
#include <gtest/gtest.h>
#include <urdf_parser/urdf_parser.h>

#include <cmath>
#include <fstream>
#include <map>
#include <memory>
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

// A rigid transform for the URDF's forward kinematics.
struct Frame {
  double pos[3] = {0, 0, 0};
  double quat[4] = {1, 0, 0, 0};
};
Frame Compose(const Frame& a, const Frame& b) {
  Frame c;
  mju_rotVecQuat(c.pos, b.pos, a.quat);
  mju_addTo3(c.pos, a.pos);
  mju_mulQuat(c.quat, a.quat, b.quat);
  return c;
}
Frame FromPose(const urdf::Pose& p) {
  Frame f;
  f.pos[0] = p.position.x, f.pos[1] = p.position.y, f.pos[2] = p.position.z;
  f.quat[0] = p.rotation.w, f.quat[1] = p.rotation.x, f.quat[2] = p.rotation.y, f.quat[3] = p.rotation.z;
  return f;
}

// The URDF's own forward kinematics at a random state (joint values: MuJoCo's raw qpos) puts
// every link where UrdfLinkPoses (sim_node's tf) says, bodies and virtual joint links alike.
TEST_P(UrdfTest, EveryLinkOnTfWhereTheUrdfPutsIt) {
  copycat::sim::EnvOptions options;
  options.robot = GetParam();
  copycat::sim::Env env(options);
  env.Reset(7);
  const mjModel& m = *env.model();
  std::unique_ptr<mjData, void (*)(mjData*)> data(mj_makeData(&m), mj_deleteData);
  mjData* d = data.get();
  mju_copy(d->qpos, env.data()->qpos, m.nq);
  // A state away from the reset one: every joint moved (free joints keep their qpos).
  for (int j = 0; j < m.njnt; ++j) {
    if (m.jnt_type[j] == mjJNT_HINGE || m.jnt_type[j] == mjJNT_SLIDE)
      d->qpos[m.jnt_qposadr[j]] += 0.3 + 0.1 * j;
  }
  mj_kinematics(&m, d);
  const auto poses = copycat::sim::UrdfLinkPoses(m, *d);
  std::map<std::string, const copycat::sim::LinkPose*> by_name;
  for (const auto& p : poses) by_name[p.name] = &p;

  const urdf::ModelInterfaceSharedPtr urdf = urdf::parseURDFFile(copycat::FindDataFile(env.spec().urdf_file));
  ASSERT_TRUE(urdf != nullptr);
  std::vector<urdf::LinkSharedPtr> links;
  urdf->getLinks(links);
  int checked = 0;
  for (const auto& link : links) {
    if (link->name == "world") continue;
    const auto it = by_name.find(link->name);
    ASSERT_NE(it, by_name.end()) << "link " << link->name << " is not on tf";
    // Walk up to the world (or to a floating joint, whose child is the body's own pose).
    std::vector<urdf::JointSharedPtr> chain;
    Frame root;
    for (urdf::LinkConstSharedPtr l = link; l->parent_joint != nullptr; l = l->getParent()) {
      if (l->parent_joint->type == urdf::Joint::FLOATING) {
        const auto base = by_name.at(l->name);
        mju_copy3(root.pos, base->pos);
        mju_copy4(root.quat, base->quat);
        break;
      }
      chain.push_back(l->parent_joint);
    }
    Frame f = root;
    for (auto j = chain.rbegin(); j != chain.rend(); ++j) {
      f = Compose(f, FromPose((*j)->parent_to_joint_origin_transform));
      if ((*j)->type == urdf::Joint::FIXED) continue;
      const int id = mj_name2id(&m, mjOBJ_JOINT, (*j)->name.c_str());
      ASSERT_GE(id, 0) << (*j)->name;
      const double q = d->qpos[m.jnt_qposadr[id]];
      const double axis[3] = {(*j)->axis.x, (*j)->axis.y, (*j)->axis.z};
      Frame motion;
      if ((*j)->type == urdf::Joint::PRISMATIC) {
        mju_scl3(motion.pos, axis, q);
      } else {
        mju_axisAngle2Quat(motion.quat, axis, q);
      }
      f = Compose(f, motion);
    }
    const auto* tf = it->second;
    for (int k = 0; k < 3; ++k) EXPECT_NEAR(tf->pos[k], f.pos[k], 1e-9) << link->name << " pos " << k;
    // q and -q are the same rotation.
    const double dot =
        tf->quat[0] * f.quat[0] + tf->quat[1] * f.quat[1] + tf->quat[2] * f.quat[2] + tf->quat[3] * f.quat[3];
    EXPECT_NEAR(std::abs(dot), 1.0, 1e-9) << link->name;
    ++checked;
  }
  EXPECT_EQ(checked, static_cast<int>(poses.size()));  // and nothing on tf that the URDF lacks
}

// Every geom RViz can draw has a visual on its body's link, where MuJoCo puts the geom: a
// capsule as a cylinder at its centre with a sphere on each end, in the geom's colour.
TEST_P(UrdfTest, VisualsSitOnTheGeoms) {
  copycat::sim::EnvOptions options;
  options.robot = GetParam();
  copycat::sim::Env env(options);
  env.Reset(3);
  const mjModel& m = *env.model();
  const mjData& d = *env.data();
  const urdf::ModelInterfaceSharedPtr urdf = urdf::parseURDFFile(copycat::FindDataFile(env.spec().urdf_file));
  ASSERT_TRUE(urdf != nullptr);
  int drawn = 0;
  for (int g = 0; g < m.ngeom; ++g) {
    if (m.geom_type[g] == mjGEOM_PLANE) continue;
    const int b = m.geom_bodyid[g];
    const auto link = urdf->getLink(copycat::sim::BodyFrameName(m, b));
    ASSERT_TRUE(link != nullptr);
    Frame body;
    mju_copy3(body.pos, d.xpos + 3 * b);
    mju_copy4(body.quat, d.xquat + 4 * b);
    // The visual at the geom's centre (a cylinder for a capsule).
    const urdf::VisualSharedPtr* found = nullptr;
    for (const auto& v : link->visual_array) {
      const Frame at = Compose(body, FromPose(v->origin));
      if (mju_dist3(at.pos, d.geom_xpos + 3 * g) < 1e-9 && (found == nullptr)) found = &v;
    }
    ASSERT_NE(found, nullptr) << "no visual at geom " << g << " of " << link->name;
    const urdf::Visual& v = **found;
    const double* size = m.geom_size + 3 * g;
    if (m.geom_type[g] == mjGEOM_CAPSULE || m.geom_type[g] == mjGEOM_CYLINDER) {
      ASSERT_EQ(v.geometry->type, urdf::Geometry::CYLINDER) << link->name;
      const auto& c = static_cast<const urdf::Cylinder&>(*v.geometry);
      EXPECT_NEAR(c.radius, size[0], 1e-9);
      EXPECT_NEAR(c.length, 2 * size[1], 1e-9);
      // The cylinder's axis is the geom's z axis (to the 9 digits the URDF's rpy is written with).
      const Frame at = Compose(body, FromPose(v.origin));
      double z[9];
      mju_quat2Mat(z, at.quat);
      for (int k = 0; k < 3; ++k)
        EXPECT_NEAR(z[3 * k + 2], d.geom_xmat[9 * g + 3 * k + 2], 1e-7) << link->name;
    } else if (m.geom_type[g] == mjGEOM_BOX) {
      ASSERT_EQ(v.geometry->type, urdf::Geometry::BOX);
      EXPECT_NEAR(static_cast<const urdf::Box&>(*v.geometry).dim.x, 2 * size[0], 1e-9);
    } else if (m.geom_type[g] == mjGEOM_SPHERE) {
      ASSERT_EQ(v.geometry->type, urdf::Geometry::SPHERE);
      EXPECT_NEAR(static_cast<const urdf::Sphere&>(*v.geometry).radius, size[0], 1e-9);
    }
    ASSERT_TRUE(v.material != nullptr);
    EXPECT_NEAR(v.material->color.r, m.geom_rgba[4 * g], 1e-6) << link->name;
    ++drawn;
  }
  EXPECT_GE(drawn, 4) << "hopper has 4 body geoms; every robot at least that many";
}

INSTANTIATE_TEST_SUITE_P(AllRobots, UrdfTest,
                         ::testing::Values("hopper", "walker2d", "half_cheetah", "ant", "humanoid",
                                           "reacher"));

}  // namespace
