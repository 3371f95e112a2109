// Reward, termination and observation of every robot against values this test computes on
// its own from mjData, following gym_mujoco_spec.md (independent of the Task classes).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "test_util.h"

namespace copycat::sim::testing {
namespace {

struct Snapshot {
  std::vector<double> qpos, qvel, xpos, xipos;
};

Snapshot Take(const mjModel& m, const mjData& d) {
  Snapshot s;
  s.qpos.assign(d.qpos, d.qpos + m.nq);
  s.qvel.assign(d.qvel, d.qvel + m.nv);
  s.xpos.assign(d.xpos, d.xpos + 3 * m.nbody);
  s.xipos.assign(d.xipos, d.xipos + 3 * m.nbody);
  return s;
}

double Sq(const std::vector<double>& a) {
  double s = 0;
  for (double x : a) s += x * x;
  return s;
}

double Clip(double x, double lo, double hi) { return std::min(std::max(x, lo), hi); }

int Body(const mjModel& m, const char* name) { return mj_name2id(&m, mjOBJ_BODY, name); }

double ComX(const mjModel& m, const double* xipos) {
  double num = 0, den = 0;
  for (int b = 0; b < m.nbody; ++b) {
    num += m.body_mass[b] * xipos[3 * b];
    den += m.body_mass[b];
  }
  return num / den;
}

// The expected (unscaled) reward, termination and full observation of one step.
struct Expected {
  double reward = 0;
  bool terminated = false;
  std::vector<double> obs;
  double forward_position = std::nan("");  // what the forward reward differentiates
};

Expected Compute(const std::string& robot, const mjModel& m, const mjData& d, const Snapshot& before,
                 const std::vector<double>& a, double dt) {
  Expected e;
  const double* qp = d.qpos;
  const double* qv = d.qvel;
  if (robot == "hopper" || robot == "walker2d" || robot == "half_cheetah") {
    const bool cheetah = robot == "half_cheetah";
    const double fwd = (qp[0] - before.qpos[0]) / dt;
    e.forward_position = qp[0];
    e.reward = cheetah ? fwd - 0.1 * Sq(a) : fwd + 1.0 - 1e-3 * Sq(a);
    for (int i = 1; i < m.nq; ++i) e.obs.push_back(qp[i]);
    for (int i = 0; i < m.nv; ++i) e.obs.push_back(cheetah ? qv[i] : Clip(qv[i], -10, 10));
    if (robot == "hopper") {
      bool ok = qp[1] > 0.7 && std::fabs(qp[2]) < 0.2;
      for (int i = 2; i < m.nq; ++i) ok = ok && std::isfinite(qp[i]) && std::fabs(qp[i]) < 100;
      for (int i = 0; i < m.nv; ++i) ok = ok && std::isfinite(qv[i]) && std::fabs(qv[i]) < 100;
      e.terminated = !ok;
    } else if (robot == "walker2d") {
      e.terminated = !(qp[1] > 0.8 && qp[1] < 2.0 && qp[2] > -1.0 && qp[2] < 1.0);
    }
  } else if (robot == "ant") {
    const int torso = Body(m, "torso");
    double contact = 0;
    for (int i = 0; i < 6 * m.nbody; ++i) contact += std::pow(Clip(d.cfrc_ext[i], -1, 1), 2);
    e.reward = (d.xpos[3 * torso] - before.xpos[3 * torso]) / dt + 1.0 - 0.5 * Sq(a) - 5e-4 * contact;
    e.forward_position = d.xpos[3 * torso];
    bool finite = true;
    for (int i = 0; i < m.nq; ++i) finite = finite && std::isfinite(qp[i]);
    for (int i = 0; i < m.nv; ++i) finite = finite && std::isfinite(qv[i]);
    e.terminated = !(finite && qp[2] >= 0.2 && qp[2] <= 1.0);
    for (int i = 2; i < m.nq; ++i) e.obs.push_back(qp[i]);
    for (int i = 0; i < m.nv; ++i) e.obs.push_back(qv[i]);
    for (int i = 0; i < 6 * m.nbody; ++i) e.obs.push_back(Clip(d.cfrc_ext[i], -1, 1));
  } else if (robot == "humanoid") {
    double ctrl = 0, contact = 0;
    for (int i = 0; i < m.nu; ++i) ctrl += d.ctrl[i] * d.ctrl[i];
    for (int i = 0; i < 6 * m.nbody; ++i) contact += d.cfrc_ext[i] * d.cfrc_ext[i];
    e.reward = 1.25 * (ComX(m, d.xipos) - ComX(m, before.xipos.data())) / dt + 5.0 - 0.1 * ctrl -
               std::min(5e-7 * contact, 10.0);
    e.terminated = !(qp[2] > 1.0 && qp[2] < 2.0);
    e.forward_position = ComX(m, d.xipos);
    for (int i = 2; i < m.nq; ++i) e.obs.push_back(qp[i]);
    for (int i = 0; i < m.nv; ++i) e.obs.push_back(qv[i]);
    for (int i = 0; i < 10 * m.nbody; ++i) e.obs.push_back(d.cinert[i]);
    for (int i = 0; i < 6 * m.nbody; ++i) e.obs.push_back(d.cvel[i]);
    for (int i = 0; i < m.nv; ++i) e.obs.push_back(d.qfrc_actuator[i]);
    for (int i = 0; i < 6 * m.nbody; ++i) e.obs.push_back(d.cfrc_ext[i]);
  } else if (robot == "reacher") {
    const int tip = Body(m, "fingertip"), target = Body(m, "target");
    double dist2 = 0;
    for (int k = 0; k < 3; ++k) dist2 += std::pow(before.xpos[3 * tip + k] - before.xpos[3 * target + k], 2);
    e.reward = -std::sqrt(dist2) - Sq(a);
    e.obs = {std::cos(qp[0]), std::cos(qp[1]), std::sin(qp[0]), std::sin(qp[1]), qp[2], qp[3], qv[0], qv[1]};
    for (int k = 0; k < 3; ++k) e.obs.push_back(d.xpos[3 * tip + k] - d.xpos[3 * target + k]);
  }
  return e;
}

std::vector<double> PositionsFromFull(const std::string& robot, const std::vector<double>& full,
                                      int positions_dim) {
  if (robot == "reacher") {
    std::vector<double> p(full.begin(), full.begin() + 6);
    p.insert(p.end(), full.begin() + 8, full.end());
    return p;
  }
  return std::vector<double>(full.begin(), full.begin() + positions_dim);
}

class GymSemanticsTest : public ::testing::TestWithParam<std::tuple<std::string, Protocol>> {};

TEST_P(GymSemanticsTest, RewardTerminationAndObservationMatchTheSpec) {
  const auto& [robot, protocol] = GetParam();
  Env env(Options(robot, protocol));
  const mjModel& m = *env.model();
  const int gym_skip = env.spec().gym_frame_skip;
  const double scale = protocol == Protocol::kPaper ? 1.0 / gym_skip : 1.0;
  const int skip = protocol == Protocol::kPaper ? 1 : gym_skip;
  EXPECT_EQ(env.timing().frame_skip, skip);
  EXPECT_DOUBLE_EQ(env.timing().dt_s, m.opt.timestep * skip);
  Rng rng(3);
  int checked = 0, terminations = 0;
  for (int episode = 0; episode < 40 && checked < 300; ++episode) {
    env.Reset(100 + episode);
    for (int t = 0; t < 400 && !env.episode_done(); ++t) {
      const std::vector<double> a = RandomAction(env, rng);
      const Snapshot before = Take(m, *env.data());
      const StepResult r = env.Step(a);
      const Expected e = Compute(robot, m, *env.data(), before, a, m.opt.timestep * skip);
      ASSERT_NEAR(r.reward, e.reward * scale, 1e-9 * (1 + std::fabs(e.reward))) << robot << " step " << t;
      ASSERT_EQ(r.terminated, e.terminated) << robot << " step " << t;
      const double forward = env.task().ForwardPosition(m, *env.data());
      if (std::isnan(e.forward_position)) {
        ASSERT_TRUE(std::isnan(forward)) << robot;
      } else {
        ASSERT_NEAR(forward, e.forward_position, 1e-12) << robot << " step " << t;
      }
      terminations += r.terminated;
      const std::vector<double> full = env.Observe(ObsMode::kFull);
      ASSERT_EQ(full.size(), e.obs.size());
      for (size_t i = 0; i < full.size(); ++i) ASSERT_EQ(full[i], e.obs[i]) << robot << " obs " << i;
      EXPECT_EQ(env.Observe(ObsMode::kPositions),
                PositionsFromFull(robot, e.obs, env.obs_dim(ObsMode::kPositions)));
      ++checked;
    }
  }
  EXPECT_GE(checked, 300);
  if (robot == "half_cheetah" || robot == "reacher") {
    EXPECT_EQ(terminations, 0);
  }
}

INSTANTIATE_TEST_SUITE_P(
    AllRobots, GymSemanticsTest,
    ::testing::Combine(::testing::Values("hopper", "walker2d", "half_cheetah", "ant", "humanoid", "reacher"),
                       ::testing::Values(Protocol::kGym, Protocol::kPaper)),
    [](const auto& info) { return std::get<0>(info.param) + "_" + EnumToString(std::get<1>(info.param)); });

TEST(GymSemantics, HopperTerminatesWhenTheTorsoTiltsOrFalls) {
  Env env(Options("hopper"));
  env.Reset(0);
  mjData* d = env.mutable_data();
  d->qpos[2] = 0.25;  // pitch beyond 0.2 rad
  EXPECT_TRUE(env.Step({0, 0, 0}).terminated);
  env.Reset(0);
  d->qpos[1] = 0.6;  // below the 0.7 m height
  EXPECT_TRUE(env.Step({0, 0, 0}).terminated);
  env.Reset(0);
  EXPECT_FALSE(env.Step({0, 0, 0}).terminated);
}

TEST(GymSemantics, EpisodeLimitsFollowTheProtocol) {
  for (const auto& [robot, gym_limit, paper_limit] :
       std::vector<std::tuple<std::string, int, int>>{{"hopper", 1000, 2000},
                                                      {"walker2d", 1000, 2000},
                                                      {"half_cheetah", 1000, 2500},
                                                      {"ant", 1000, 2500},
                                                      {"humanoid", 1000, 2500},
                                                      {"reacher", 50, 1000}}) {
    EXPECT_EQ(Env(Options(robot, Protocol::kGym)).timing().max_episode_steps, gym_limit) << robot;
    EXPECT_EQ(Env(Options(robot, Protocol::kPaper)).timing().max_episode_steps, paper_limit) << robot;
  }
}

TEST(GymSemantics, HalfCheetahIsTruncatedAtTheLimitNotTerminated) {
  EnvOptions o = Options("half_cheetah", Protocol::kGym);
  o.max_episode_steps = 30;
  Env env(o);
  env.Reset(1);
  StepResult r;
  for (int t = 0; t < 30; ++t) {
    ASSERT_FALSE(r.done());
    r = env.Step(std::vector<double>(6, 0.0));
  }
  EXPECT_TRUE(r.truncated);
  EXPECT_FALSE(r.terminated);
  EXPECT_EQ(env.episode_step(), 30);
}

TEST(GymSemantics, ResetNoiseHasTheSpecifiedRange) {
  for (const auto& [robot, qpos_half_width] : std::vector<std::pair<std::string, double>>{
           {"hopper", 5e-3}, {"walker2d", 5e-3}, {"half_cheetah", 0.1}, {"ant", 0.1}, {"humanoid", 0.01}}) {
    Env env(Options(robot));
    const mjModel& m = *env.model();
    double max_dev = 0;
    for (int s = 0; s < 50; ++s) {
      env.Reset(s);
      for (int i = 0; i < m.nq; ++i) {
        // MuJoCo 2.2's forward pass normalises free-joint quaternions in qpos (qpos[3:7]),
        // which rescales their noise; gym under mujoco-py 1.50 kept them unnormalised.
        const bool quaternion = m.jnt_type[0] == mjJNT_FREE && i >= 3 && i < 7;
        if (!quaternion) max_dev = std::max(max_dev, std::fabs(env.data()->qpos[i] - m.qpos0[i]));
      }
    }
    EXPECT_LE(max_dev, qpos_half_width) << robot;
    EXPECT_GT(max_dev, 0.8 * qpos_half_width) << robot;
  }
}

TEST(GymSemantics, ReacherGoalIsInsideTheDiscAndStill) {
  Env env(Options("reacher"));
  for (int s = 0; s < 200; ++s) {
    env.Reset(s);
    const mjData& d = *env.data();
    EXPECT_LT(std::hypot(d.qpos[2], d.qpos[3]), 0.2);
    EXPECT_EQ(d.qvel[2], 0.0);
    EXPECT_EQ(d.qvel[3], 0.0);
    EXPECT_LE(std::fabs(d.qvel[0]), 0.005);
  }
}

TEST(GymSemantics, ContactForcesFollowTheChosenSemantics) {
  for (ContactForces mode : {ContactForces::kMujoco150, ContactForces::kZero}) {
    EnvOptions o = Options("ant");
    o.contact_forces = mode;
    Env env(o);
    env.Reset(0);
    double sum = 0;
    for (int t = 0; t < 200; ++t) {
      env.Step(std::vector<double>(8, 0.0));
      const std::vector<double> obs = env.Observe(ObsMode::kFull);
      for (int i = 27; i < 111; ++i) sum += std::fabs(obs[i]);
    }
    if (mode == ContactForces::kZero) {
      EXPECT_EQ(sum, 0.0);
    } else {
      EXPECT_GT(sum, 0.0);
    }
  }
}

TEST(GymSemantics, ControlCostUsesTheRawActionUnlessClipping) {
  // An action outside ctrlrange: MuJoCo clamps internally, the cost sees the raw value.
  for (bool clip : {false, true}) {
    EnvOptions o = Options("half_cheetah", Protocol::kGym);
    o.clip_actions = clip;
    Env env(o), ref(Options("half_cheetah", Protocol::kGym));
    env.Reset(5);
    ref.Reset(5);
    const double x0 = env.data()->qpos[0];
    const StepResult r = env.Step(std::vector<double>(6, 3.0));
    ref.Step(std::vector<double>(6, 1.0));
    EXPECT_EQ(env.data()->qpos[0], ref.data()->qpos[0]);  // same physics either way
    const double fwd = (env.data()->qpos[0] - x0) / env.timing().dt_s;
    EXPECT_NEAR(r.reward, fwd - 0.1 * 6 * (clip ? 1.0 : 9.0), 1e-9);
  }
}

}  // namespace
}  // namespace copycat::sim::testing
