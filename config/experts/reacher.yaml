# TRPO expert for reacher, trained on the full state at gym's frame skip (2) but in 500-step
# episodes (the paper protocol's 1000 physics steps), so that settling on the target and
# holding it is what pays. In gym's 50-step episodes the expert learns to reach, not to hold:
# under the paper protocol it then parks next to the target, or folded at the elbow limit,
# with a zero action (docs/experts.md).
# Keys: copycat::rl::TrpoOptions (include/copycat/rl/trpo.h).
trpo:
  env: {robot: reacher, protocol: gym, clip_actions: true, max_episode_steps: 500}
  policy: {hidden: [64, 64], activation: tanh, init_log_std: -0.5}
  value_hidden: [64, 64]
  num_envs: 16
  threads: 2
  steps_per_iteration: 16000
  total_env_steps: 10000000
  gamma: 0.99
  lambda: 0.98
  max_kl: 0.02
  cg_damping: 0.1
  value_lr: 0.001
  value_epochs: 5
  checkpoint_every: 5
  seed: 0
