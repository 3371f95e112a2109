# Fine-tunes the Reacher expert under the paper protocol (frame skip 1) where it is used:
#   copycat train-expert --config config/experts/reacher_paper_finetune.yaml \
#     --init experts/reacher/gym_expert.ckpt --out experts/reacher_finetune
# gamma 0.9975 = 0.99^(1/2) keeps the gym-protocol horizon at 4x the control rate.
trpo:
  env: {robot: reacher, protocol: paper, clip_actions: true}
  policy: {hidden: [64, 64], activation: tanh, init_log_std: -0.5}
  value_hidden: [64, 64]
  num_envs: 16
  threads: 2
  steps_per_iteration: 8192
  total_env_steps: 2000000
  gamma: 0.995
  lambda: 0.995
  max_kl: 0.01
  cg_damping: 0.1
  value_lr: 0.001
  value_epochs: 5
  checkpoint_every: 5
  seed: 0
