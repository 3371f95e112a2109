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
    # The methods added later, measured on 2026-12-17 by the same command on another 2-core
    # EPYC VM, one without AVX-512 (the own GEMM kernel falls back to Eigen): there BC-OH ran
    # 431 it/s, 3.0x slower, so these limits are conservative. palr (PALR's batch of 1024)
    # is slow on any CPU: its HSCIC solve is n^3 in the batch.
    fca_joint: 302
    fca_frozen_encoder: 469
    keyframe: 385
    rap: 173
    palr: 2
    palr_b64: 383
    ccil: 438
    # Not measured: fca_no_ib's rate, for the same E, F and D (D without the a_t input).
    fca_no_ib_no_tca: 1123
  overhead_seconds: 300
