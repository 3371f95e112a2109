# The methods that came after FCA (issue 17; docs/methods.md) beside BC-OH and FCA, under one
# protocol: Hopper, Walker2d, HalfCheetah and Reacher (CCIL's robots in the FCA paper) x
# {keyframe, rap, palr_b64, ccil, bc_oh, fca} x 5 seeds on the `paper` demonstration source, at
# 30k iterations (the 300k Table-1 grid has not finished; every method's schedule scales with
# it). palr_b64 is PALR at this protocol's batch of 64: PALR's own batch of 1024 costs about
# 0.17 s per iteration here (the n^3 HSCIC estimate in float32), 1.4 h per 30k-iteration cell; its
# cells run from successors_30k_palr.yaml (docs/results/successors_30k_palr/). This one runs
# into docs/results/successors_30k/ (result files committed, checkpoints and bags ignored):
#   nice -n 19 copycat experiment --config config/experiments/successors_30k.yaml \
#       --out docs/results/successors_30k
# Keys: copycat::experiment::ExperimentOptions (include/copycat/experiment/experiment.h).
experiment:
  source: paper
  robots: [hopper, walker2d, half_cheetah, reacher]
  methods: [keyframe, rap, palr_b64, ccil, bc_oh, fca]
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
