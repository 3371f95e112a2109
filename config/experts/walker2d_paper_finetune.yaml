# Fine-tunes the Walker2d expert under the paper protocol (frame skip 1) where it is used:
#   copycat train-expert --config config/experts/walker2d_paper_finetune.yaml \
#     --init experts/walker2d/gym_expert.ckpt --out experts/walker2d_finetune
# gamma 0.9975 = 0.99^(1/4) keeps the gym-protocol horizon at 4x the control rate.
trpo:
  env: {robot: walker2d, protocol: paper, clip_actions: true}
  policy: {hidden: [64, 64], activation: tanh, init_log_std: -0.5}
  value_hidden: [64, 64]
  num_envs: 16
  threads: 2
  steps_per_iteration: 8192
  total_env_steps: 8000000
  gamma: 0.9975
  lambda: 0.995
  max_kl: 0.01
  cg_damping: 0.1
  value_lr: 0.001
  value_epochs: 5
  checkpoint_every: 5
  seed: 0
