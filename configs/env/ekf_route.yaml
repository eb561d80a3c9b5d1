# The paper's route A-H (Table II) driven by a simulated Pioneer-3DX, scenes 1 (open sky) and 2 (obstructions).
# Every field and its meaning: irobotics/estimation/config.py (EkfRouteConfig)
defaults:
  - ekf_route_schema
  - _self_
