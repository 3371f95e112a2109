# Why DAgger does not help Reacher in the 300k Table-1 grid (docs/results.md §4, "Reacher"):
# its rows start from the `paper` source's 1k training windows. This arm and its twin
# (reacher_dagger_size_{1000,40000}.yaml) change one thing, the training size: the paper's 1k
# windows against 40k, drawn from the same 50k recording, at 30k iterations, seeds 0-2:
#   nice -n 5 copycat experiment --config config/experiments/reacher_dagger_size_40000.yaml \
#       --out docs/results/reacher_dagger_size/t40000
# Keys: copycat::experiment::ExperimentOptions (include/copycat/experiment/experiment.h).
experiment:
  source: paper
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
