# The tiny grid of the Slurm and shard tests (test/slurm/slurm_grid_test.cpp): Hopper, BC-OH
# and FCA, seeds 0 and 1, 300 iterations, 2 evaluation episodes; the `smooth` source with 5000
# recorded transitions, so that the four cells take seconds.
experiment:
  source: smooth
  robots: [hopper]
  methods: [bc_oh, fca]
  seeds: [0, 1]
  iterations: 300
  transitions: [5000]
  episodes: 2
  expert_episodes: 2
  jobs: 2
  probe_epochs: 5
  predictability_epochs: 5
