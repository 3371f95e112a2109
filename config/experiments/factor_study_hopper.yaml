# The factor study (docs/results.md): Hopper at 30k iterations, 5 seeds, run once per
# demonstration source with --source (config/sources/): `paper` and its one-change variants
# (expert kind, data protocol, normalisation); the IB recipe is the method (fca two-stage with
# E fine-tuned, fca_frozen_encoder with E frozen in stage 2, fca_joint one stage).
#   scripts/factor_study.sh   (runs every source into runs/factor_study/<source>/)
# Keys: copycat::experiment::ExperimentOptions (include/copycat/experiment/experiment.h).
experiment:
  source: paper
  robots: [hopper]
  methods: [bc_oh, fca_no_ib, fca, fca_joint, fca_frozen_encoder]
  seeds: [0, 1, 2, 3, 4]
  iterations: 30000
  demo_seed: 0
  episodes: 10
  expert_episodes: 50
  expert_repeats: 5      # the expert's predictability measured 5 times, as each method has 5 seeds: claim 1's interval resamples both
  eval_seed: 1000
  jobs: 2
  probe: true
  probe_epochs: 100
  predictability_epochs: 300
