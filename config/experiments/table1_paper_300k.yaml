# The paper's Table 1 in full (issue 13): six robots x the eight offline methods + fca_joint x
# 5 seeds at the paper's 300k iterations, on the `paper` demonstration source (the authors'
# CS294 experts, their data protocol). It runs into docs/results/table1_paper_300k/ so that
# every finished cell's result.json is committed and a new machine resumes from the repo
# (checkpoints and bags there are ignored by git):
#   nice -n 19 copycat experiment --config config/experiments/table1_paper_300k.yaml \
#       --out docs/results/table1_paper_300k
# Keys: copycat::experiment::ExperimentOptions (include/copycat/experiment/experiment.h).
experiment:
  source: paper
  robots: [hopper, walker2d, half_cheetah, ant, reacher, humanoid]
  methods: [bc_so, bc_oh, bc_oh_rnn, dropout_bc, fca, fca_no_adversary, fca_no_tca, fca_no_ib, fca_joint]
  seeds: [0, 1, 2, 3, 4]
  iterations: 0          # each method config's own: 300000
  demo_seed: 0
  episodes: 10
  expert_episodes: 50
  eval_seed: 1000
  jobs: 2
  probe: true
  probe_epochs: 100
  predictability_epochs: 300
  expert_repeats: 5      # the expert's predictability measured 5 times, as BC-OH has 5 seeds: claim 1's interval resamples both
