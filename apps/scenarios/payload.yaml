# The thesis circle flown by the airframe with a rigid 0.5 kg payload hung 0.15 m below the hub
# (models/quadrotor_payload.xml). Both the plant and the controller read mass and inertia from
# the MJCF: the controller sees 2.0 kg total and the combined inertia about the COM.
# No `mass:` key (none of the shipped scenarios has one): the model's masses are flown; a `mass:`
# key would override the frame body's mass (the payload adds to it).
description: "Thesis circle with a 0.5 kg payload body (edit the MJCF to change it)"
model: ../../models/quadrotor_payload.xml
controller: bsmc
trajectory: {type: circle, cx: 0, cy: 0.5, radius: 0.5, period: 40, z: 3}
duration: 50
initial: {position: [0, 0, 0], euler: [0, 0, 0.5]}
switching:
  position: {function: sat, boundary: 0.1}
  attitude: sign
video: {camera: chase}
