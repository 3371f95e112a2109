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
#include "copycat/nn/hscic.h"
#include "copycat/nn/mlp.h"

namespace copycat::il {

enum class EncoderType { kMlp, kGru };

// How the information bottleneck is trained (with `bottleneck` on):
//   joint:     E outputs [mu; log var] and E, bottleneck, F and D train together from the start;
//   two_stage: the paper's appendix. Stage 1 trains E, F (and D, if `adversary`) without a
//              bottleneck; stage 2 puts a bottleneck module B (Linear(embedding, 2 x
//              embedding) -> [mu; log var], mu starting as the identity of e_t, log var at 0)
//              between the stage-1 E and the stage-1 F and trains "IB-F" (B and F, and E
//              too unless stage2_frozen_encoder) with the BC loss + lambda KL; D is not used.
enum class IbRecipe { kJoint, kTwoStage };

}  // namespace copycat::il

namespace copycat {
template <>
struct EnumNames<il::EncoderType> {
  static constexpr std::pair<il::EncoderType, const char*> kValues[] = {{il::EncoderType::kMlp, "mlp"},
                                                                        {il::EncoderType::kGru, "gru"}};
};
template <>
struct EnumNames<il::IbRecipe> {
  static constexpr std::pair<il::IbRecipe, const char*> kValues[] = {{il::IbRecipe::kJoint, "joint"},
                                                                     {il::IbRecipe::kTwoStage, "two_stage"}};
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
  IbRecipe ib_recipe = IbRecipe::kJoint;    // see IbRecipe (the method configs choose)
  double stage1_fraction = 0.5;             // two_stage: share of the iterations in stage 1
  bool stage2_frozen_encoder = false;       // two_stage: E fixed (evaluation mode) in stage 2
  // RAP (Chuang et al. 2022): E is the memory branch over the whole window, trained only to
  // predict a_t - a_{t-1} through a residual head R; a policy-branch encoder P sees o_t alone,
  // and F acts on [stopgrad(E(window)); P(o_t)]. No bottleneck, no adversary.
  bool residual_branches = false;
  // PALR (Seo et al. 2023): + hscic_weight x HSCIC(E's output, a_{t-1} | a_t) (nn/hscic.h) on
  // the batch, the actions standardised per dimension with the training set's statistics
  // (SetActionStatistics). 0: off. No bottleneck, no adversary.
  // CCIL (de Haan et al. 2019): E sees [x o G; G], G a 0/1 mask per input dimension, drawn
  // Bernoulli(0.5) for every sample in training; acting uses the mask set by SetGraphMask
  // (all ones until then), which is saved with the model. No bottleneck, no adversary.
  bool graph_mask = false;
  double hscic_weight = 0;
  double hscic_lambda = 1e-5;
  double hscic_sigma2 = 1.0;
  bool hscic_double = true;  // false: the penalty in float32, as PALR's code (about 2x faster)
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
    v("ib_recipe", self.ib_recipe);
    v("stage1_fraction", self.stage1_fraction);
    v("stage2_frozen_encoder", self.stage2_frozen_encoder);
    v("residual_branches", self.residual_branches);
    v("graph_mask", self.graph_mask);
    v("hscic_weight", self.hscic_weight);
    v("hscic_lambda", self.hscic_lambda);
    v("hscic_sigma2", self.hscic_sigma2);
    v("hscic_double", self.hscic_double);
    v("adam_ef", self.adam_ef);
    v("adam_d", self.adam_d);
  }
  void Validate() const;
  bool two_stage() const { return bottleneck && ib_recipe == IbRecipe::kTwoStage; }
};

struct FcaLosses {
  double bc = 0;         // L(F(e), a_t)
  double kl = 0;         // KL term (unweighted)
  double adversary = 0;  // L(D(mu, a_t), a_{t-1}) seen by E/F
  double d = 0;          // D's own loss in its step (RAP: the residual head's L(R(m), a_t - a_{t-1}))
  double penalty = 0;    // PALR: HSCIC(e, a_{t-1} | a_t) (unweighted)
  double total = 0;      // the objective: bc + lambda kl - alpha adversary + beta penalty
};

class FcaModel {
 public:
  // in_dim = history x observation size; the window is oldest first.
  FcaModel(int in_dim, int act_dim, const FcaOptions& options, uint64_t seed, int history = 1);

  // One iteration; obs: in_dim x B, act and prev_act: act_dim x B. `weights` (1 x B,
  // optional) weights each sample's BC loss (keyframe weighting): mean_b w_b l_b.
  FcaLosses TrainStep(const nn::Mat& obs, const nn::Mat& act, const nn::Mat& prev_act,
                      const nn::Mat* weights = nullptr);
  // The same forward/backward without optimiser steps: afterwards D's gradients are those
  // of its loss and E's/F's those of the objective (for gradient checks).
  FcaLosses ComputeGradients(const nn::Mat& obs, const nn::Mat& act, const nn::Mat& prev_act,
                             const nn::Mat* weights = nullptr);
  // The objective V and D's loss at the current parameters (training-mode forward).
  FcaLosses Evaluate(const nn::Mat& obs, const nn::Mat& act, const nn::Mat& prev_act,
                     const nn::Mat* weights = nullptr);

  // Deterministic action (evaluation mode: running BN statistics, e = mu).
  const nn::Mat& Act(const nn::Mat& obs);
  // The embedding the policy computes (mu with the bottleneck), evaluation mode.
  const nn::Mat& Embed(const nn::Mat& obs);

  // PALR: the per-dimension mean and std (act_dim x 1) that standardise a_t and a_{t-1} for
  // the HSCIC penalty (default 0 and 1). Not saved: only training uses them.
  void SetActionStatistics(const nn::Mat& mean, const nn::Mat& std);

  // CCIL: the mask (in_dim x 1 of 0/1) the policy acts with. Throws FailedPrecondition for a
  // model without graph_mask, InvalidArgument for a wrong size or a value other than 0 and 1.
  void SetGraphMask(const nn::Mat& mask);
  const nn::Mat& graph_mask() const { return deploy_mask_; }

  // Learning-rate factor from a schedule (applied to every group's base rate), and the factor
  // the optimisers apply now (read back from F's, which every method trains).
  void SetLearningRateFactor(double factor);
  double LearningRateFactor() const;
  // Fresh Adam moments and step counts for every group, at the base rate (what a new training
  // of these weights starts with: DAgger's rounds). The stage and the weights are kept.
  void ResetOptimizer();

  // Two-stage recipe: 1 until BeginStage2(), then 2 (saved with the tensors). Stage 2
  // starts fresh Adam moments for E, F and B. Throws FailedPrecondition for a one-stage
  // model or when already in stage 2.
  int stage() const { return stage_; }
  void BeginStage2();

  Rng& rng() { return rng_; }
  const FcaOptions& options() const { return options_; }
  int in_dim() const { return in_dim_; }
  int act_dim() const { return act_dim_; }
  nn::Mlp& encoder() { return e_; }
  nn::Mlp& decoder() { return f_; }
  nn::Mlp& adversary_net() { return d_; }
  nn::Mlp& bottleneck_module() { return ib_; }
  nn::Mlp& residual_head() { return r_; }
  nn::Mlp& policy_branch() { return p_; }
  // Trainable parameters named "E.*", "F.*", "B.*" (two-stage), "D.*", "R.*" and "P.*" (RAP)
  // and BatchNorm buffers.
  std::vector<nn::Param> Params();
  std::vector<nn::Param> Buffers();
  std::vector<nn::Param> OptimizerState();
  int64_t steps() const { return adam_e_.steps(); }

  void SaveTensors(nn::Checkpoint* ckpt);
  void LoadTensors(const nn::Checkpoint& ckpt);
  // What a training run needs besides the tensors above to continue exactly: every Adam's
  // moments (added to / read from `ckpt`) and step count, and the model's random stream.
  struct OptimizerSteps {
    std::vector<int64_t> adam_steps;  // E, F, D, B, R, P
    std::string rng;                  // Rng::SaveState
  };
  OptimizerSteps SaveOptimizer(nn::Checkpoint* ckpt);
  void LoadOptimizer(const nn::Checkpoint& ckpt, const OptimizerSteps& steps);

 private:
  FcaLosses Run(const nn::Mat& obs, const nn::Mat& act, const nn::Mat& prev_act, const nn::Mat* weights,
                bool backward, bool apply);
  FcaLosses RunResidualBranches(const nn::Mat& obs, const nn::Mat& act, const nn::Mat& prev_act,
                                const nn::Mat* weights, bool backward, bool apply);
  const nn::Mat& CurrentObservation(const nn::Mat& obs);
  // E's input: the (history-masked) window, and with graph_mask [x o G; G] (G drawn fresh in
  // training, the deployed mask otherwise).
  const nn::Mat& EncoderInput(const nn::Mat& obs, bool training);
  void FillAdversaryInput(const nn::Mat& mu, const nn::Mat& act, bool noisy);
  const nn::Mat& Masked(const nn::Mat& obs);

  int in_dim_, act_dim_, history_;
  FcaOptions options_;
  Rng rng_;
  nn::Mlp e_, f_, d_, ib_, r_, p_;
  nn::GaussianBottleneck bottleneck_;
  nn::Adam adam_e_, adam_f_, adam_d_, adam_ib_, adam_r_, adam_p_;
  int stage_ = 1;
  nn::Mat d_in_, noise_, grad_f_, grad_d_, demb_, dh_, masked_, stage_tensor_, residual_, grad_r_, current_,
      f_in_, act_mean_, act_std_, std_act_, std_prev_, grad_penalty_, deploy_mask_, graph_in_;
  nn::HscicWorkspace hscic_workspace_;  // PALR's penalty: its n x n matrices, kept between steps
};

}  // namespace copycat::il
