# The DAgger rows of the paper's Table 1 at 300k rerun after the per-round schedule fix
# (issue 42): every round after round 0 warm-starts the weights with a fresh optimiser and
# runs its own learning-rate schedule from 1.0 (il::Train; the cells record
# dagger_schedule: per_round). Same seeds, source and round 0 (the `paper` source's BC-OH
# cell, dagger_start: windows) as config/experiments/table1_paper_300k_dagger.yaml, whose
# cells in docs/results/table1_paper_300k read as dagger_schedule: carried. dagger_0 (the
# five rounds with no expert query: the control for what the extra training alone does) is
# on every robot here; dagger_100 trains round 0 and the others start from its state.
# Reacher and Hopper first (where the carried rows ended at or below BC-OH).
#   nice -n 19 copycat experiment --config config/experiments/table1_paper_300k_dagger_per_round.yaml \
#       --out docs/results/table1_paper_300k_dagger_per_round
experiment:
  source: paper
  robots: [reacher, hopper, walker2d, half_cheetah, ant]
  methods: [dagger_100, dagger_1000, dagger_0]
  seeds: [0, 1, 2, 3, 4]
  iterations: 300000
  demo_seed: 0
  episodes: 10
  expert_episodes: 50
  eval_seed: 1000
  jobs: 2
  probe: true
  probe_epochs: 100
  predictability_epochs: 300
  expert_repeats: 5
