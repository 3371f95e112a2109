#include "copycat/rl/trpo.h"

#include <gtest/gtest.h>

#include <Eigen/Cholesky>
#include <cmath>
#include <cstdio>

#include <fstream>
#include <string>

#include "copycat/common/check.h"
#include "copycat/nn/loss.h"
#include "copycat/rl/import_expert.h"
#include "copycat/nn/random.h"

namespace copycat::rl {
namespace {

TEST(ConjugateGradient, SolvesARandomSpdSystem) {
  Rng rng(1);
  const int n = 30;
  Eigen::MatrixXd m(n, n);
  for (int i = 0; i < n * n; ++i) m.data()[i] = rng.Uniform(-1, 1);
  const Eigen::MatrixXd a = m * m.transpose() + 0.5 * Eigen::MatrixXd::Identity(n, n);
  Eigen::VectorXd b(n);
  for (int i = 0; i < n; ++i) b[i] = rng.Uniform(-1, 1);
  const Eigen::VectorXd x =
      ConjugateGradient([&](const Eigen::VectorXd& v) { return Eigen::VectorXd(a * v); }, b, 200, 1e-24);
  EXPECT_LT((a * x - b).norm(), 1e-6 * b.norm());
  // In exact arithmetic CG finishes in n steps.
  const Eigen::VectorXd x_n =
      ConjugateGradient([&](const Eigen::VectorXd& v) { return Eigen::VectorXd(a * v); }, b, n + 5, 1e-24);
  EXPECT_LT((x_n - a.ldlt().solve(b)).norm(), 1e-5);
}

TEST(Gae, MatchesAHandComputedExample) {
  // Two episodes in one segment: steps 0-1 end terminally, step 2 is cut by the segment end.
  const std::vector<double> r = {1, 2, 3}, v = {0.5, 1.0, 2.0}, nv = {1.0, 99.0, 4.0};
  const std::vector<char> term = {0, 1, 0}, end = {0, 1, 0};
  std::vector<double> adv, ret;
  const double g = 0.9, l = 0.8;
  ComputeGae(r, v, nv, term, end, g, l, &adv, &ret);
  const double d1 = 2 + 0 - 1.0;        // terminal: no bootstrap
  const double d0 = 1 + g * 1.0 - 0.5;  // bootstraps V(s1) = 1
  const double d2 = 3 + g * 4.0 - 2.0;  // segment end: bootstraps V(s3) = 4
  EXPECT_NEAR(adv[1], d1, 1e-12);
  EXPECT_NEAR(adv[0], d0 + g * l * d1, 1e-12);
  EXPECT_NEAR(adv[2], d2, 1e-12);
  EXPECT_NEAR(ret[0], adv[0] + 0.5, 1e-12);
}

// A linear-Gaussian problem: 1-layer (linear) mean, advantages favour actions along +x.
TEST(TrpoStep, KeepsKlBelowTheLimitAndImprovesTheSurrogate) {
  PolicyNetOptions po;
  po.hidden = {4};
  auto make_policy = [&] {
    Rng init(3);
    return std::make_unique<GaussianPolicy>(3, 2, po, init);
  };
  Rng rng(4);
  auto pi_ptr = make_policy();
  GaussianPolicy& pi = *pi_ptr;
  const int n = 512;
  nn::Mat obs(3, n), act(2, n), logp;
  for (int i = 0; i < obs.size(); ++i) obs.data()[i] = static_cast<float>(rng.Normal());
  const nn::Mat mu = pi.Mean(obs);
  nn::Mat eps(2, n);
  nn::FillNormal(rng, &eps);
  act = mu + (eps.array().colwise() * pi.log_std().col(0).array().exp()).matrix();
  nn::GaussianLogLikelihood(mu, pi.log_std(), act, &logp);
  Eigen::VectorXd adv(n);
  for (int j = 0; j < n; ++j) adv[j] = act(0, j) - mu(0, j) + 0.3 * obs(1, j) * (act(1, j) - mu(1, j));
  SurrogateBatch batch{&obs, &act, &logp, &adv};
  for (double max_kl : {0.001, 0.01, 0.05}) {
    auto copy_ptr = make_policy();
    GaussianPolicy& copy = *copy_ptr;
    const double before = Surrogate(copy, batch, nullptr);
    const nn::Mat mean_old = copy.Mean(obs), log_std_old = copy.log_std();
    const TrpoStepStats s = TrpoStep(copy, batch, max_kl, 0.01, 20, 15);
    ASSERT_TRUE(s.accepted) << max_kl;
    const double kl = MeanKl(copy, obs, mean_old, log_std_old);
    EXPECT_LE(kl, max_kl);
    EXPECT_GT(kl, 0.2 * max_kl);  // it used a good part of the trust region
    EXPECT_GT(Surrogate(copy, batch, nullptr), before);
    EXPECT_NEAR(s.kl, kl, 1e-6);
  }
}

TEST(FisherVectorProduct, MatchesTheKlCurvature) {
  // v^T F v = d^2/dh^2 KL(pi_old || pi_{old + h v}) at h = 0 ~ 2 KL(h) / h^2.
  Rng rng(5);
  PolicyNetOptions po;
  po.hidden = {8, 8};
  GaussianPolicy pi(4, 2, po, rng);
  nn::Mat obs(4, 64);
  for (int i = 0; i < obs.size(); ++i) obs.data()[i] = static_cast<float>(rng.Normal());
  auto params = pi.Params();
  nn::Vec flat;
  nn::FlattenValues(params, &flat);
  Eigen::VectorXd v(flat.size());
  for (int i = 0; i < v.size(); ++i) v[i] = rng.Normal();
  const double vfv = v.dot(FisherVectorProduct(pi, obs, v, 0.0));
  const nn::Mat mean_old = pi.Mean(obs), log_std_old = pi.log_std();
  const double h = 1e-2;
  nn::SetValues(params, (flat.cast<double>() + h * v).cast<nn::Scalar>());
  const double kl = MeanKl(pi, obs, mean_old, log_std_old);
  nn::SetValues(params, flat);
  EXPECT_NEAR(vfv, 2 * kl / (h * h), 0.03 * vfv);
  // Damping adds damping * v.
  const Eigen::VectorXd d = FisherVectorProduct(pi, obs, v, 0.5) - FisherVectorProduct(pi, obs, v, 0.0);
  EXPECT_LT((d - 0.5 * v).norm(), 1e-4 * v.norm());
}

TrpoOptions SmallRun() {
  TrpoOptions o;
  o.env.robot = "hopper";
  o.num_envs = 8;
  o.threads = 2;
  o.steps_per_iteration = 2048;
  o.max_kl = 0.02;
  o.seed = 7;
  return o;
}

TEST(Trpo, AShortRunImprovesTheReturn) {
  Trpo trpo(SmallRun());
  double first = 0, last = 0;
  for (int i = 0; i < 25; ++i) {
    const IterationStats s = trpo.Iterate();
    if (i < 3 && s.episodes > 0) first = std::max(first, s.mean_return);
    if (s.episodes > 0) last = s.mean_return;
  }
  EXPECT_GT(last, first + 100) << first << " -> " << last;
}

TEST(Trpo, ResumedRunEqualsUninterruptedRun) {
  auto flat = [](Trpo& t) {
    nn::Vec v;
    nn::FlattenValues(t.policy().Params(), &v);
    return v;
  };
  Trpo straight(SmallRun());
  for (int i = 0; i < 4; ++i) straight.Iterate();

  const std::string path = ::testing::TempDir() + "/trpo_state.ckpt";
  {
    Trpo first(SmallRun());
    first.Iterate();
    first.Iterate();
    first.SaveCheckpoint(path);
  }
  std::unique_ptr<Trpo> resumed = Trpo::Resume(path);
  EXPECT_EQ(resumed->iteration(), 2);
  const IterationStats a = resumed->Iterate();
  resumed->Iterate();
  EXPECT_EQ(flat(*resumed), flat(straight));
  EXPECT_EQ(resumed->env_steps(), straight.env_steps());
  (void)a;
  std::remove(path.c_str());
}

TEST(Trpo, ExpertRoundTripActsTheSame) {
  Trpo trpo(SmallRun());
  trpo.Iterate();
  const std::string path = ::testing::TempDir() + "/expert.ckpt";
  trpo.SaveExpert(path);
  auto expert = Expert::Load(path);
  EXPECT_EQ(expert->robot(), "hopper");
  std::vector<double> obs(11, 0.1), a(3), b(3);
  expert->Act(obs.data(), a.data());
  trpo.policy().ActDeterministic(obs.data(), b.data());
  EXPECT_EQ(a, b);
  EXPECT_EQ(expert->checksum().size(), 16u);
  // A new run initialised from the expert acts like it.
  TrpoOptions other = SmallRun();
  other.seed = 99;
  Trpo fine(other);
  fine.InitPolicyFrom(path);
  std::vector<double> c(3);
  fine.policy().ActDeterministic(obs.data(), c.data());
  EXPECT_EQ(a, c);
  std::remove(path.c_str());
}

// A CS294-style expert for hopper (11 inputs, 3 actions) with one hidden layer of 2 tanh
// units, written as the YAML that scripts/import_cs294_experts.py makes.
std::string TinyCs294Yaml(int out_units = 3) {
  std::string w0, w1;
  for (int i = 0; i < 11 * 2; ++i) w0 += (i ? ", " : "") + std::to_string(0.01 * (i % 7) - 0.02);
  for (int i = 0; i < 2 * out_units; ++i) w1 += (i ? ", " : "") + std::to_string(0.5 - 0.25 * i);
  std::string mean, std;
  for (int i = 0; i < 11; ++i) {
    mean += (i ? ", " : "") + std::to_string(0.1 * i);
    std += (i ? ", " : "") + std::string(i == 3 ? "0" : "2");
  }
  return "robot: hopper\nsource: test\nactivation: tanh\nobs_mean: [" + mean + "]\nobs_std: [" + std +
         "]\nlog_std: [-1, -1, -1]\nlayers:\n  - {in: 11, out: 2, W: [" + w0 + "], b: [0.1, -0.1]}\n" +
         "  - {in: 2, out: " + std::to_string(out_units) + ", W: [" + w1 + "], b: [0, 0.5, 1]}\n";
}

TEST(ImportExpert, ActsAsTheCs294NetworkWithItsStandardizer) {
  const std::string yaml = ::testing::TempDir() + "/tiny_cs294.yaml", ckpt = ::testing::TempDir() + "/tiny_cs294.ckpt";
  std::ofstream(yaml) << TinyCs294Yaml();
  ImportCs294Expert(yaml, ckpt);
  auto expert = Expert::Load(ckpt);
  EXPECT_EQ(expert->robot(), "hopper");
  double obs[11], act[3];
  for (int i = 0; i < 11; ++i) obs[i] = 0.3 * i - 1;
  expert->Act(obs, act);
  // By hand: z = (x - mean) / (std + 1e-6) (no clip: input 3 has std 0), h = tanh(z W0 + b0), a = h W1 + b1.
  double z[11], h[2];
  for (int i = 0; i < 11; ++i) z[i] = (obs[i] - 0.1 * i) / ((i == 3 ? 0.0 : 2.0) + 1e-6);
  for (int c = 0; c < 2; ++c) {
    double u = c == 0 ? 0.1 : -0.1;
    for (int r = 0; r < 11; ++r) u += z[r] * (0.01 * ((r * 2 + c) % 7) - 0.02);
    h[c] = std::tanh(u);
  }
  const double b1[3] = {0, 0.5, 1};
  for (int c = 0; c < 3; ++c) {
    double a = b1[c];
    for (int r = 0; r < 2; ++r) a += h[r] * (0.5 - 0.25 * (r * 3 + c));
    EXPECT_NEAR(act[c], a, 1e-4) << c;
  }
  // A network that does not fit the robot is refused, naming the layer.
  std::ofstream(yaml) << TinyCs294Yaml(4);
  try {
    ImportCs294Expert(yaml, ckpt);
    FAIL() << "a 4-action network was accepted for hopper";
  } catch (const InvalidArgument& e) {
    EXPECT_NE(std::string(e.what()).find("layers[1]"), std::string::npos) << e.what();
  }
  std::remove(yaml.c_str());
  std::remove(ckpt.c_str());
}

TEST(EnvState, SaveAndRestoreContinueBitForBit) {
  for (const std::string robot : {"hopper", "ant", "reacher"}) {
    sim::EnvOptions o;
    o.robot = robot;
    sim::Env a(o), b(o);
    a.Reset(3);
    Rng rng(1);
    std::vector<double> act(a.action_dim());
    for (int t = 0; t < 50; ++t) {
      for (double& x : act) x = rng.Uniform(-1, 1);
      a.Step(act);
    }
    b.RestoreState(a.SaveState());
    for (int t = 0; t < 100; ++t) {
      for (double& x : act) x = rng.Uniform(-1, 1);
      if (a.episode_done()) {
        a.Reset();
        b.Reset();
      }
      const sim::StepResult ra = a.Step(act), rb = b.Step(act);
      ASSERT_EQ(ra.reward, rb.reward) << robot << " step " << t;
      ASSERT_EQ(a.Observe(sim::ObsMode::kFull), b.Observe(sim::ObsMode::kFull)) << robot;
    }
  }
}

}  // namespace
}  // namespace copycat::rl
