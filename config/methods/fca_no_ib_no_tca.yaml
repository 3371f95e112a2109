# Offline method 'fca_no_ib_no_tca' (paper §4-5; keys: copycat::il::TrainOptions, il/trainer.h).
# The method name switches the model's parts (il::ApplyMethod); everything else is the
# paper's protocol: history 2, batch 64, 300k iterations, lr x0.1 three times, Adam(0.5, 0.999).
train:
  method: fca_no_ib_no_tca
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
