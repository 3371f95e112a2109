# The methods that came after FCA (issue 17; docs/methods.md) at the Table-1 grid's schedule:
# Hopper, Walker2d, HalfCheetah and Reacher (CCIL's robots in the FCA paper) x {keyframe, rap,
# palr_b64, ccil} x 5 seeds at each method config's 300k iterations, on the `paper` source, into
# the Table-1 directory beside its BC-OH and FCA cells (the same recording, windows, evaluation
# seeds and expert references), so the report compares them cell for cell:
#   nice -n 19 copycat experiment --config config/experiments/table1_paper_300k_successors.yaml \
#       --out docs/results/table1_paper_300k
# PALR at its own batch of 1024 would cost 10x its 30k-iteration cells here (280 core-hours), so
# it runs at 30k in successors_30k.yaml (30k iterations x 1024 = 1.6x the samples of 300k x 64).
# Keys: copycat::experiment::ExperimentOptions (include/copycat/experiment/experiment.h).
experiment:
  source: paper
  robots: [hopper, walker2d, half_cheetah, reacher]
  methods: [keyframe, rap, palr_b64, ccil]
  seeds: [0, 1, 2, 3, 4]
  iterations: 0          # each method config's own: 300000
  demo_seed: 0
  episodes: 10
  expert_episodes: 50
  eval_seed: 1000
  jobs: 2
  probe: true
  probe_epochs: 100
  predictability_epochs: 300
  expert_repeats: 5      # as the Table-1 grid's, so its expert references are reused
