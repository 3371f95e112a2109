# half_cheetah for policy_node ~io:=standard (docs/your_robot.md): the joints of the paper's positions
# observation (qpos without rootx, in the model's order) and every actuator, at the paper
# protocol's frame skip 1 (the control period is the timestep). A policy trained on the gym
# robot drives sim_node _robot:=half_cheetah through joint_states and command with it. No task: the
# gym robot's own reward is sim_node's, not this file's.
robot:
  name: half_cheetah
  model: ../../models/half_cheetah.xml
  control_period_s: 0.01
  observe:
    - rootz
    - rooty
    - bthigh
    - bshin
    - bfoot
    - fthigh
    - fshin
    - ffoot
  observe_velocities:
    []
  command:
    - actuator: bthigh
      kind: effort
      low: -1
      high: 1
    - actuator: bshin
      kind: effort
      low: -1
      high: 1
    - actuator: bfoot
      kind: effort
      low: -1
      high: 1
    - actuator: fthigh
      kind: effort
      low: -1
      high: 1
    - actuator: fshin
      kind: effort
      low: -1
      high: 1
    - actuator: ffoot
      kind: effort
      low: -1
      high: 1
  episode_steps: 2500
  reset_noise: 0.01
  task:
    forward_velocity:
      body: ""
      weight: 1
    site_distance:
      from: ""
      to: ""
      weight: 1
    control_cost: 0
    alive_bonus: 0
    terminate_outside:
      []
