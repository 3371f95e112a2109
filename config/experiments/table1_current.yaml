# The offline rows of Table 1 on the robots whose experts changed after the grid (docs/results.md).
# Keys: copycat::experiment::ExperimentOptions (include/copycat/experiment/experiment.h).
experiment:
  source: smooth        # the setup these runs used (config/sources/smooth.yaml)
  robots: [hopper, walker2d, reacher]
  methods: [bc_so, bc_oh, bc_oh_rnn, dropout_bc, fca, fca_no_adversary, fca_no_tca, fca_no_ib]
  seeds: [0, 1, 2, 3, 4]
  iterations: 0
  demo_seed: 0
  episodes: 10
  expert_episodes: 50
  eval_seed: 1000
  jobs: 2
  probe: true
  probe_epochs: 100
  predictability_epochs: 300
