# The test arm with 3 s episodes (300 ticks), so that a short recording of the sim holds many of
# them, with its wrist left passive (the shoulder and the elbow are commanded) and the target
# not observed (its reset velocity makes it drift with time, a clock a policy would copy from).
robot:
  name: three_link_arm_short
  model: three_link_arm.xml
  control_period_s: 0.01
  observe:
    - shoulder
    - elbow
    - wrist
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
  episode_steps: 300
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
