# PALR at its own batch of 1024 and beta 10 (config/methods/palr.yaml) on the robots and seeds
# of successors_30k.yaml, into its own directory. About 1.4 h per cell on one core of the 2-core
# VM of 2026-12-18 (28 core-hours for the 20; docs/methods.md), so it runs where there is time
# (a cluster: docs/cluster.md):
#   nice -n 19 copycat experiment --config config/experiments/successors_30k_palr.yaml \
#       --out docs/results/successors_30k_palr
# Keys: copycat::experiment::ExperimentOptions (include/copycat/experiment/experiment.h).
experiment:
  source: paper
  robots: [hopper, walker2d, half_cheetah, reacher]
  methods: [palr]
  seeds: [0, 1, 2, 3, 4]
  iterations: 30000
  demo_seed: 0
  episodes: 10
  expert_episodes: 50
  expert_repeats: 5      # the expert's predictability measured 5 times, as each method has 5 seeds: claim 1's interval resamples both
  eval_seed: 1000
  jobs: 1
  probe: true
  probe_epochs: 100
  predictability_epochs: 300
