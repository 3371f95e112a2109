#include "copycat/il/ccil.h"

#include <Eigen/Cholesky>
#include <cmath>

#include "copycat/common/check.h"
#include "copycat/common/progress.h"
#include "copycat/il/methods.h"
#include "copycat/il/policy.h"
#include "copycat/il/trainer.h"
#include "copycat/sim/robot_file.h"
#include "copycat/sim/rollout.h"

namespace copycat::il {

void CcilOptions::Validate() const {
  COPYCAT_CHECK_ARG(episodes >= 1, "ccil.episodes is ", episodes, "; expected >= 1");
  COPYCAT_CHECK_ARG(temperature > 0, "ccil.temperature is ", temperature, "; expected > 0");
  COPYCAT_CHECK_ARG(ridge_alpha >= 0, "ccil.ridge_alpha is ", ridge_alpha, "; expected >= 0");
}

void CheckCcilRobot(const std::string& robot, const CcilOptions& o) {
  if (o.allow_any_robot || (robot != "ant" && robot != "humanoid")) return;
  throw InvalidArgument(StrCat(
      "ccil: not run on ", robot,
      ": the FCA paper left CCIL out on Ant and Humanoid because of their high-dimensional observations (a "
      "mask "
      "over ",
      robot == "ant" ? 26 : 44,
      " window dimensions for 100 intervention episodes); set train.ccil.allow_any_robot to run it anyway"));
}

void RidgeFit(const Eigen::MatrixXd& x, const Eigen::VectorXd& y, double alpha, Eigen::VectorXd* w,
              double* b) {
  COPYCAT_CHECK_ARG(x.rows() == y.size() && x.rows() >= 1, "ridge: ", x.rows(), " samples of X, ", y.size(),
                    " of y");
  const Eigen::RowVectorXd x_mean = x.colwise().mean();
  const double y_mean = y.mean();
  const Eigen::MatrixXd xc = x.rowwise() - x_mean;
  Eigen::MatrixXd a = xc.transpose() * xc;
  a.diagonal().array() += alpha;
  // alpha = 0 with a constant column would be singular: LDLT's least-squares-like solve copes.
  *w = a.ldlt().solve(xc.transpose() * (y.array() - y_mean).matrix());
  *b = y_mean - x_mean.dot(*w);
}

Eigen::VectorXd SampleMask(const Eigen::VectorXd& w, double temperature, Rng& rng) {
  Eigen::VectorXd g(w.size());
  for (Eigen::Index j = 0; j < w.size(); ++j) {
    const double p = 1.0 / (1.0 + std::exp(-w(j) / temperature));
    g(j) = rng.Uniform01() < p ? 1.0 : 0.0;
  }
  return g;
}

CcilResult RunCcilIntervention(Policy& policy, const sim::EnvOptions& env, const CcilOptions& o,
                               uint64_t seed, Progress* progress) {
  o.Validate();
  COPYCAT_CHECK_ARG(policy.model().options().graph_mask, "ccil: the policy (method ", policy.info().method,
                    ") has no graph mask; train it with method ccil");
  CheckCcilRobot(env.robot, o);
  const int d = policy.info().input_dim();
  CcilResult r;
  r.w.setZero(d);
  Rng rng(MixSeed(seed, uint64_t{1} << 20));
  Eigen::MatrixXd masks(0, d);
  Eigen::VectorXd returns(0);
  for (int k = 0; k < o.episodes; ++k) {
    const Eigen::VectorXd g = SampleMask(r.w, o.temperature, rng);
    policy.model().SetGraphMask(g.cast<nn::Scalar>());
    const std::vector<sim::EpisodeResult> episode = sim::RunEpisodes(
        env, 1, MixSeed(seed, static_cast<uint64_t>(k)), 1, [&] { return MakePolicyActor(policy); });
    r.masks.push_back(g);
    r.returns.push_back(episode[0].episode_return);
    ++r.episodes;
    masks.conservativeResize(k + 1, d);
    masks.row(k) = g.transpose();
    returns.conservativeResize(k + 1);
    returns(k) = episode[0].episode_return;
    RidgeFit(masks, returns, o.ridge_alpha, &r.w, &r.intercept);
    if (progress != nullptr) progress->Add(1);
  }
  r.mask = (r.w.array() > 0).cast<double>();
  policy.model().SetGraphMask(r.mask.cast<nn::Scalar>());
  return r;
}

CcilResult InterveneOnTrainedPolicy(const std::vector<std::string>& kept, const sim::EnvOptions& env,
                                    const CcilOptions& options, uint64_t seed, Progress* progress) {
  COPYCAT_CHECK_ARG(!kept.empty(), "ccil: no trained checkpoint to intervene on");
  std::unique_ptr<Policy> policy = Policy::Load(kept.back());
  sim::EnvOptions e = env;
  e.clip_actions = true;  // as evaluation
  const CcilResult r = RunCcilIntervention(*policy, e, options, MixSeed(seed, 0xCC11), progress);
  ApplyCcilMask(kept, r.mask);
  return r;
}

void ApplyCcilMask(const std::vector<std::string>& paths, const Eigen::VectorXd& mask) {
  for (const std::string& path : paths) {
    const nn::Checkpoint c = nn::Checkpoint::Load(path);
    std::unique_ptr<Policy> p = Policy::FromCheckpoint(c);
    p->model().SetGraphMask(mask.cast<nn::Scalar>());
    nn::Checkpoint out = p->ToCheckpoint();
    out.metadata = c.metadata;  // the run's provenance, as it was
    out.Save(path);
  }
}

namespace {
class CcilHooks : public MethodHooks {
 public:
  CcilHooks(const CcilOptions& options, uint64_t seed) : options_(options), seed_(seed) {}
  void Check(const data::DemoSet& demos) override {
    CheckCcilRobot(demos.env.robot, options_);
    // The intervention scores its masks by the environment's return: a robot file needs a task.
    COPYCAT_CHECK_ARG(demos.env.robot_file.empty() || sim::LoadRobotFile(demos.env.robot_file).has_task(),
                      "ccil: its intervention scores masks by the environment's return, and robot file '",
                      demos.env.robot_file,
                      "' has no task (reward); add robot.task, or train a method that needs no reward");
  }
  void Finish(const data::DemoSet& demos, Policy& policy, TrainResult* result) override {
    result->ccil = InterveneOnTrainedPolicy(result->kept, demos.env, options_, seed_);
    result->env_episodes = result->ccil.episodes;
    policy.model().SetGraphMask(result->ccil.mask.cast<nn::Scalar>());
  }

 private:
  CcilOptions options_;
  uint64_t seed_;
};
}  // namespace

std::unique_ptr<MethodHooks> MakeCcilHooks(const CcilOptions& options, uint64_t seed) {
  return std::make_unique<CcilHooks>(options, seed);
}

namespace {
// BC on the graph-parameterised input, then the intervention.
const bool kRegistered = RegisterMethod(
    {"ccil", MethodFamily::kSuccessor,
     [](FcaOptions* o) {
       WithoutBottleneckOrAdversary(o);
       o->graph_mask = true;
     },
     [](const TrainOptions& o) { return MakeCcilHooks(o.ccil, o.seed); },
     [](const std::string& robot, const TrainOptions& o) { CheckCcilRobot(robot, o.ccil); }});
}  // namespace

}  // namespace copycat::il
