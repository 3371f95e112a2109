# Offline method 'rap' (Chuang et al., ECCV 2022; docs/methods.md; keys: copycat::il::TrainOptions).
# Residual action prediction (il::FcaOptions::residual_branches): a memory branch E over the
# window learns a_t - a_{t-1}; a policy branch over o_t and F act on [stopgrad(E); P(o_t)].
# Both branches are shaped as E here (width, encoder_depth, embedding), F as the other methods'
# head, on the FCA paper's protocol: history 2, batch 64, 300k iterations, lr x0.1 three times.
train:
  method: rap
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
