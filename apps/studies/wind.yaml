# Thesis §5.4.2 (Table 5-4, Figs. 5.27-5.31): the circle at 1.5 kg under the three thesis gust
# levels (D = A sin(0.1 t), docs/reproduction.md) and without wind, 50 s.
base: ../scenarios/circle.yaml
set: {duration: 50}
plant: mujoco
grid:
  wind: [none, thesis1, thesis2, thesis3]
figures: {overlay: wind}
