# The thesis circle (5.3.2) at 1.5 kg under the thesis gust, largest level (Fig. 5.21, docs/reproduction.md):
# D = A sin(0.1 t) per axis with |D_x| <= 2, |D_y| <= 3, |D_z| <= 5 m/s^2.
# Other levels: --set wind.amplitude=[0.5,1.5,3.5] or [1,2,4]. A wind.png figure is written.
description: "Thesis circle under the thesis gust, largest level"
controller: bsmc
trajectory: {type: circle, cx: 0, cy: 0.5, radius: 0.5, period: 40, z: 3}
wind: {type: gust, amplitude: [2, 3, 5], omega: 0.1, phase: [0, 0, 0]}
actuation: ideal
duration: 50
initial: {position: [0, 0, 0], euler: [0, 0, 0.5]}
switching:
  position: {function: sat, boundary: 0.1}
  attitude: sign
video: {camera: chase}
