# Humanoid's DAgger rows of the paper's Table 1 at 300k: 100k and 500k expert queries (the
# paper's budgets for Humanoid), on the `paper` source, into the same directory as
# config/experiments/table1_paper_300k.yaml.
# Round 0 is the `paper` source's BC-OH cell (dagger_start: windows, the default); the
# whole-episode start is table1_paper_300k_dagger_humanoid_episodes.yaml.
#   nice -n 19 copycat experiment --config config/experiments/table1_paper_300k_dagger_humanoid.yaml \
#       --out docs/results/table1_paper_300k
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
  expert_repeats: 5      # the expert's predictability measured 5 times, as BC-OH has 5 seeds: claim 1's interval resamples both
