#include "copycat/data/windows.h"

#include <algorithm>
#include <cmath>
#include <numeric>

#include "copycat/common/check.h"
#include "copycat/common/rng.h"

namespace copycat::data {

namespace {
std::vector<int> Permutation(int n, uint64_t seed) {
  std::vector<int> order(n);
  std::iota(order.begin(), order.end(), 0);
  Rng rng(seed);
  for (int i = n - 1; i > 0; --i) std::swap(order[i], order[rng.Below(static_cast<uint64_t>(i) + 1)]);
  return order;
}
}  // namespace

Windows MakeWindows(const DemoSet& set, const std::vector<int>& episodes, int history) {
  COPYCAT_CHECK_ARG(history >= 1, "windows: history is ", history, "; expected >= 1");
  COPYCAT_CHECK_ARG(!set.episodes.empty(), "windows: the demonstration set has no episodes");
  const int od = static_cast<int>(set.episodes[0].positions.rows());
  const int ad = static_cast<int>(set.episodes[0].actions.rows());
  const int first = std::max(history - 1, 1);
  int n = 0;
  for (int e : episodes) {
    COPYCAT_CHECK_ARG(e >= 0 && e < static_cast<int>(set.episodes.size()), "windows: episode ", e,
                      " out of range");
    n += std::max(0, set.episodes[e].length() - first);
  }
  Windows w;
  w.obs.resize(history * od, n);
  w.act.resize(ad, n);
  w.prev_act.resize(ad, n);
  w.episode.reserve(n);
  w.step.reserve(n);
  int k = 0;
  for (int e : episodes) {
    const Episode& ep = set.episodes[e];
    for (int t = first; t < ep.length(); ++t, ++k) {
      for (int h = 0; h < history; ++h) {
        w.obs.block(h * od, k, od, 1) = ep.positions.col(t - history + 1 + h).cast<nn::Scalar>();
      }
      w.act.col(k) = ep.actions.col(t).cast<nn::Scalar>();
      w.prev_act.col(k) = ep.actions.col(t - 1).cast<nn::Scalar>();
      w.episode.push_back(e);
      w.step.push_back(t);
    }
  }
  return w;
}

Split SplitByTrajectory(int n, double test_fraction, uint64_t seed) {
  COPYCAT_CHECK_ARG(test_fraction >= 0 && test_fraction < 1, "split: test_fraction is ", test_fraction,
                    "; expected in [0, 1)");
  const std::vector<int> order = Permutation(n, seed);
  int n_test = static_cast<int>(std::lround(test_fraction * n));
  if (test_fraction > 0 && n >= 2) n_test = std::clamp(n_test, 1, n - 1);
  Split s;
  s.test.assign(order.begin(), order.begin() + n_test);
  s.train.assign(order.begin() + n_test, order.end());
  std::sort(s.test.begin(), s.test.end());
  std::sort(s.train.begin(), s.train.end());
  return s;
}

void RowStatistics(const nn::Mat& x, nn::Mat* mean, nn::Mat* std) {
  const Eigen::Index d = x.rows();
  mean->resize(d, 1);
  std->resize(d, 1);
  for (Eigen::Index i = 0; i < d; ++i) {
    const double m = x.row(i).cast<double>().mean();
    const double v = (x.row(i).cast<double>().array() - m).square().mean();
    (*mean)(i, 0) = static_cast<nn::Scalar>(m);
    (*std)(i, 0) = static_cast<nn::Scalar>(v > 1e-12 ? std::sqrt(v) : 1.0);
  }
}

Windows SelectWindows(const Windows& w, const std::vector<int>& columns) {
  Windows out;
  const auto n = static_cast<Eigen::Index>(columns.size());
  out.obs.resize(w.obs.rows(), n);
  out.act.resize(w.act.rows(), n);
  out.prev_act.resize(w.prev_act.rows(), n);
  out.episode.reserve(columns.size());
  out.step.reserve(columns.size());
  for (Eigen::Index k = 0; k < n; ++k) {
    const int c = columns[static_cast<size_t>(k)];
    COPYCAT_CHECK_ARG(c >= 0 && c < w.size(), "windows: column ", c, " out of range (", w.size(), " windows)");
    out.obs.col(k) = w.obs.col(c);
    out.act.col(k) = w.act.col(c);
    out.prev_act.col(k) = w.prev_act.col(c);
    out.episode.push_back(w.episode[c]);
    out.step.push_back(w.step[c]);
  }
  return out;
}

void SplitWindows(const Windows& all, int n_train, int n_test, uint64_t seed, Windows* train, Windows* test) {
  COPYCAT_CHECK_ARG(n_train >= 1 && n_test >= 0, "window split: ", n_train, " training and ", n_test,
                    " test windows; expected >= 1 and >= 0");
  COPYCAT_CHECK_ARG(static_cast<int64_t>(n_train) + n_test <= all.size(), "window split: ", n_train,
                    " training + ", n_test, " test windows asked for, but the demonstrations hold only ",
                    all.size(), " windows (record more)");
  const std::vector<int> order = Permutation(all.size(), seed);
  *train = SelectWindows(all, std::vector<int>(order.begin(), order.begin() + n_train));
  *test = SelectWindows(all, std::vector<int>(order.begin() + n_train, order.begin() + n_train + n_test));
}

int SampleLength(int history) { return std::max(history, 2); }

DemoSet WindowSamples(const DemoSet& set, const Windows& windows, int history) {
  const int len = SampleLength(history);
  DemoSet out;
  out.env = set.env;
  out.seed = set.seed;
  out.expert_checksum = set.expert_checksum;
  out.expert_path = set.expert_path;
  out.episodes.reserve(static_cast<size_t>(windows.size()));
  for (int k = 0; k < windows.size(); ++k) {
    const int e = windows.episode[static_cast<size_t>(k)], t = windows.step[static_cast<size_t>(k)];
    COPYCAT_CHECK_ARG(e >= 0 && e < static_cast<int>(set.episodes.size()), "windows: window ", k,
                      " comes from episode ", e, ", which the set does not have");
    const Episode& src = set.episodes[static_cast<size_t>(e)];
    COPYCAT_CHECK_ARG(t >= len - 1 && t < src.length(), "windows: window ", k, " ends at step ", t,
                      " of episode ", e, "; expected ", len - 1, "..", src.length() - 1);
    Episode ep;
    const int from = t - len + 1;
    ep.positions = src.positions.middleCols(from, len);
    ep.full = src.full.middleCols(from, len);
    ep.actions = src.actions.middleCols(from, len);
    ep.rewards = src.rewards.segment(from, len);
    out.episodes.push_back(std::move(ep));
  }
  return out;
}

void ScalarStatistics(const nn::Mat& x, int sample, uint64_t seed, nn::Mat* mean, nn::Mat* std) {
  COPYCAT_CHECK_ARG(x.cols() >= 1 && sample >= 1, "scalar statistics: need at least one column");
  std::vector<int> cols = Permutation(static_cast<int>(x.cols()), seed);
  cols.resize(std::min<size_t>(cols.size(), static_cast<size_t>(sample)));
  double sum = 0, sum_sq = 0;
  for (int c : cols) {
    for (Eigen::Index i = 0; i < x.rows(); ++i) {
      const double v = x(i, c);
      sum += v;
      sum_sq += v * v;
    }
  }
  const double n = static_cast<double>(cols.size()) * static_cast<double>(x.rows());
  const double m = sum / n;
  const double var = std::max(0.0, sum_sq / n - m * m);
  mean->setConstant(x.rows(), 1, static_cast<nn::Scalar>(m));
  std->setConstant(x.rows(), 1, static_cast<nn::Scalar>(var > 1e-12 ? std::sqrt(var) : 1.0));
}

}  // namespace copycat::data
