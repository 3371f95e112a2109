# Humanoid's DAgger rows (100k and 500k queries, the paper's budgets) rerun with the per-round
# schedule, as config/experiments/table1_paper_300k_dagger_per_round.yaml, into its directory.
#   nice -n 19 copycat experiment --config config/experiments/table1_paper_300k_dagger_per_round_humanoid.yaml \
#       --out docs/results/table1_paper_300k_dagger_per_round
experiment:
  source: paper
  robots: [humanoid]
  methods: [dagger_100000, dagger_500000]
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
