# Offline method 'ccil' (de Haan et al., NeurIPS 2019; docs/methods.md; keys: copycat::il::TrainOptions).
# A graph-parameterised BC-OH (E on [x o G; G], G ~ Bernoulli(0.5) per input dimension and
# sample), E and F as the other methods' with an MSE head, on the FCA paper's protocol
# (history 2, batch 64, 300k iterations); then intervention by policy execution (il/ccil.h):
# 100 environment episodes (the FCA paper's "100 environment interactions"), T = 10, ridge 1.
train:
  method: ccil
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
  ccil:
    episodes: 100
    temperature: 10.0
    ridge_alpha: 1.0
    allow_any_robot: false
