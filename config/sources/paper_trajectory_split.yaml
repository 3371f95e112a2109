# Factor study: `paper` with one change, the data protocol: the appendix's sizes recorded as
# whole episodes and split by trajectory (20% of the episodes held out).
source:
  expert: cs294
  split: trajectory
  normalization: scalar
