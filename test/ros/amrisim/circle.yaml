# nasmc_node overrides of the AMRISim circle rostest: the reference of
# config/scenarios/circle.yaml (radius 1 m from the origin heading +x) at
# the pentagon's 0.2 m/s.
trajectory:
  type: circle
  radius: 1.0
  speed: 0.2
