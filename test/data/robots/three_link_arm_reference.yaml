# A scripted reference for the test arm (control/reference.h): the shoulder on a sinusoid,
# the elbow through waypoints; the wrist is held.
reference:
  kp: 4.0
  kd: 0.4
  joints:
    - {joint: shoulder, amplitude: 0.6, frequency_hz: 0.4}
    - {joint: elbow, times: [0, 2, 4], positions: [0, 0.6, 0]}
