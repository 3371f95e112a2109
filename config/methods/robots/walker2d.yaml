# Per-robot adversary settings (paper Table 6): D learning rate and D embedding noise std.
model:
  adam_d: {lr: 0.0002, beta1: 0.5, beta2: 0.999}
  d_noise_std: 0.0
