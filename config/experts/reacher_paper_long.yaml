# Reacher trained from scratch under the paper protocol (frame skip 1, 1000-step episodes) for 20M steps,
# where the gym-trained expert oscillates. gamma 0.995 = 0.99^(1/2).
trpo:
  env: {robot: reacher, protocol: paper, clip_actions: true}
  policy: {hidden: [64, 64], activation: tanh, init_log_std: -0.5}
  value_hidden: [64, 64]
  num_envs: 16
  threads: 2
  steps_per_iteration: 16000
  total_env_steps: 20000000
  gamma: 0.995
  lambda: 0.98
  max_kl: 0.02
  cg_damping: 0.1
  value_lr: 0.001
  value_epochs: 5
  checkpoint_every: 5
  seed: 0
