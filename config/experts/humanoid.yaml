# TRPO expert for humanoid, trained under gym's protocol on the full state.
# Keys: copycat::rl::TrpoOptions (include/copycat/rl/trpo.h).
trpo:
  env: {robot: humanoid, protocol: gym, clip_actions: true}
  policy: {hidden: [64, 64], activation: tanh, init_log_std: -0.5}
  value_hidden: [64, 64]
  num_envs: 16
  threads: 2
  steps_per_iteration: 4096
  total_env_steps: 16000000
  gamma: 0.99
  lambda: 0.98
  max_kl: 0.02
  cg_damping: 0.1
  value_lr: 0.001
  value_epochs: 5
  checkpoint_every: 10
  seed: 0
