# hopper under the paper's protocol (DESIGN §5): frame skip 1, limit 500 x gym skip,
# reward / gym skip. Keys: see copycat::sim::EnvOptions (include/copycat/sim/env.h).
env:
  robot: hopper
  protocol: paper
  frame_skip: 0          # 0 = the protocol's
  max_episode_steps: 0   # 0 = the protocol's
  contact_forces: mujoco150
  clip_actions: false
