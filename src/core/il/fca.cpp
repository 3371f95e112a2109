#include "copycat/il/fca.h"

#include "copycat/common/check.h"
#include "copycat/nn/loss.h"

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
  const int out = o.bottleneck ? 2 * o.embedding : o.embedding;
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
}  // namespace

FcaModel::FcaModel(int in_dim, int act_dim, const FcaOptions& options, uint64_t seed, int history)
    : in_dim_(in_dim),
      act_dim_(act_dim),
      history_(history),
      options_((options.Validate(), options)),
      rng_(seed),
      e_(EncoderLayers(options, in_dim, history), in_dim, rng_),
      f_(nn::HeadSpecs(options.width, act_dim), options.embedding, rng_),
      d_(nn::HeadSpecs(options.width, act_dim), AdversaryInput(options, act_dim), rng_),
      bottleneck_(options.embedding),
      adam_e_(e_.Params("E."), options.adam_ef),
      adam_f_(f_.Params("F."), options.adam_ef),
      adam_d_(d_.Params("D."), options.adam_d) {
  COPYCAT_CHECK_ARG(act_dim >= 1, "fca: action size is ", act_dim, "; expected >= 1");
  // BatchNorm weights ~ N(1, 0.02), as the authors initialise them.
  for (size_t i = 0; i < e_.num_layers(); ++i) {
    if (e_.layer(i).spec().type != nn::LayerType::kBatchNorm) continue;
    std::vector<nn::Param> bn;
    e_.layer(i).CollectParams("", &bn);
    Mat& gamma = *bn[0].value;
    for (Eigen::Index k = 0; k < gamma.size(); ++k)
      gamma.data()[k] = static_cast<Scalar>(1.0 + 0.02 * rng_.Normal());
  }
}

const Mat& FcaModel::Masked(const Mat& obs) {
  if (!options_.mask_history) return obs;
  nn::EnsureShape(masked_, obs.rows(), obs.cols());
  masked_ = obs;
  masked_.topRows(in_dim_ / history_ * (history_ - 1)).setZero();
  return masked_;
}

void FcaModel::FillAdversaryInput(const Mat& mu, const Mat& act, bool noisy) {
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

FcaLosses FcaModel::Run(const Mat& obs, const Mat& act, const Mat& prev_act, bool backward, bool apply) {
  COPYCAT_CHECK_ARG(obs.rows() == in_dim_, "fca: observation window has ", obs.rows(), " rows; expected ",
                    in_dim_);
  COPYCAT_CHECK_ARG(act.rows() == act_dim_ && prev_act.rows() == act_dim_ && act.cols() == obs.cols() &&
                        prev_act.cols() == obs.cols(),
                    "fca: actions must be ", act_dim_, "x", obs.cols());
  FcaLosses out;
  const Mat& h = e_.Forward(Masked(obs), Mode::kTrain);
  const Mat* emb = &h;  // what F sees
  const Mat* mu = &h;   // what D sees
  if (options_.bottleneck) {
    emb = &bottleneck_.Forward(h, Mode::kTrain, rng_);
    mu = &bottleneck_.mu();
    out.kl = bottleneck_.Kl();
  }

  // D step: D learns to predict a_{t-1} from the detached (noisy) embedding.
  if (options_.adversary) {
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
  out.bc = nn::SquaredErrorLoss(pred, act, backward ? &grad_f_ : nullptr);
  const Mat* dmu_extra = nullptr;
  if (options_.adversary) {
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
  out.total = out.bc + options_.kl_weight * out.kl - options_.alpha * out.adversary;
  if (!backward) return out;

  const Mat& dz = f_.Backward(grad_f_, /*need_input_grad=*/true, /*need_param_grads=*/true);
  if (options_.bottleneck) {
    e_.Backward(bottleneck_.Backward(dz, dmu_extra, options_.kl_weight), false, true);
  } else {
    nn::EnsureShape(dh_, dz.rows(), dz.cols());
    dh_ = dz;
    if (dmu_extra != nullptr) dh_ += *dmu_extra;
    e_.Backward(dh_, false, true);
  }
  if (apply) {
    adam_e_.Step();
    adam_f_.Step();
  }
  return out;
}

FcaLosses FcaModel::TrainStep(const Mat& obs, const Mat& act, const Mat& prev_act) {
  return Run(obs, act, prev_act, true, true);
}

FcaLosses FcaModel::ComputeGradients(const Mat& obs, const Mat& act, const Mat& prev_act) {
  return Run(obs, act, prev_act, true, false);
}

FcaLosses FcaModel::Evaluate(const Mat& obs, const Mat& act, const Mat& prev_act) {
  return Run(obs, act, prev_act, false, false);
}

const Mat& FcaModel::Embed(const Mat& obs) {
  const Mat& h = e_.Forward(Masked(obs), Mode::kEval);
  if (!options_.bottleneck) return h;
  bottleneck_.Forward(h, Mode::kEval, rng_);
  return bottleneck_.mu();
}

const Mat& FcaModel::Act(const Mat& obs) { return f_.Forward(Embed(obs), Mode::kEval); }

void FcaModel::SetLearningRateFactor(double factor) {
  adam_e_.set_lr(options_.adam_ef.lr * factor);
  adam_f_.set_lr(options_.adam_ef.lr * factor);
  adam_d_.set_lr(options_.adam_d.lr * factor);
}

std::vector<nn::Param> FcaModel::Params() {
  std::vector<nn::Param> out = e_.Params("E.");
  for (auto& p : f_.Params("F.")) out.push_back(p);
  if (options_.adversary) {
    for (auto& p : d_.Params("D.")) out.push_back(p);
  }
  return out;
}

std::vector<nn::Param> FcaModel::Buffers() { return e_.Buffers("E."); }

std::vector<nn::Param> FcaModel::OptimizerState() {
  std::vector<nn::Param> out = adam_e_.State("");
  for (auto& p : adam_f_.State("")) out.push_back(p);
  for (auto& p : adam_d_.State("")) out.push_back(p);
  return out;
}

void FcaModel::SaveTensors(nn::Checkpoint* ckpt) {
  ckpt->AddAll(Params());
  ckpt->AddAll(Buffers());
}

void FcaModel::LoadTensors(const nn::Checkpoint& ckpt) {
  ckpt.LoadInto(Params());
  ckpt.LoadInto(Buffers());
}

}  // namespace copycat::il
