# TRPO expert for Hopper, trained on the full state under the paper protocol itself (frame
# skip 1, 2000-step episodes), from scratch. A gym-protocol expert (frame skip 4) fine-tuned
# here plateaued at 1740-1770, just under the paper's row; trained at frame skip 1 from the
# start it passes the row after ~10M steps (docs/experts.md).
# gamma 0.9975 = 0.99^(1/4): gym's horizon at 4x the control rate.
# Keys: copycat::rl::TrpoOptions (include/copycat/rl/trpo.h).
trpo:
  env: {robot: hopper, protocol: paper, clip_actions: true}
  policy: {hidden: [64, 64], activation: tanh, init_log_std: -0.5}
  value_hidden: [64, 64]
  num_envs: 16
  threads: 2
  steps_per_iteration: 16384
  total_env_steps: 10485760
  gamma: 0.9975
  lambda: 0.99
  max_kl: 0.02
  cg_damping: 0.1
  value_lr: 0.001
  value_epochs: 5
  checkpoint_every: 5
  seed: 0
