# TRPO on a robot file's task (copycat train-expert --robot robot.yaml): the robot, its timing
# and its reward come from the robot file; these are the optimiser's settings, the six robots'
# (config/experts/hopper.yaml) at a smaller budget. Keys: copycat::rl::TrpoOptions.
trpo:
  env: {clip_actions: true}
  policy: {hidden: [64, 64], activation: tanh, init_log_std: -0.5}
  value_hidden: [64, 64]
  num_envs: 16
  threads: 2
  steps_per_iteration: 16000
  total_env_steps: 2000000
  gamma: 0.99
  lambda: 0.97
  max_kl: 0.02
  cg_damping: 0.1
  value_lr: 0.001
  value_epochs: 5
  checkpoint_every: 5
  seed: 0
