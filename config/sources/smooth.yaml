# This project's earlier setup: its own TRPO experts (experts/<robot>/expert.ckpt, smoother and
# 1.4-3x more predictable than the paper's experts), the appendix's sizes recorded as whole
# episodes, split by trajectory (20% of the episodes held out), per-dimension normalisation.
source:
  expert: expert
  split: trajectory
  normalization: per_dimension
