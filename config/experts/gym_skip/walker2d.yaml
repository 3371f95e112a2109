# TRPO expert of the paper's kind for walker2d (experts/walker2d/gym_skip.ckpt): trained under gym's
# protocol (gym frame skip, 1000-step episodes, gamma 0.99) with a 64-64 tanh Gaussian MLP like
# the CS294 experts the authors used, and deployed at frame skip 1 (the paper protocol) for
# demonstrations and evaluation. docs/experts.md compares it with the CS294 expert itself.
# Keys: copycat::rl::TrpoOptions (include/copycat/rl/trpo.h).
trpo:
  env: {robot: walker2d, protocol: gym, clip_actions: true}
  policy: {hidden: [64, 64], activation: tanh, init_log_std: -0.5}
  value_hidden: [64, 64]
  num_envs: 16
  threads: 2
  steps_per_iteration: 4096
  total_env_steps: 12000000
  gamma: 0.99
  lambda: 0.98
  max_kl: 0.02
  cg_damping: 0.1
  value_lr: 0.001
  value_epochs: 5
  checkpoint_every: 10
  seed: 0
