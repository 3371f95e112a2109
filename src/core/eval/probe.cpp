#include "copycat/eval/probe.h"

#include <cmath>

#include "copycat/common/check.h"
#include "copycat/data/windows.h"
#include "copycat/nn/loss.h"

namespace copycat::eval {
namespace {

// [e_t; a_t] for every window (e_t in evaluation mode).
nn::Mat EmbeddingAndAction(il::Policy& policy, const data::Windows& w) {
  nn::Mat x;
  policy.normalizer().Apply(w.obs, &x);
  const nn::Mat& e = policy.model().Embed(x);
  nn::Mat out(e.rows() + w.act.rows(), w.size());
  out.topRows(e.rows()) = e;
  out.bottomRows(w.act.rows()) = w.act;
  return out;
}

// Standardises the first `rows` rows of x and tx by x's mean and std per row (a constant
// row is only centred).
void StandardizeTopRows(Eigen::Index rows, nn::Mat* x, nn::Mat* tx) {
  const Eigen::Index n = x->cols();
  for (Eigen::Index i = 0; i < rows; ++i) {
    const double mean = x->row(i).cast<double>().sum() / static_cast<double>(n);
    const double var = (x->row(i).cast<double>().array() - mean).square().sum() / static_cast<double>(n);
    const double inv = var > 0 ? 1.0 / std::sqrt(var) : 1.0;
    x->row(i) = ((x->row(i).cast<double>().array() - mean) * inv).cast<nn::Scalar>().matrix();
    tx->row(i) = ((tx->row(i).cast<double>().array() - mean) * inv).cast<nn::Scalar>().matrix();
  }
}

}  // namespace

ProbeResult ProbeAdversary(il::Policy& policy, const data::DemoSet& demos, double test_fraction,
                           uint64_t split_seed, const RegressorOptions& options, bool standardize_embedding) {
  const il::PolicyInfo& info = policy.info();
  COPYCAT_CHECK_ARG(demos.episodes.size() >= 2,
                    "adversary probe: needs at least 2 demonstration episodes (one ", "held out), got ",
                    demos.episodes.size());
  COPYCAT_CHECK_ARG(
      demos.episodes[0].positions.rows() == info.obs_dim && demos.episodes[0].actions.rows() == info.act_dim,
      "adversary probe: demonstrations (", demos.episodes[0].positions.rows(), " obs, ",
      demos.episodes[0].actions.rows(), " act) do not fit the policy (", info.obs_dim, " obs, ", info.act_dim,
      " act)");
  const data::Split split =
      data::SplitByTrajectory(static_cast<int>(demos.episodes.size()), test_fraction, split_seed);
  const data::Windows train = data::MakeWindows(demos, split.train, info.history);
  const data::Windows test = data::MakeWindows(demos, split.test, info.history);
  ProbeResult r;
  r.train_windows = train.size();
  r.test_windows = test.size();
  nn::Mat x = EmbeddingAndAction(policy, train), tx = EmbeddingAndAction(policy, test);
  if (standardize_embedding) StandardizeTopRows(x.rows() - train.act.rows(), &x, &tx);
  nn::Mat fitted;
  r.prev_from_embedding_and_action =
      FitRegressorTestMse(x, train.prev_act, tx, test.prev_act, options, &x, &fitted);
  r.prev_from_embedding_and_action_train = nn::SquaredErrorLoss(fitted, train.prev_act);
  r.prev_from_action = FitRegressorTestMse(train.act, train.prev_act, test.act, test.prev_act, options);
  r.test_bc = nn::SquaredErrorLoss(policy.Act(test.obs), test.act);
  return r;
}

}  // namespace copycat::eval
