# Iterations/s of one offline training on one core, per method, for the Slurm time limits of
# `copycat experiment --launcher slurm` (experiment/slurm.h). These are `copycat bench train`'s
# "2 at once" column (docs/performance.md, 2026-12-13, 2-core AMD EPYC VM, Hopper-sized data);
# overhead_seconds is a cell's time besides training (evaluation, predictability, probe), set
# high enough for Humanoid. Measure your cluster's own on a compute node with
#   copycat bench train --rates-out rates.yaml
# and pass it as --rates. Once cells of a grid have finished, their own rates are used instead.
train_rates:
  its_per_s:
    bc_so: 1269
    bc_oh: 1293
    bc_oh_rnn: 480
    dropout_bc: 1361
    fca: 1024
    fca_no_adversary: 1223
    fca_no_tca: 1021
    fca_no_ib: 1123
  overhead_seconds: 300
