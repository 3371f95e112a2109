// Training windows from demonstrations: [o_{t-H+1}, ..., o_t] (oldest first) with a_t and
// a_{t-1}, never crossing an episode boundary; splits by trajectory; per-dimension
// normalisation statistics.
#pragma once

#include <cstdint>
#include <vector>

#include "copycat/common/options.h"
#include "copycat/data/demonstrations.h"
#include "copycat/nn/types.h"

namespace copycat::data {

// How demonstrations become training and test windows:
//   trajectory: whole episodes go to one side (SplitByTrajectory), every window is used;
//   window:     the authors' code: one seeded permutation of all windows, the first ones for
//               training and the next ones for testing (SplitWindows).
enum class DataSplit { kTrajectory, kWindow };
// Input normalisation: per dimension of the window, or one scalar mean and std over every
// element of a random batch of 640 training windows (the authors' code).
enum class InputNorm { kPerDimension, kScalar };

}  // namespace copycat::data

namespace copycat {
template <>
struct EnumNames<data::DataSplit> {
  static constexpr std::pair<data::DataSplit, const char*> kValues[] = {{data::DataSplit::kTrajectory, "trajectory"},
                                                                        {data::DataSplit::kWindow, "window"}};
};
template <>
struct EnumNames<data::InputNorm> {
  static constexpr std::pair<data::InputNorm, const char*> kValues[] = {
      {data::InputNorm::kPerDimension, "per_dimension"}, {data::InputNorm::kScalar, "scalar"}};
};
}  // namespace copycat

namespace copycat::data {

struct Windows {
  nn::Mat obs;               // (history * obs_dim) x N
  nn::Mat act;               // act_dim x N: a_t
  nn::Mat prev_act;          // act_dim x N: a_{t-1}
  std::vector<int> episode;  // source episode of each window
  std::vector<int> step;     // t of each window
  int size() const { return static_cast<int>(obs.cols()); }
};

// Windows of the given episodes; step t is used when t >= max(history - 1, 1) (a full
// history and a previous action inside the same episode).
Windows MakeWindows(const DemoSet& set, const std::vector<int>& episodes, int history);

struct Split {
  std::vector<int> train, test;  // episode indices
};
// Shuffles episode indices with `seed` and puts round(test_fraction * n) of them (at least
// one when n >= 2 and test_fraction > 0) into the test split.
Split SplitByTrajectory(int num_episodes, double test_fraction, uint64_t seed);

// Per-row mean and std of x (std floored at 1e-6; rows that never vary get std 1).
void RowStatistics(const nn::Mat& x, nn::Mat* mean, nn::Mat* std);

// The windows at the given column indices, in that order.
Windows SelectWindows(const Windows& w, const std::vector<int>& columns);

// The authors' split by window: a permutation of all windows seeded with `seed`; the first
// n_train go to `train`, the next n_test to `test`. Throws InvalidArgument (naming the counts)
// if there are fewer than n_train + n_test windows.
void SplitWindows(const Windows& all, int n_train, int n_test, uint64_t seed, Windows* train, Windows* test);

// A one-window sample: the shortest episode that yields exactly one training window for a
// history (MakeWindows' rule), i.e. max(history, 2) steps. DAgger aggregates its data as such
// samples (il/dagger.h).
int SampleLength(int history);
// Each of `windows` (made from `set` for `history`) as a one-window sample: the
// SampleLength(history) steps of its source episode ending at its step, everything the episode
// holds at those steps (positions, full state, actions, rewards) copied. MakeWindows of the
// result gives back `windows`, in the same order.
DemoSet WindowSamples(const DemoSet& set, const Windows& windows, int history);

// One mean and one std over every element of `sample` columns of x drawn at random (seeded;
// all columns if x has fewer), written into every row of mean and std (x.rows() x 1).
void ScalarStatistics(const nn::Mat& x, int sample, uint64_t seed, nn::Mat* mean, nn::Mat* std);

}  // namespace copycat::data
