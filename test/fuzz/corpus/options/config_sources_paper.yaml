# The paper's setup (the default source; experiment/source.h). The authors' own experts
# (Berkeley CS294 homework-1, imported by scripts/import_cs294_experts.py) deployed at frame
# skip 1, the appendix's sizes as training windows (Hopper/Walker2d 20k, Humanoid 200k,
# Ant/HalfCheetah/Reacher 1k), and the authors' data protocol where the paper's text is
# silent: record >= 50k transitions, split by window at random (seed 0: 20k training and
# max(640, 0.2 x 20k) test windows for Hopper), one scalar mean/std over a batch of 640.
source:
  expert: cs294
  split: window
  record_transitions: 50000
  normalization: scalar
