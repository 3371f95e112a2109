# Offline method 'palr_b64': 'palr' (config/methods/palr.yaml, docs/methods.md) at the FCA
# paper's batch of 64 instead of the PALR paper's 1024, so that it sees as many samples per
# iteration as every other method here (and costs as little: the HSCIC solve is n^3 in the batch).
# The penalty runs in float64, as in every palr_b64 cell of docs/results/successors_30k/.
train:
  method: palr_b64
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
    bottleneck: false   # PALR is BC + the penalty (il::ApplyMethod sets these too)
    adversary: false
    hscic_weight: 10.0
    hscic_lambda: 0.00001
    hscic_sigma2: 1.0
    hscic_double: true
