# A user path: minimum-jerk segments through waypoints [t, x, y, z] (s, m), stopping at each
# (zero velocity and acceleration), held after the last. Take off, a box at 2 m, land above the
# origin at 0.5 m.
description: "Waypoint path: take-off, a 2 m box, return"
controller: bsmc
trajectory:
  type: waypoints
  points:
    - [0, 0, 0, 0]
    - [3, 0, 0, 2]
    - [6, 2, 0, 2]
    - [9, 2, 2, 2]
    - [12, 0, 2, 2]
    - [15, 0, 0, 2]
    - [18, 0, 0, 0.5]
duration: 20
initial: {position: [0, 0, 0], euler: [0, 0, 0]}
switching:
  position: {function: sat, boundary: 0.1}
  attitude: sign
video: {camera: fixed}
