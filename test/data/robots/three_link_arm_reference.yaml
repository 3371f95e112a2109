# A scripted reference for the test arm (control/reference.h): the shoulder on a sinusoid, the
# elbow through waypoints, the wrist held at 0 with its own small gains. The gains keep the
# PD law smooth at the 10 ms control period: with kd 0.4 on the 0.1 kg wrist the damping term
# flipped the command between its limits every period (kd x period / inertia about 6).
reference:
  kp: 1.5
  kd: 0.1
  joints:
    - {joint: shoulder, amplitude: 0.6, frequency_hz: 0.4}
    - {joint: elbow, times: [0, 2, 4], positions: [0, 0.6, 0]}
    - {joint: wrist, offset: 0, kp: 0.2, kd: 0.01}
