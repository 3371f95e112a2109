# The test arm with a task: bring the fingertip to the target (minus their distance, a small
# control cost), for `copycat train-expert --robot` (TRPO on a robot file's reward).
robot:
  name: three_link_arm_reach
  model: three_link_arm.xml
  control_period_s: 0.01
  observe: [shoulder, elbow, wrist, target_x, target_y]
  command:
    - {actuator: shoulder_motor, kind: effort, low: -1, high: 1}
    - {actuator: elbow_motor, kind: effort, low: -1, high: 1}
    - {actuator: wrist_motor, kind: effort, low: -0.5, high: 0.5}
  episode_steps: 200
  reset_noise: 0.01
  task:
    site_distance: {from: fingertip, to: target, weight: 1}
    control_cost: 0.01
