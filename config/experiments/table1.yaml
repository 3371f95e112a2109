# The paper's Table 1 on four robots: the offline rows and the DAgger rows (dagger_<queries>,
# config/online/dagger.yaml) (keys: copycat::experiment::ExperimentOptions,
# include/copycat/experiment/experiment.h). `iterations: 0` keeps each method's own schedule
# (config/methods/*.yaml: the paper's 300k); docs/results.md says what was actually run.
experiment:
  source: smooth        # the setup these runs used (config/sources/smooth.yaml)
  robots: [hopper, walker2d, half_cheetah, reacher]
  methods: [bc_so, bc_oh, bc_oh_rnn, dropout_bc, fca, fca_no_adversary, fca_no_tca, fca_no_ib,
            dagger_100, dagger_1000]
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
