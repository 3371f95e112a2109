// The adversary probe of the paper's Table 3 and the test loss of its Tables 5 and 7: how
// much a trained policy's embedding e_t still tells about the previous action. A fresh
// regressor (eval/regressor.h) learns a_{t-1} from [e_t, a_t] on the windows of the
// policy's training trajectories and is scored on its held-out trajectories (the trainer's
// split by trajectory with the given test fraction and seed); the same for a_t alone (the
// bound: no excess information). High MSE from [e_t, a_t] = little copycat information in
// e_t, provided the probe fits: its error on its own training windows is reported too. A
// test error above the a_t-only bound means the probe failed, not that e_t lacks the
// information: it overfitted if its training error is far below the test error (Reacher), and
// it underfitted if its training error is above the bound too (TCA's large raw embedding on
// Hopper; standardize_embedding below).
#pragma once

#include <cmath>

#include "copycat/data/demonstrations.h"
#include "copycat/nn/regressor.h"
#include "copycat/il/policy.h"

namespace copycat::eval {

struct ProbeResult {
  double prev_from_embedding_and_action = 0;        // test MSE of a_{t-1} from [e_t, a_t]
  double prev_from_embedding_and_action_train = 0;  // the same probe on its training windows
  double prev_from_action = 0;                      // test MSE of a_{t-1} from a_t alone
  double test_bc = 0;                               // test MSE of the policy's a_t
  int train_windows = 0, test_windows = 0;
};

// The share of trajectories the grids' probe holds out (experiment cells, `copycat evaluate --probe`).
constexpr double kProbeTestFraction = 0.2;

// standardize_embedding: each embedding dimension is shifted and scaled by the training
// windows' mean and std before the probe sees it (a_t is left raw, as in the bound's probe).
// The grids' probe takes the raw embedding; an embedding whose scale swamps a_t's (TCA's,
// docs/results.md §4) makes that probe underfit, and standardising makes the probe invariant
// to the embedding's scale and offset per dimension.
// Throws InvalidArgument if the demonstrations do not fit the policy or leave no held-out
// trajectory (fewer than 2 episodes).
ProbeResult ProbeAdversary(il::Policy& policy, const data::DemoSet& demos, double test_fraction,
                           uint64_t split_seed, const nn::RegressorOptions& options,
                           bool standardize_embedding = false);

// How much a policy's a_t rests on its older observations (all of the window but o_t), on the
// held-out windows of the probe's split: its test BC loss as served (= ProbeResult::test_bc),
// with the older observations at the normalizer's mean (normalised 0: the input BC-SO sees), and,
// for a policy trained with input dropout on them (Dropout-BC), with `draws` dropout masks of
// its training rate applied to them as in training, the loss of each draw's a_t averaged over
// draws and the loss of the a_t averaged over draws (Monte-Carlo dropout). Served, such a
// policy sees every older observation at once, unscaled, which training never showed it.
struct HistoryAblation {
  double as_served = 0;
  double older_at_mean = 0;
  double dropout_per_draw = std::nan("");    // NaN without input dropout
  double dropout_mc_average = std::nan("");  // NaN without input dropout
  int draws = 0, test_windows = 0;
};
// Throws InvalidArgument as ProbeAdversary does, and for a policy without older observations
// (history 1) or draws < 1.
HistoryAblation AblateHistory(il::Policy& policy, const data::DemoSet& demos, double test_fraction,
                              uint64_t split_seed, int draws, uint64_t seed);

}  // namespace copycat::eval
