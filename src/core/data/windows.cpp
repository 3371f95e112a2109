#include "copycat/data/windows.h"

#include <algorithm>
#include <cmath>
#include <numeric>

#include "copycat/common/check.h"
#include "copycat/common/rng.h"

namespace copycat::data {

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
  std::vector<int> order(n);
  std::iota(order.begin(), order.end(), 0);
  Rng rng(seed);
  for (int i = n - 1; i > 0; --i) std::swap(order[i], order[rng.Below(static_cast<uint64_t>(i) + 1)]);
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

}  // namespace copycat::data
