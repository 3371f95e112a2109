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

}  // namespace copycat::eval
