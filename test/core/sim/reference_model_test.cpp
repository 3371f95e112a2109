// The project's MJCF models are physically identical to the reference gym assets: every
// compiled physical parameter matches, and rollouts under the same actions are bit-identical.
#include <gtest/gtest.h>

#include <cstdlib>

#include "copycat/common/paths.h"
#include "copycat/sim/mujoco_handle.h"
#include "test_util.h"

namespace copycat::sim::testing {

namespace {

class ReferenceModelTest : public ::testing::TestWithParam<std::string> {
 protected:
  void SetUp() override {
    if (ReferenceAssetDir().empty()) GTEST_SKIP() << "reference assets (shared/reference) not found";
    ours_ = LoadMjModel(FindDataFile("models/" + GetParam() + ".xml"));
    ref_ = LoadMjModel(ReferenceAssetDir() + "/" + GetParam() + ".xml");
  }
  UniqueMjModel ours_, ref_;
};

template <typename T>
void ExpectSame(const char* field, const T* a, const T* b, int n) {
  for (int i = 0; i < n; ++i) {
    ASSERT_EQ(a[i], b[i]) << field << "[" << i << "] differs";
  }
}

#define EXPECT_SAME_ARRAY(field, count) ExpectSame(#field, ours_->field, ref_->field, (count))

TEST_P(ReferenceModelTest, CompiledPhysicsIsIdentical) {
  const mjModel& o = *ours_;
  const mjModel& r = *ref_;
  ASSERT_EQ(o.nq, r.nq);
  ASSERT_EQ(o.nv, r.nv);
  ASSERT_EQ(o.nu, r.nu);
  ASSERT_EQ(o.nbody, r.nbody);
  ASSERT_EQ(o.njnt, r.njnt);
  ASSERT_EQ(o.ngeom, r.ngeom);
  ASSERT_EQ(o.ntendon, r.ntendon);
  EXPECT_EQ(o.opt.timestep, r.opt.timestep);
  EXPECT_EQ(o.opt.integrator, r.opt.integrator);
  EXPECT_EQ(o.opt.solver, r.opt.solver);
  EXPECT_EQ(o.opt.iterations, r.opt.iterations);
  EXPECT_EQ(o.opt.cone, r.opt.cone);
  EXPECT_EQ(o.opt.jacobian, r.opt.jacobian);
  EXPECT_EQ(o.opt.disableflags, r.opt.disableflags);
  EXPECT_EQ(o.opt.enableflags, r.opt.enableflags);
  ExpectSame("opt.gravity", o.opt.gravity, r.opt.gravity, 3);
  EXPECT_SAME_ARRAY(qpos0, o.nq);
  EXPECT_SAME_ARRAY(body_parentid, o.nbody);
  EXPECT_SAME_ARRAY(body_pos, 3 * o.nbody);
  EXPECT_SAME_ARRAY(body_quat, 4 * o.nbody);
  EXPECT_SAME_ARRAY(body_ipos, 3 * o.nbody);
  EXPECT_SAME_ARRAY(body_iquat, 4 * o.nbody);
  EXPECT_SAME_ARRAY(body_mass, o.nbody);
  EXPECT_SAME_ARRAY(body_inertia, 3 * o.nbody);
  EXPECT_SAME_ARRAY(jnt_type, o.njnt);
  EXPECT_SAME_ARRAY(jnt_bodyid, o.njnt);
  EXPECT_SAME_ARRAY(jnt_pos, 3 * o.njnt);
  EXPECT_SAME_ARRAY(jnt_axis, 3 * o.njnt);
  EXPECT_SAME_ARRAY(jnt_limited, o.njnt);
  EXPECT_SAME_ARRAY(jnt_range, 2 * o.njnt);
  EXPECT_SAME_ARRAY(jnt_stiffness, o.njnt);
  EXPECT_SAME_ARRAY(jnt_margin, o.njnt);
  EXPECT_SAME_ARRAY(jnt_solref, mjNREF * o.njnt);
  EXPECT_SAME_ARRAY(jnt_solimp, mjNIMP * o.njnt);
  EXPECT_SAME_ARRAY(dof_damping, o.nv);
  EXPECT_SAME_ARRAY(dof_armature, o.nv);
  EXPECT_SAME_ARRAY(dof_frictionloss, o.nv);
  EXPECT_SAME_ARRAY(geom_type, o.ngeom);
  EXPECT_SAME_ARRAY(geom_bodyid, o.ngeom);
  EXPECT_SAME_ARRAY(geom_contype, o.ngeom);
  EXPECT_SAME_ARRAY(geom_conaffinity, o.ngeom);
  EXPECT_SAME_ARRAY(geom_condim, o.ngeom);
  EXPECT_SAME_ARRAY(geom_size, 3 * o.ngeom);
  EXPECT_SAME_ARRAY(geom_pos, 3 * o.ngeom);
  EXPECT_SAME_ARRAY(geom_quat, 4 * o.ngeom);
  EXPECT_SAME_ARRAY(geom_friction, 3 * o.ngeom);
  EXPECT_SAME_ARRAY(geom_margin, o.ngeom);
  EXPECT_SAME_ARRAY(geom_gap, o.ngeom);
  EXPECT_SAME_ARRAY(geom_solref, mjNREF * o.ngeom);
  EXPECT_SAME_ARRAY(geom_solimp, mjNIMP * o.ngeom);
  EXPECT_SAME_ARRAY(geom_solmix, o.ngeom);
  EXPECT_SAME_ARRAY(actuator_trntype, o.nu);
  EXPECT_SAME_ARRAY(actuator_trnid, 2 * o.nu);
  EXPECT_SAME_ARRAY(actuator_gear, 6 * o.nu);
  EXPECT_SAME_ARRAY(actuator_ctrllimited, o.nu);
  EXPECT_SAME_ARRAY(actuator_ctrlrange, 2 * o.nu);
  EXPECT_SAME_ARRAY(actuator_gainprm, mjNGAIN * o.nu);
  EXPECT_SAME_ARRAY(actuator_biasprm, mjNBIAS * o.nu);
  EXPECT_SAME_ARRAY(tendon_num, o.ntendon);
  EXPECT_SAME_ARRAY(wrap_objid, o.nwrap);
  EXPECT_SAME_ARRAY(wrap_prm, o.nwrap);
}

TEST_P(ReferenceModelTest, RolloutsAreBitIdentical) {
  UniqueMjData a = MakeMjData(ours_.get());
  UniqueMjData b = MakeMjData(ref_.get());
  Rng rng(42);
  for (int t = 0; t < 1000; ++t) {
    for (int i = 0; i < ours_->nu; ++i) {
      a->ctrl[i] = b->ctrl[i] = rng.Uniform(-1.0, 1.0);
    }
    mj_step(ours_.get(), a.get());
    mj_step(ref_.get(), b.get());
    for (int i = 0; i < ours_->nq; ++i) ASSERT_EQ(a->qpos[i], b->qpos[i]) << "step " << t << " qpos " << i;
    for (int i = 0; i < ours_->nv; ++i) ASSERT_EQ(a->qvel[i], b->qvel[i]) << "step " << t << " qvel " << i;
  }
}

INSTANTIATE_TEST_SUITE_P(AllRobots, ReferenceModelTest,
                         ::testing::Values("hopper", "walker2d", "half_cheetah", "ant", "humanoid",
                                           "reacher"));

}  // namespace
}  // namespace copycat::sim::testing
