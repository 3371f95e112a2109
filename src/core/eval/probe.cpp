#include "copycat/eval/probe.h"

#include <cmath>

#include "copycat/common/check.h"
#include "copycat/common/rng.h"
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

// The probe's split of `demos`, checked against the policy (`what` names the caller).
data::Split CheckedSplit(const il::Policy& policy, const data::DemoSet& demos, double test_fraction,
                         uint64_t split_seed, const char* what) {
  const il::PolicyInfo& info = policy.info();
  COPYCAT_CHECK_ARG(demos.episodes.size() >= 2, what, ": needs at least 2 demonstration episodes (one ",
                    "held out), got ", demos.episodes.size());
  COPYCAT_CHECK_ARG(
      demos.episodes[0].positions.rows() == info.obs_dim && demos.episodes[0].actions.rows() == info.act_dim,
      what, ": demonstrations (", demos.episodes[0].positions.rows(), " obs, ",
      demos.episodes[0].actions.rows(), " act) do not fit the policy (", info.obs_dim, " obs, ", info.act_dim,
      " act)");
  return data::SplitByTrajectory(static_cast<int>(demos.episodes.size()), test_fraction, split_seed);
}

}  // namespace

ProbeResult ProbeAdversary(il::Policy& policy, const data::DemoSet& demos, double test_fraction,
                           uint64_t split_seed, const nn::RegressorOptions& options, bool standardize_embedding) {
  const il::PolicyInfo& info = policy.info();
  const data::Split split = CheckedSplit(policy, demos, test_fraction, split_seed, "adversary probe");
  const data::Windows train = data::MakeWindows(demos, split.train, info.history);
  const data::Windows test = data::MakeWindows(demos, split.test, info.history);
  ProbeResult r;
  r.train_windows = train.size();
  r.test_windows = test.size();
  nn::Mat x = EmbeddingAndAction(policy, train), tx = EmbeddingAndAction(policy, test);
  if (standardize_embedding) StandardizeTopRows(x.rows() - train.act.rows(), &x, &tx);
  nn::Mat fitted;
  r.prev_from_embedding_and_action =
      nn::FitRegressorTestMse(x, train.prev_act, tx, test.prev_act, options, &x, &fitted);
  r.prev_from_embedding_and_action_train = nn::SquaredErrorLoss(fitted, train.prev_act);
  r.prev_from_action = nn::FitRegressorTestMse(train.act, train.prev_act, test.act, test.prev_act, options);
  r.test_bc = nn::SquaredErrorLoss(policy.Act(test.obs), test.act);
  return r;
}

HistoryAblation AblateHistory(il::Policy& policy, const data::DemoSet& demos, double test_fraction,
                              uint64_t split_seed, int draws, uint64_t seed) {
  const il::PolicyInfo& info = policy.info();
  COPYCAT_CHECK_ARG(info.history >= 2, "history ablation: the policy sees no older observations (history ",
                    info.history, ")");
  COPYCAT_CHECK_ARG(draws >= 1, "history ablation: draws is ", draws, "; expected >= 1");
  const data::Split split = CheckedSplit(policy, demos, test_fraction, split_seed, "history ablation");
  const data::Windows test = data::MakeWindows(demos, split.test, info.history);
  const Eigen::Index older = static_cast<Eigen::Index>(info.obs_dim) * (info.history - 1);
  const nn::Mat& mean = policy.normalizer().mean;
  HistoryAblation r;
  r.test_windows = test.size();
  r.as_served = nn::SquaredErrorLoss(policy.Act(test.obs), test.act);
  nn::Mat x = test.obs;
  x.topRows(older).colwise() = mean.topRows(older).col(0);
  r.older_at_mean = nn::SquaredErrorLoss(policy.Act(x), test.act);
  const double p = policy.model().options().input_dropout;
  if (p > 0) {
    // In normalised units the training mask scales by m / (1 - p), m ~ Bernoulli(1 - p); the
    // normalizer is affine, so in raw units that is mean + (x - mean) m / (1 - p).
    Rng rng(seed);
    const double keep = 1.0 - p;
    nn::Mat sum = nn::Mat::Zero(test.act.rows(), test.size());
    double per_draw = 0;
    for (int d = 0; d < draws; ++d) {
      x = test.obs;
      for (Eigen::Index j = 0; j < x.cols(); ++j) {
        for (Eigen::Index i = 0; i < older; ++i) {
          const double scale = rng.Uniform01() < keep ? 1.0 / keep : 0.0;
          x(i, j) = static_cast<nn::Scalar>(mean(i, 0) + (x(i, j) - mean(i, 0)) * scale);
        }
      }
      const nn::Mat& a = policy.Act(x);
      per_draw += nn::SquaredErrorLoss(a, test.act) / draws;
      sum += a / static_cast<nn::Scalar>(draws);
    }
    r.draws = draws;
    r.dropout_per_draw = per_draw;
    r.dropout_mc_average = nn::SquaredErrorLoss(sum, test.act);
  }
  return r;
}

}  // namespace copycat::eval
