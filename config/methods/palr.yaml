# Offline method 'palr' (Seo et al., NeurIPS 2023; docs/methods.md; keys: copycat::il::TrainOptions).
# BC-OH + beta x HSCIC(E's output, a_{t-1} | a_t) (il::FcaOptions::hscic_weight, nn/hscic.h).
# The PALR paper's batch (1024) and weight (beta 10), kernel width 1 and ridge 1e-5, and its
# code's float32 for the penalty (half the cost of float64 at this batch); the rest
# is the FCA paper's protocol: history 2, 300k iterations, lr x0.1 three times, Adam(0.5, 0.999),
# E and F as the other methods'. `palr_b64` is the same at this protocol's batch of 64, in float64.
train:
  method: palr
  history: 2
  iterations: 300000
  batch: 1024
  # HalfCheetah and Reacher have the FCA paper's 1k training windows, fewer than this batch:
  # there a batch of 1024 is drawn from 1000 (with replacement, as every batch here; the penalty
  # computes its about 380 repeats once, nn::HscicOptions::merge_repeats).
  allow_batch_over_data: true
  test_fraction: 0.2
  report_every: 5000
  keep_from: 280000
  seed: 0
  model:
    width: 300
    encoder_depth: 3
    embedding: 100
    alpha: 2.0
    kl_weight: 0.001
    adam_ef: {lr: 0.0002, beta1: 0.5, beta2: 0.999}
    adam_d: {lr: 0.0004, beta1: 0.5, beta2: 0.999}
    bottleneck: false   # PALR is BC + the penalty (il::ApplyMethod sets these too)
    adversary: false
    hscic_weight: 10.0
    hscic_lambda: 0.00001
    hscic_sigma2: 1.0
    hscic_double: false  # float32, as PALR's code
