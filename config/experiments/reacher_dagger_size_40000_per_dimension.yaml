# Why DAgger does not help Reacher in the 300k Table-1 grid (docs/results.md §4, "Reacher"):
# the arm reacher_dagger_size_40000.yaml (the `paper` source, 40k training windows, one scalar
# input normalisation) with one thing changed, the normalisation: per dimension (the source
# paper_per_dimension_norm), at 30k iterations, seeds 0-2:
#   nice -n 5 copycat experiment --config config/experiments/reacher_dagger_size_40000_per_dimension.yaml \
#       --out docs/results/reacher_dagger_size/t40000_per_dimension
# Keys: copycat::experiment::ExperimentOptions (include/copycat/experiment/experiment.h).
experiment:
  source: paper_per_dimension_norm
  robots: [reacher]
  transitions: [40000]
  methods: [bc_oh, dagger_100, dagger_1000]
  seeds: [0, 1, 2]
  iterations: 30000
  demo_seed: 0
  episodes: 10
  expert_episodes: 50
  eval_seed: 1000
  jobs: 2
  probe: true
  probe_epochs: 100
  predictability_epochs: 300
  expert_repeats: 5
