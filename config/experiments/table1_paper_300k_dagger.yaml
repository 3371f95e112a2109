# The DAgger rows of the paper's Table 1 at 300k (100 and 1000 expert queries) on the `paper`
# source, into the same directory as config/experiments/table1_paper_300k.yaml; Humanoid's
# rows (100k and 500k queries, as the paper) are in table1_paper_300k_dagger_humanoid.yaml.
# Round 0 is the `paper` source's BC-OH cell (dagger_start: windows, the default): the same
# random training windows of the 50k recording, options and seed; the rounds aggregate onto
# those windows. The whole-episode start of the rows measured before 2026-12-20 is
# table1_paper_300k_dagger_episodes.yaml.
#   nice -n 19 copycat experiment --config config/experiments/table1_paper_300k_dagger.yaml \
#       --out docs/results/table1_paper_300k
experiment:
  source: paper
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
