# walker2d for policy_node ~io:=standard (docs/your_robot.md): the joints of the paper's positions
# observation (qpos without rootx, in the model's order) and every actuator, at the paper
# protocol's frame skip 1 (the control period is the timestep). A policy trained on the gym
# robot drives sim_node _robot:=walker2d through joint_states and command with it. No task: the
# gym robot's own reward is sim_node's, not this file's.
robot:
  name: walker2d
  model: ../../models/walker2d.xml
  control_period_s: 0.002
  observe:
    - rootz
    - rooty
    - thigh_joint
    - leg_joint
    - foot_joint
    - thigh_left_joint
    - leg_left_joint
    - foot_left_joint
  observe_velocities:
    []
  command:
    - actuator: thigh
      kind: effort
      low: -1
      high: 1
    - actuator: leg
      kind: effort
      low: -1
      high: 1
    - actuator: foot
      kind: effort
      low: -1
      high: 1
    - actuator: thigh_left
      kind: effort
      low: -1
      high: 1
    - actuator: leg_left
      kind: effort
      low: -1
      high: 1
    - actuator: foot_left
      kind: effort
      low: -1
      high: 1
  episode_steps: 2000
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
