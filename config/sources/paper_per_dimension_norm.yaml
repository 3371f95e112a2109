# Factor study: `paper` with one change, the normalisation: per input dimension.
source:
  expert: cs294
  split: window
  record_transitions: 50000
  normalization: per_dimension
