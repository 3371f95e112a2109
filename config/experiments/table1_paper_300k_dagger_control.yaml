# A control for the DAgger rows of config/experiments/table1_paper_300k_dagger.yaml on Hopper and
# Reacher (where DAgger ends below BC-OH):
# `dagger_0` runs DAgger's five warm-started rounds (5000 iterations each, the same schedule
# and seeds) with no expert query, so the rounds retrain on the offline demonstrations alone.
# Whatever dagger_100 gains over it is the 100 labelled states', not the extra training.
# dagger_100 is listed so that dagger_0's round 0 starts from its finished round-0 state (the
# same learner, seed and demonstrations; the trainer's resume check decides), which makes a
# cell about a minute; without it each cell trains round 0 itself (300k iterations).
# Into the same directory as the grid, after its DAgger cells. Not part of issue 13's bar.
# Round 0 as the grid's (dagger_start: windows); the whole-episode start's control is
# table1_paper_300k_dagger_control_episodes.yaml.
#   nice -n 19 copycat experiment --config config/experiments/table1_paper_300k_dagger_control.yaml \
#       --out docs/results/table1_paper_300k
experiment:
  source: paper
  robots: [hopper, reacher]
  methods: [dagger_100, dagger_0]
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
