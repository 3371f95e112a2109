// Training windows from demonstrations: [o_{t-H+1}, ..., o_t] (oldest first) with a_t and
// a_{t-1}, never crossing an episode boundary; splits by trajectory; per-dimension
// normalisation statistics.
#pragma once

#include <cstdint>
#include <vector>

#include "copycat/data/demonstrations.h"
#include "copycat/nn/types.h"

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

}  // namespace copycat::data
