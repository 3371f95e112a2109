# Hopper at the paper's full schedule (300k iterations): BC-OH, FCA and TCA alone (the
# claim the 30k grid could not settle) (keys: copycat::experiment::ExperimentOptions,
# include/copycat/experiment/experiment.h). `iterations: 0` keeps each method's own schedule
# (config/methods/*.yaml: the paper's 300k); docs/results.md says what was actually run.
experiment:
  source: smooth        # the setup these runs used (config/sources/smooth.yaml)
  robots: [hopper]
  methods: [bc_oh, fca, fca_no_ib]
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
