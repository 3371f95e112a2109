robot:
  name: three_link_arm
  model: three_link_arm.xml
  control_period_s: 0.01
  observe:
    - shoulder
    - elbow
    - wrist
    - target_x
    - target_y
  observe_velocities:
    []
  command:
    - actuator: shoulder_motor
      kind: effort
      low: -1
      high: 1
    - actuator: elbow_motor
      kind: effort
      low: -1
      high: 1
    - actuator: wrist_motor
      kind: effort
      low: -0.5
      high: 0.5
  episode_steps: 1000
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
