# The paper's Table 4 on Hopper at 300k: its middle column "w/o IB & TCA" (the unconditioned
# adversary alone, method fca_no_ib_no_tca), 5 seeds on the `paper` source, into the same
# directory as config/experiments/table1_paper_300k.yaml, whose fca_no_ib (TCA alone) and
# bc_oh cells are the table's other two columns. Not part of issue 13's bar.
#   nice -n 19 copycat experiment --config config/experiments/table1_paper_300k_table4.yaml \
#       --out docs/results/table1_paper_300k
experiment:
  source: paper
  robots: [hopper]
  methods: [fca_no_ib_no_tca]
  seeds: [0, 1, 2, 3, 4]
  iterations: 0          # the method config's own: 300000
  demo_seed: 0
  episodes: 10
  expert_episodes: 50
  eval_seed: 1000
  jobs: 2
  probe: true
  probe_epochs: 100
  predictability_epochs: 300
  expert_repeats: 5
