# Thesis §5.4.3 (Figs. 5.32-5.36): the circle under the largest thesis gust (|D| <= 2, 3, 5
# m/s^2) at masses 0.5-12 kg, 50 s.
base: ../scenarios/circle.yaml
set: {duration: 50}
plant: mujoco
grid:
  mass: [0.5, 1.5, 5, 10, 12]
  wind: [thesis3]
figures: {overlay: mass}
