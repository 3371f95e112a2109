// Action predictability (paper Tables 2 and 4): how well a_t can be predicted from the
// previous actions alone. A fresh MLP (Linear(lags x act, 300)-LeakyReLU(0.2)-Linear(300,
// act)) is trained with Adam on [a_{t-1}, ..., a_{t-lags}] -> a_t (edge-padded at the episode
// start) on 80% of the episodes and scored on the rest: the test squared error (summed over
// action dims, averaged over samples). Low = the actions are a copy of the past.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <vector>

namespace copycat::eval {

struct PredictabilityOptions {
  int lags = 9;
  int hidden = 300;
  int epochs = 300;
  int batch = 512;
  double lr = 1e-3;
  double test_fraction = 0.2;
  uint64_t seed = 0;
};

// episodes[e] is act_dim x T_e. Throws InvalidArgument if fewer than 2 episodes.
double ActionPredictabilityMse(const std::vector<Eigen::MatrixXd>& episodes,
                               const PredictabilityOptions& options);

// The equal-sample form: the same split by episode, then exactly train_samples and
// test_samples samples drawn at random (seeded, without replacement) from each side, so every
// policy and the expert are scored with the same data size and the same regressor budget
// (epochs x train_samples / batch steps). EqualSampleShortfall says how many samples each
// side still lacks (0 and 0: enough).
struct EqualSampleBudget {
  int train_samples = 8000;
  int test_samples = 2000;
};
void EqualSampleShortfall(const std::vector<Eigen::MatrixXd>& episodes, const PredictabilityOptions& options,
                          const EqualSampleBudget& budget, int* train_missing, int* test_missing);
// Throws InvalidArgument (naming the counts) when a side has too few samples.
double ActionPredictabilityEqualSample(const std::vector<Eigen::MatrixXd>& episodes,
                                       const PredictabilityOptions& options, const EqualSampleBudget& budget);

}  // namespace copycat::eval
