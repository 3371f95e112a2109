# The bf16 equivalence study (docs/performance.md, issue 41): the factor study's Hopper default
# (30k iterations, 5 seeds, the `paper` source) for bc_oh, fca and fca_no_ib, and the same on
# Walker2d, run once in each precision into its own directory:
#   copycat experiment --config config/experiments/bf16_study.yaml --out runs/bf16_study/fp32
#   copycat experiment --config config/experiments/bf16_study.yaml --out runs/bf16_study/bf16 --precision bf16
# then scripts/bf16_study.py compares the two (differences with bootstrap intervals, claims).
# Keys: copycat::experiment::ExperimentOptions (include/copycat/experiment/experiment.h).
experiment:
  source: paper
  robots: [hopper, walker2d]
  methods: [bc_oh, fca_no_ib, fca]
  seeds: [0, 1, 2, 3, 4]
  iterations: 30000
  demo_seed: 0
  episodes: 10
  expert_episodes: 50
  expert_repeats: 5
  eval_seed: 1000
  jobs: 2
  probe: true
  probe_epochs: 100
  predictability_epochs: 300
  precision: fp32
