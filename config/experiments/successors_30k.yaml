# The methods that came after FCA (issue 17; docs/methods.md) beside BC-OH and FCA, under one
# protocol: Hopper, Walker2d, HalfCheetah and Reacher (CCIL's robots in the FCA paper) x
# {keyframe, rap, palr, palr_b64, ccil, bc_oh, fca} x 5 seeds on the `paper` demonstration
# source, at 30k iterations (run before the 300k Table-1 grid had finished; every method's
# schedule scales with it; the same methods at 300k: table1_paper_300k_successors.yaml).
# palr_b64 is PALR at this protocol's batch of 64. `palr` keeps PALR's own batch of 1024, which
# cost about 0.17 s per iteration on 2026-12-18's VM (the n^3 HSCIC estimate in float32), 1.4 h
# per cell and 28 core-hours for its 20; on HalfCheetah's and Reacher's batches the repeats are
# computed once, 2.4x faster (docs/performance.md) (30k x 1024 is 1.6x the samples of the 300k x 64 of the other
# methods' Table-1 schedule; on HalfCheetah's and Reacher's 1k training windows its batches
# of 1024 are drawn from 1000, config/methods/palr.yaml); its cells run last (scripts/grids.sh). Into
# docs/results/successors_30k/ (result files committed, checkpoints and bags ignored):
#   nice -n 19 copycat experiment --config config/experiments/successors_30k.yaml \
#       --out docs/results/successors_30k
# Keys: copycat::experiment::ExperimentOptions (include/copycat/experiment/experiment.h).
experiment:
  source: paper
  robots: [hopper, walker2d, half_cheetah, reacher]
  methods: [keyframe, rap, palr, palr_b64, ccil, bc_oh, fca]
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
