#include "copycat/il/fca.h"

#include "copycat/common/check.h"
#include "copycat/nn/hscic.h"
#include "copycat/nn/loss.h"
#include "copycat/nn/profile.h"

namespace copycat::il {

using nn::Mat;
using nn::Mode;
using nn::Scalar;

void FcaOptions::Validate() const {
  COPYCAT_CHECK_ARG(input_dropout >= 0 && input_dropout < 1, "fca.input_dropout is ", input_dropout,
                    "; expected in [0, 1)");
  COPYCAT_CHECK_ARG(width >= 1, "fca.width is ", width, "; expected >= 1");
  COPYCAT_CHECK_ARG(encoder_depth >= 1, "fca.encoder_depth is ", encoder_depth, "; expected >= 1");
  COPYCAT_CHECK_ARG(embedding >= 1, "fca.embedding is ", embedding, "; expected >= 1");
  COPYCAT_CHECK_ARG(alpha >= 0, "fca.alpha is ", alpha, "; expected >= 0");
  COPYCAT_CHECK_ARG(kl_weight >= 0, "fca.kl_weight is ", kl_weight, "; expected >= 0");
  COPYCAT_CHECK_ARG(d_noise_std >= 0, "fca.d_noise_std is ", d_noise_std, "; expected >= 0");
  COPYCAT_CHECK_ARG(stage1_fraction > 0 && stage1_fraction < 1, "fca.stage1_fraction is ", stage1_fraction,
                    "; expected in (0, 1)");
  COPYCAT_CHECK_ARG(
      !residual_branches ||
          (!bottleneck && !adversary && encoder == EncoderType::kMlp && !mask_history && input_dropout == 0),
      "fca.residual_branches (RAP) has its own two branches: it takes no bottleneck, adversary, "
      "GRU encoder, history mask or input dropout");
  COPYCAT_CHECK_ARG(hscic_weight >= 0 && hscic_lambda > 0 && hscic_sigma2 > 0, "fca.hscic_weight is ",
                    hscic_weight, ", hscic_lambda ", hscic_lambda, ", hscic_sigma2 ", hscic_sigma2,
                    "; expected >= 0, > 0, > 0");
  COPYCAT_CHECK_ARG(
      hscic_weight == 0 || (!bottleneck && !adversary && !residual_branches),
      "fca.hscic_weight (PALR) penalises E's output in plain BC: it takes no bottleneck, adversary "
      "or residual branches");
  COPYCAT_CHECK_ARG(
      !(two_stage() && encoder == EncoderType::kGru),
      "fca.ib_recipe two_stage is for the MLP encoder; the GRU encoder trains its bottleneck jointly");
  adam_ef.Validate();
  adam_d.Validate();
}

namespace {
int AdversaryInput(const FcaOptions& o, int act_dim) {
  return o.embedding + (o.target_conditioned ? act_dim : 0);
}

std::vector<nn::LayerSpec> EncoderLayers(const FcaOptions& o, int in_dim, int history) {
  COPYCAT_CHECK_ARG(history >= 1 && in_dim % history == 0, "fca: input size ", in_dim,
                    " is not a whole number of ", history, " observations");
  const int out = o.bottleneck && !o.two_stage() ? 2 * o.embedding : o.embedding;
  std::vector<nn::LayerSpec> layers;
  if (o.input_dropout > 0) {
    COPYCAT_CHECK_ARG(history >= 2, "fca.input_dropout needs a history of at least 2 observations");
    nn::LayerSpec drop;
    drop.type = nn::LayerType::kDropout;
    drop.p = o.input_dropout;
    drop.slice_begin = 0;
    drop.slice_end = in_dim / history * (history - 1);  // the older observations
    layers.push_back(drop);
  }
  if (o.encoder == EncoderType::kGru) {
    nn::LayerSpec gru;
    gru.type = nn::LayerType::kGru;
    gru.out = o.width;
    gru.steps = history;
    layers.push_back(gru);
    nn::LayerSpec lin;
    lin.out = out;
    layers.push_back(lin);
  } else {
    for (const auto& l : nn::EncoderSpecs(o.width, o.encoder_depth, out)) layers.push_back(l);
  }
  return layers;
}

// The two-stage recipe's bottleneck module B: one Linear(embedding, 2 x embedding).
std::vector<nn::LayerSpec> BottleneckModuleLayers(const FcaOptions& o) {
  if (!o.two_stage()) return {};
  nn::LayerSpec lin;
  lin.out = 2 * o.embedding;
  return {lin};
}
}  // namespace

FcaModel::FcaModel(int in_dim, int act_dim, const FcaOptions& options, uint64_t seed, int history)
    : in_dim_(in_dim),
      act_dim_(act_dim),
      history_(history),
      options_((options.Validate(), options)),
      rng_(seed),
      e_(EncoderLayers(options, in_dim * (options.graph_mask ? 2 : 1), history),
         in_dim * (options.graph_mask ? 2 : 1), rng_),
      f_(nn::HeadSpecs(options.width, act_dim), options.embedding * (options.residual_branches ? 2 : 1),
         rng_),
      d_(nn::HeadSpecs(options.width, act_dim), AdversaryInput(options, act_dim), rng_),
      bottleneck_(options.embedding),
      adam_e_(e_.Params("E."), options.adam_ef),
      adam_f_(f_.Params("F."), options.adam_ef),
      adam_d_(d_.Params("D."), options.adam_d),
      adam_ib_({}, options.adam_ef),
      adam_r_({}, options.adam_ef),
      adam_p_({}, options.adam_ef) {
  e_.KeepInputProductsFp32();  // it reads the observation window
  deploy_mask_.setOnes(in_dim, 1);
  act_mean_.setZero(act_dim, 1);
  act_std_.setOnes(act_dim, 1);
  if (options_.residual_branches) {
    r_ = nn::Mlp(nn::HeadSpecs(options_.width, act_dim), options_.embedding, rng_);
    p_ = nn::Mlp(nn::EncoderSpecs(options_.width, options_.encoder_depth, options_.embedding),
                 in_dim / history, rng_);
    p_.KeepInputProductsFp32();
    adam_r_ = nn::Adam(r_.Params("R."), options_.adam_ef);
    adam_p_ = nn::Adam(p_.Params("P."), options_.adam_ef);
  }
  if (options_.two_stage()) {
    ib_ = nn::Mlp(BottleneckModuleLayers(options_), options_.embedding, rng_);
    // mu = e_t and log var = 0 at the start of stage 2: F first sees what it was trained on.
    std::vector<nn::Param> b = ib_.Params();
    b[0].value->setZero();
    b[0].value->topRows(options_.embedding).setIdentity();
    b[1].value->setZero();
    adam_ib_ = nn::Adam(ib_.Params("B."), options_.adam_ef);
  }
  COPYCAT_CHECK_ARG(act_dim >= 1, "fca: action size is ", act_dim, "; expected >= 1");
  // BatchNorm weights ~ N(1, 0.02), as the authors initialise them.
  for (nn::Mlp* net : {&e_, &p_}) {
    for (size_t i = 0; i < net->num_layers(); ++i) {
      if (net->layer(i).spec().type != nn::LayerType::kBatchNorm) continue;
      std::vector<nn::Param> bn;
      net->layer(i).CollectParams("", &bn);
      Mat& gamma = *bn[0].value;
      for (Eigen::Index k = 0; k < gamma.size(); ++k)
        gamma.data()[k] = static_cast<Scalar>(1.0 + 0.02 * rng_.Normal());
    }
  }
}

const Mat& FcaModel::EncoderInput(const Mat& obs, bool training) {
  const Mat& x = Masked(obs);
  if (!options_.graph_mask) return x;
  const Eigen::Index b = x.cols();
  nn::EnsureShape(graph_in_, 2 * in_dim_, b);
  for (Eigen::Index j = 0; j < b; ++j) {
    for (int i = 0; i < in_dim_; ++i) {
      const Scalar g = training ? static_cast<Scalar>(rng_.Uniform01() < 0.5) : deploy_mask_(i, 0);
      graph_in_(i, j) = g * x(i, j);
      graph_in_(in_dim_ + i, j) = g;
    }
  }
  return graph_in_;
}

void FcaModel::SetGraphMask(const Mat& mask) {
  if (!options_.graph_mask)
    throw FailedPrecondition("fca: SetGraphMask on a model without graph_mask (CCIL)");
  COPYCAT_CHECK_ARG(
      mask.rows() == in_dim_ && mask.cols() == 1 && (mask.array() == 0 || mask.array() == 1).all(),
      "fca: the graph mask must be ", in_dim_, "x1 of 0 and 1; got ", mask.rows(), "x", mask.cols());
  deploy_mask_ = mask;
}

const Mat& FcaModel::CurrentObservation(const Mat& obs) {
  const Eigen::Index d = in_dim_ / history_;
  nn::EnsureShape(current_, d, obs.cols());
  current_ = obs.bottomRows(d);
  return current_;
}

// RAP: the memory branch E and its residual head R learn a_t - a_{t-1}; the policy branch P
// and F learn a_t from [E's output, detached; P(o_t)]. Two independent updates on one batch.
FcaLosses FcaModel::RunResidualBranches(const Mat& obs, const Mat& act, const Mat& prev_act,
                                        const Mat* weights, bool backward, bool apply) {
  const Eigen::Index b = obs.cols();
  const int k = options_.embedding;
  FcaLosses out;
  const Mat& m = e_.Forward(obs, Mode::kTrain);
  nn::EnsureShape(f_in_, 2 * k, b);
  f_in_.topRows(k) = m;  // a copy: nothing F learns flows back into E (the stop-gradient)
  nn::EnsureShape(residual_, act_dim_, b);
  residual_ = act - prev_act;
  out.d = nn::SquaredErrorLoss(r_.Forward(m, Mode::kTrain), residual_, backward ? &grad_r_ : nullptr);
  if (backward) {
    e_.Backward(r_.Backward(grad_r_, /*need_input_grad=*/true, /*need_param_grads=*/true), false, true);
    if (apply) {
      adam_r_.Step();
      adam_e_.Step();
    }
  }
  f_in_.bottomRows(k) = p_.Forward(CurrentObservation(obs), Mode::kTrain);
  const Mat& pred = f_.Forward(f_in_, Mode::kTrain);
  out.bc = weights != nullptr
               ? nn::WeightedSquaredErrorLoss(pred, act, *weights, backward ? &grad_f_ : nullptr)
               : nn::SquaredErrorLoss(pred, act, backward ? &grad_f_ : nullptr);
  out.total = out.bc + out.d;
  if (!backward) return out;
  const Mat& dz = f_.Backward(grad_f_, /*need_input_grad=*/true, /*need_param_grads=*/true);
  nn::EnsureShape(dh_, k, b);
  dh_ = dz.bottomRows(k);
  p_.Backward(dh_, false, true);
  if (apply) {
    adam_f_.Step();
    adam_p_.Step();
  }
  return out;
}

const Mat& FcaModel::Masked(const Mat& obs) {
  if (!options_.mask_history) return obs;
  nn::EnsureShape(masked_, obs.rows(), obs.cols());
  masked_ = obs;
  masked_.topRows(in_dim_ / history_ * (history_ - 1)).setZero();
  return masked_;
}

void FcaModel::FillAdversaryInput(const Mat& mu, const Mat& act, bool noisy) {
  const nn::profile::Scope scope("adversary input");
  const Eigen::Index b = mu.cols();
  nn::EnsureShape(d_in_, d_.in_dim(), b);
  d_in_.topRows(options_.embedding) = mu;
  if (noisy && options_.d_noise_std > 0) {
    nn::EnsureShape(noise_, options_.embedding, b);
    nn::FillNormal(rng_, &noise_);
    d_in_.topRows(options_.embedding) += static_cast<Scalar>(options_.d_noise_std) * noise_;
  }
  if (options_.target_conditioned) d_in_.bottomRows(act_dim_) = act;
}

FcaLosses FcaModel::Run(const Mat& obs, const Mat& act, const Mat& prev_act, const Mat* weights,
                        bool backward, bool apply) {
  const nn::profile::Scope scope("fca step: copies and the rest");
  COPYCAT_CHECK_ARG(obs.rows() == in_dim_, "fca: observation window has ", obs.rows(), " rows; expected ",
                    in_dim_);
  COPYCAT_CHECK_ARG(act.rows() == act_dim_ && prev_act.rows() == act_dim_ && act.cols() == obs.cols() &&
                        prev_act.cols() == obs.cols(),
                    "fca: actions must be ", act_dim_, "x", obs.cols());
  if (options_.residual_branches) return RunResidualBranches(obs, act, prev_act, weights, backward, apply);
  const bool stage2 = stage_ == 2;
  const bool joint_ib = options_.bottleneck && !options_.two_stage();
  const bool use_d = options_.adversary && !stage2;
  const bool train_e = !(stage2 && options_.stage2_frozen_encoder);
  FcaLosses out;
  const Mat& h = e_.Forward(EncoderInput(obs, /*training=*/true), train_e ? Mode::kTrain : Mode::kEval);
  const Mat* emb = &h;  // what F sees
  const Mat* mu = &h;   // what D sees
  if (joint_ib) {
    emb = &bottleneck_.Forward(h, Mode::kTrain, rng_);
    mu = &bottleneck_.mu();
    out.kl = bottleneck_.Kl();
  } else if (stage2) {
    emb = &bottleneck_.Forward(ib_.Forward(h, Mode::kTrain), Mode::kTrain, rng_);
    mu = &bottleneck_.mu();
    out.kl = bottleneck_.Kl();
  }

  // D step: D learns to predict a_{t-1} from the detached (noisy) embedding.
  if (use_d) {
    FillAdversaryInput(*mu, act, /*noisy=*/true);
    const Mat& pred_prev = d_.Forward(d_in_, Mode::kTrain);
    out.d = nn::SquaredErrorLoss(pred_prev, prev_act, backward ? &grad_d_ : nullptr);
    if (backward) {
      d_.Backward(grad_d_, /*need_input_grad=*/false, /*need_param_grads=*/true);
      if (apply) adam_d_.Step();
    }
  }

  // E/F step: descend bc + lambda KL - alpha * adversary loss.
  const Mat& pred = f_.Forward(*emb, Mode::kTrain);
  out.bc = weights != nullptr
               ? nn::WeightedSquaredErrorLoss(pred, act, *weights, backward ? &grad_f_ : nullptr)
               : nn::SquaredErrorLoss(pred, act, backward ? &grad_f_ : nullptr);
  const Mat* dmu_extra = nullptr;
  if (use_d) {
    FillAdversaryInput(*mu, act, /*noisy=*/false);
    const Mat& pred_prev = d_.Forward(d_in_, Mode::kTrain);
    out.adversary = nn::SquaredErrorLoss(pred_prev, prev_act, backward ? &grad_d_ : nullptr, -options_.alpha);
    if (backward) {
      const Mat& dd_in = d_.Backward(grad_d_, /*need_input_grad=*/true, /*need_param_grads=*/false);
      nn::EnsureShape(demb_, options_.embedding, obs.cols());
      demb_ = dd_in.topRows(options_.embedding);
      dmu_extra = &demb_;
    }
  }
  // PALR: HSCIC(e, a_{t-1} | a_t) on the batch, the actions standardised.
  const bool palr = options_.hscic_weight > 0;
  if (palr) {
    nn::EnsureShape(std_act_, act_dim_, obs.cols());
    nn::EnsureShape(std_prev_, act_dim_, obs.cols());
    std_act_ = (act.colwise() - act_mean_.col(0)).array().colwise() / act_std_.col(0).array();
    std_prev_ = (prev_act.colwise() - act_mean_.col(0)).array().colwise() / act_std_.col(0).array();
    nn::HscicOptions ho;
    ho.lambda = options_.hscic_lambda;
    ho.sigma2 = options_.hscic_sigma2;
    ho.double_precision = options_.hscic_double;
    out.penalty =
        nn::Hscic(*emb, std_prev_, std_act_, ho, backward ? &grad_penalty_ : nullptr, options_.hscic_weight,
                  &hscic_workspace_);
  }
  out.total = out.bc + options_.kl_weight * out.kl - options_.alpha * out.adversary +
              options_.hscic_weight * out.penalty;
  if (!backward) return out;

  const Mat& dz = f_.Backward(grad_f_, /*need_input_grad=*/true, /*need_param_grads=*/true);
  if (joint_ib) {
    e_.Backward(bottleneck_.Backward(dz, dmu_extra, options_.kl_weight), false, true);
  } else if (stage2) {
    const Mat& dh = ib_.Backward(bottleneck_.Backward(dz, nullptr, options_.kl_weight), train_e, true);
    if (train_e) e_.Backward(dh, false, true);
  } else {
    nn::EnsureShape(dh_, dz.rows(), dz.cols());
    dh_ = dz;
    if (dmu_extra != nullptr) dh_ += *dmu_extra;
    if (palr) dh_ += grad_penalty_;
    e_.Backward(dh_, false, true);
  }
  if (apply) {
    if (train_e) adam_e_.Step();
    adam_f_.Step();
    if (stage2) adam_ib_.Step();
  }
  return out;
}

void FcaModel::BeginStage2() {
  if (!options_.two_stage()) {
    throw FailedPrecondition("fca: BeginStage2 on a model without the two-stage bottleneck recipe");
  }
  if (stage_ == 2) throw FailedPrecondition("fca: the model is already in stage 2");
  stage_ = 2;
  const double lr_factor = adam_e_.lr() / options_.adam_ef.lr;
  adam_e_ = nn::Adam(e_.Params("E."), options_.adam_ef);
  adam_f_ = nn::Adam(f_.Params("F."), options_.adam_ef);
  adam_ib_ = nn::Adam(ib_.Params("B."), options_.adam_ef);
  SetLearningRateFactor(lr_factor);
}

FcaLosses FcaModel::TrainStep(const Mat& obs, const Mat& act, const Mat& prev_act, const Mat* weights) {
  return Run(obs, act, prev_act, weights, true, true);
}

FcaLosses FcaModel::ComputeGradients(const Mat& obs, const Mat& act, const Mat& prev_act,
                                     const Mat* weights) {
  return Run(obs, act, prev_act, weights, true, false);
}

FcaLosses FcaModel::Evaluate(const Mat& obs, const Mat& act, const Mat& prev_act, const Mat* weights) {
  return Run(obs, act, prev_act, weights, false, false);
}

const Mat& FcaModel::Embed(const Mat& obs) {
  const Mat& h = e_.Forward(EncoderInput(obs, /*training=*/false), Mode::kEval);
  if (!options_.bottleneck || (options_.two_stage() && stage_ == 1)) return h;
  bottleneck_.Forward(options_.two_stage() ? ib_.Forward(h, Mode::kEval) : h, Mode::kEval, rng_);
  return bottleneck_.mu();
}

const Mat& FcaModel::Act(const Mat& obs) {
  if (options_.residual_branches) {
    const int k = options_.embedding;
    nn::EnsureShape(f_in_, 2 * k, obs.cols());
    f_in_.topRows(k) = e_.Forward(obs, Mode::kEval);
    f_in_.bottomRows(k) = p_.Forward(CurrentObservation(obs), Mode::kEval);
    return f_.Forward(f_in_, Mode::kEval);
  }
  return f_.Forward(Embed(obs), Mode::kEval);
}

void FcaModel::SetActionStatistics(const Mat& mean, const Mat& std) {
  COPYCAT_CHECK_ARG(mean.rows() == act_dim_ && mean.cols() == 1 && std.rows() == act_dim_ &&
                        std.cols() == 1 && (std.array() > 0).all(),
                    "fca: action statistics must be ", act_dim_, "x1 with std > 0");
  act_mean_ = mean;
  act_std_ = std;
}

void FcaModel::SetLearningRateFactor(double factor) {
  adam_e_.set_lr(options_.adam_ef.lr * factor);
  adam_f_.set_lr(options_.adam_ef.lr * factor);
  adam_d_.set_lr(options_.adam_d.lr * factor);
  adam_ib_.set_lr(options_.adam_ef.lr * factor);
  adam_r_.set_lr(options_.adam_ef.lr * factor);
  adam_p_.set_lr(options_.adam_ef.lr * factor);
}

double FcaModel::LearningRateFactor() const { return adam_f_.lr() / options_.adam_ef.lr; }

void FcaModel::ResetOptimizer() {
  adam_e_ = nn::Adam(e_.Params("E."), options_.adam_ef);
  adam_f_ = nn::Adam(f_.Params("F."), options_.adam_ef);
  adam_d_ = nn::Adam(d_.Params("D."), options_.adam_d);
  if (options_.two_stage()) adam_ib_ = nn::Adam(ib_.Params("B."), options_.adam_ef);
  if (options_.residual_branches) {
    adam_r_ = nn::Adam(r_.Params("R."), options_.adam_ef);
    adam_p_ = nn::Adam(p_.Params("P."), options_.adam_ef);
  }
}

std::vector<nn::Param> FcaModel::Params() {
  std::vector<nn::Param> out = e_.Params("E.");
  for (auto& p : f_.Params("F.")) out.push_back(p);
  for (auto& p : ib_.Params("B.")) out.push_back(p);
  for (auto& p : r_.Params("R.")) out.push_back(p);
  for (auto& p : p_.Params("P.")) out.push_back(p);
  if (options_.adversary) {
    for (auto& p : d_.Params("D.")) out.push_back(p);
  }
  return out;
}

std::vector<nn::Param> FcaModel::Buffers() {
  std::vector<nn::Param> out = e_.Buffers("E.");
  for (auto& p : p_.Buffers("P.")) out.push_back(p);
  return out;
}

std::vector<nn::Param> FcaModel::OptimizerState() {
  std::vector<nn::Param> out = adam_e_.State("");
  for (auto& p : adam_f_.State("")) out.push_back(p);
  for (auto& p : adam_d_.State("")) out.push_back(p);
  for (auto& p : adam_ib_.State("")) out.push_back(p);
  for (auto& p : adam_r_.State("")) out.push_back(p);
  for (auto& p : adam_p_.State("")) out.push_back(p);
  return out;
}

FcaModel::OptimizerSteps FcaModel::SaveOptimizer(nn::Checkpoint* ckpt) {
  ckpt->AddAll(OptimizerState());
  return {
      {adam_e_.steps(), adam_f_.steps(), adam_d_.steps(), adam_ib_.steps(), adam_r_.steps(), adam_p_.steps()},
      rng_.SaveState()};
}

void FcaModel::LoadOptimizer(const nn::Checkpoint& ckpt, const OptimizerSteps& s) {
  // 4: a state from before RAP's R and P existed (they have no parameters outside RAP).
  COPYCAT_CHECK_ARG(s.adam_steps.size() == 6 || (s.adam_steps.size() == 4 && !options_.residual_branches),
                    "checkpoint '", ckpt.source, "': ", s.adam_steps.size(),
                    " optimiser step counts; expected 6 (E, F, D, B, R, P)");
  ckpt.LoadInto(OptimizerState());
  adam_e_.set_steps(s.adam_steps[0]);
  adam_f_.set_steps(s.adam_steps[1]);
  adam_d_.set_steps(s.adam_steps[2]);
  adam_ib_.set_steps(s.adam_steps[3]);
  adam_r_.set_steps(s.adam_steps.size() == 6 ? s.adam_steps[4] : 0);
  adam_p_.set_steps(s.adam_steps.size() == 6 ? s.adam_steps[5] : 0);
  COPYCAT_CHECK_ARG(rng_.RestoreState(s.rng), "checkpoint '", ckpt.source, "': bad model random state");
}

void FcaModel::SaveTensors(nn::Checkpoint* ckpt) {
  ckpt->AddAll(Params());
  ckpt->AddAll(Buffers());
  if (options_.two_stage()) {
    stage_tensor_.setConstant(1, 1, static_cast<Scalar>(stage_));
    ckpt->Add("stage", stage_tensor_);
  }
  if (options_.graph_mask) ckpt->Add("graph_mask", deploy_mask_);
}

void FcaModel::LoadTensors(const nn::Checkpoint& ckpt) {
  ckpt.LoadInto(Params());
  ckpt.LoadInto(Buffers());
  if (options_.two_stage()) {
    const Mat st = ckpt.Get("stage", 1, 1);
    COPYCAT_CHECK_ARG(st(0, 0) == 1 || st(0, 0) == 2, "checkpoint '", ckpt.source, "': stage is ", st(0, 0),
                      "; expected 1 or 2");
    stage_ = static_cast<int>(st(0, 0));
  }
  if (options_.graph_mask) SetGraphMask(ckpt.Get("graph_mask", in_dim_, 1));
}

}  // namespace copycat::il
