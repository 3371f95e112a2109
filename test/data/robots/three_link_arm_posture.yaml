# A reference for the test arm (three_link_arm_short.yaml) that is a state feedback (control/reference.h): every joint to a
# fixed posture, whatever the time, so that a policy that sees only joint positions can learn it
# from demonstrations (a sinusoid in time cannot be told from the positions alone). Each
# episode of the sim is a step response from its reset to the posture.
reference:
  kp: 1.5
  kd: 0.1
  joints:
    - {joint: shoulder, offset: 0.8}
    - {joint: elbow, offset: -0.6}
