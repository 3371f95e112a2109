# `copycat bench trpo`: TRPO under gym's protocol for 1M env steps, the setting OpenAI
# Baselines' trpo_mpi benchmark reports (docs/performance.md). One setting for every robot
# (the bench sets env.robot); the same hyperparameters as the gym-protocol expert configs.
# Keys: copycat::rl::TrpoOptions (include/copycat/rl/trpo.h).
trpo:
  env: {robot: hopper, protocol: gym, clip_actions: true}
  policy: {hidden: [64, 64], activation: tanh, init_log_std: -0.5}
  value_hidden: [64, 64]
  num_envs: 16
  threads: 2
  steps_per_iteration: 4096
  total_env_steps: 1000000
  gamma: 0.99
  lambda: 0.98
  max_kl: 0.02
  cg_damping: 0.1
  value_lr: 0.001
  value_epochs: 5
  checkpoint_every: 10
  seed: 0
