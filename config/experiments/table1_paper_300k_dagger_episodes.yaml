# The cells of table1_paper_300k_dagger.yaml with DAgger's whole-episode start
# (dagger_start: episodes): round 0 trains on the first whole episodes of the `paper` recording
# that hold the appendix's training size (split by trajectory, 20% held out in round 0), and
# every round aggregates onto all of them. The rows measured this way before 2026-12-20
# (docs/results.md §4), kept beside the default (round 0 = the source's BC-OH cell) in their
# own directory:
#   nice -n 19 copycat experiment --config config/experiments/table1_paper_300k_dagger_episodes.yaml \
#       --out docs/results/table1_paper_300k_dagger_episodes
experiment:
  source: paper
  dagger_start: episodes   # round 0 on the first whole episodes that hold the training size
  robots: [hopper, walker2d, half_cheetah, ant, reacher]
  methods: [dagger_100, dagger_1000]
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
  expert_repeats: 5      # the expert's predictability measured 5 times, as BC-OH has 5 seeds: claim 1's interval resamples both
