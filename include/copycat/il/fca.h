// The paper's model and its offline family: encoder E, decoder F, adversary D, optional
// information bottleneck (FCA = target-conditioned adversary + bottleneck; BC-OH/BC-SO =
// E + F only; the ablations switch parts off).
//
// Objective (paper §4): min_{E,F} max_D  L(F(e_t), a_t) + lambda KL(p_E || N(0, I))
//                                        - alpha L(D([mu_t, a_t]), a_{t-1})
// with L = squared error summed over action dims, averaged over the batch. One training
// iteration (as the authors' code): one E forward in training mode; a D step on the
// detached mu (+ Gaussian noise of d_noise_std); then an E/F step through the updated D.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "copycat/common/options.h"
#include "copycat/common/rng.h"
#include "copycat/nn/adam.h"
#include "copycat/nn/bottleneck.h"
#include "copycat/nn/checkpoint.h"
#include "copycat/nn/mlp.h"

namespace copycat::il {

enum class EncoderType { kMlp, kGru };

}  // namespace copycat::il

namespace copycat {
template <>
struct EnumNames<il::EncoderType> {
  static constexpr std::pair<il::EncoderType, const char*> kValues[] = {{il::EncoderType::kMlp, "mlp"},
                                                                        {il::EncoderType::kGru, "gru"}};
};
}  // namespace copycat

namespace copycat::il {

struct FcaOptions {
  EncoderType encoder = EncoderType::kMlp;  // gru: a GRU over the history (BC-OH RNN)
  bool mask_history = false;                // zero every observation but the newest (BC-SO, as the authors)
  double input_dropout = 0;                 // dropout on the older observations of the window (Dropout-BC)
  int width = 300;                          // hidden width of E, F and D
  int encoder_depth = 3;                    // Linear-BN-LReLU blocks in E
  int embedding = 100;                      // size of e_t
  bool bottleneck = true;                   // E outputs [mu; log var], F sees a sample
  bool adversary = true;                    // train D and subtract alpha * its loss
  bool target_conditioned = true;           // D sees [mu, a_t] (false: mu only)
  double alpha = 2.0;                       // adversary weight
  double kl_weight = 1e-3;                  // lambda
  double d_noise_std = 0.0;                 // noise on mu in the D step (paper Table 6)
  nn::AdamOptions adam_ef{2e-4, 0.5, 0.999, 1e-8};
  nn::AdamOptions adam_d{4e-4, 0.5, 0.999, 1e-8};

  template <typename Self, typename V>
  static void Fields(Self& self, V& v) {
    v("encoder", self.encoder);
    v("mask_history", self.mask_history);
    v("input_dropout", self.input_dropout);
    v("width", self.width);
    v("encoder_depth", self.encoder_depth);
    v("embedding", self.embedding);
    v("bottleneck", self.bottleneck);
    v("adversary", self.adversary);
    v("target_conditioned", self.target_conditioned);
    v("alpha", self.alpha);
    v("kl_weight", self.kl_weight);
    v("d_noise_std", self.d_noise_std);
    v("adam_ef", self.adam_ef);
    v("adam_d", self.adam_d);
  }
  void Validate() const;
};

struct FcaLosses {
  double bc = 0;         // L(F(e), a_t)
  double kl = 0;         // KL term (unweighted)
  double adversary = 0;  // L(D(mu, a_t), a_{t-1}) seen by E/F
  double d = 0;          // D's own loss in its step
  double total = 0;      // the objective: bc + lambda kl - alpha adversary
};

class FcaModel {
 public:
  // in_dim = history x observation size; the window is oldest first.
  FcaModel(int in_dim, int act_dim, const FcaOptions& options, uint64_t seed, int history = 1);

  // One iteration; obs: in_dim x B, act and prev_act: act_dim x B.
  FcaLosses TrainStep(const nn::Mat& obs, const nn::Mat& act, const nn::Mat& prev_act);
  // The same forward/backward without optimiser steps: afterwards D's gradients are those
  // of its loss and E's/F's those of the objective (for gradient checks).
  FcaLosses ComputeGradients(const nn::Mat& obs, const nn::Mat& act, const nn::Mat& prev_act);
  // The objective V and D's loss at the current parameters (training-mode forward).
  FcaLosses Evaluate(const nn::Mat& obs, const nn::Mat& act, const nn::Mat& prev_act);

  // Deterministic action (evaluation mode: running BN statistics, e = mu).
  const nn::Mat& Act(const nn::Mat& obs);
  // The embedding the policy computes (mu with the bottleneck), evaluation mode.
  const nn::Mat& Embed(const nn::Mat& obs);

  // Learning-rate factor from a schedule (applied to every group's base rate).
  void SetLearningRateFactor(double factor);

  Rng& rng() { return rng_; }
  const FcaOptions& options() const { return options_; }
  int in_dim() const { return in_dim_; }
  int act_dim() const { return act_dim_; }
  nn::Mlp& encoder() { return e_; }
  nn::Mlp& decoder() { return f_; }
  nn::Mlp& adversary_net() { return d_; }
  // Trainable parameters named "E.*", "F.*", "D.*" and BatchNorm buffers.
  std::vector<nn::Param> Params();
  std::vector<nn::Param> Buffers();
  std::vector<nn::Param> OptimizerState();
  int64_t steps() const { return adam_e_.steps(); }

  void SaveTensors(nn::Checkpoint* ckpt);
  void LoadTensors(const nn::Checkpoint& ckpt);

 private:
  FcaLosses Run(const nn::Mat& obs, const nn::Mat& act, const nn::Mat& prev_act, bool backward, bool apply);
  void FillAdversaryInput(const nn::Mat& mu, const nn::Mat& act, bool noisy);
  const nn::Mat& Masked(const nn::Mat& obs);

  int in_dim_, act_dim_, history_;
  FcaOptions options_;
  Rng rng_;
  nn::Mlp e_, f_, d_;
  nn::GaussianBottleneck bottleneck_;
  nn::Adam adam_e_, adam_f_, adam_d_;
  nn::Mat d_in_, noise_, grad_f_, grad_d_, demb_, dh_, masked_;
};

}  // namespace copycat::il
