# Offline method 'keyframe' (Wen et al., ICML 2021; docs/methods.md; keys: copycat::il::TrainOptions).
# BC-OH (il::ApplyMethod) with keyframe sample weights (il/keyframe.h), on the FCA paper's
# protocol: history 2, batch 64, 300k iterations, lr x0.1 three times, Adam(0.5, 0.999).
train:
  method: keyframe
  history: 2
  iterations: 300000
  batch: 64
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
  # Keyframe-focused weighting (Wen et al. 2021; docs/methods.md): the APE model and the rule.
  # threshold (top 10% of APE x5) is the authors' released config; softmax is the other.
  keyframe:
    weighting: threshold
    top_fraction: 0.1
    upweight: 5.0
    temperature: 1.0
    lags: 9
    hidden: 300
    epochs: 300
    batch: 512
    lr: 0.001
    fit_fraction: 0.8
    seed: 0
