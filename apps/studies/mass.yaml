# Thesis §5.4.1 (Table 5-3, Figs. 5.22-5.26): the circle at masses 0.5-18 kg, no wind, BSMC with
# the Table 5-2 gains, ideal actuation, 50 s. The controller is told the true mass (docs/contracts.md).
base: ../scenarios/circle.yaml
set: {duration: 50}
plant: mujoco
grid:
  mass: [0.5, 1.5, 10, 15, 18]
figures: {overlay: mass}
