# TRPO expert for Walker2d, trained on the full state under the paper protocol itself (frame
# skip 1, 2000-step episodes), from scratch. Gym-protocol experts (frame skip 4) walk ~8%
# slower at frame skip 1 and stayed under the paper's row, also after fine-tuning there;
# trained at frame skip 1 from the start the walker passes it after ~6M steps
# (docs/experts.md).
# gamma 0.9975 = 0.99^(1/4): gym's horizon at 4x the control rate.
# Keys: copycat::rl::TrpoOptions (include/copycat/rl/trpo.h).
trpo:
  env: {robot: walker2d, protocol: paper, clip_actions: true}
  policy: {hidden: [64, 64], activation: tanh, init_log_std: -0.5}
  value_hidden: [64, 64]
  num_envs: 16
  threads: 2
  steps_per_iteration: 16384
  total_env_steps: 40000000
  gamma: 0.9975
  lambda: 0.99
  max_kl: 0.02
  cg_damping: 0.1
  value_lr: 0.001
  value_epochs: 5
  checkpoint_every: 5
  seed: 0
