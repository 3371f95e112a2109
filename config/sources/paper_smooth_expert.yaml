# Factor study: `paper` with one change, the expert: this project's own TRPO experts
# (experts/<robot>/expert.ckpt, the `smooth` source's).
source:
  expert: expert
  split: window
  record_transitions: 50000
  normalization: scalar
