# Factor study: `paper` with one change, the expert: this project's experts of the paper's
# kind (trained under gym's protocol with a 64-64 tanh MLP, deployed at frame skip 1).
source:
  expert: gym_skip
  split: window
  record_transitions: 50000
  normalization: scalar
