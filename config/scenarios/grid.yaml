# Calibration grid for the surrogate and distribution coefficients
# (docs/physics.md sections 5-6), on the radii and speeds of the paper's line.
# Schema and expansion: docs/scenarios.md ("Grid files"); Python:
# wr_force_monitor.sim.scenario.expand_grid("config/scenarios/grid.yaml").
#
# Runs = radii_m x speeds_kmh x cant_mm, tangent once per speed with cant 0,
# canted curves whose cant deficiency d = 11.8 V^2 / R - h [mm] falls below
# min_cant_deficiency_mm skipped. Names: grid_R300_V15_h52, grid_T_V20, ...
# This grid: 4 radii x 5 speeds x 3 cants = 60 curves, minus the 10 with
# d < -75 mm, plus 5 tangent runs = 55 runs of 16-47 s simulated each.
name: "grid"
grid:
  radii_m: [89, 150, 240, 300, "tangent"]
  speeds_kmh: [10, 15, 20, 25, 30]
  cant_mm: [0, 52, 100]
  hand: left
  min_cant_deficiency_mm: -75.0
base:                      # every run: a scenario without name / speed_kmh
  track:
    lead_in_m: 25.0
    transition_m: 20.0
    arc_m: 40.0
    run_out_m: 25.0
  friction: 0.32
  irregularities: {quality: none, seed: 1}
  sensors: {rate_hz: 100, anti_alias: true, noise: false, seed: 11}
  integrator: {step_s: auto, jacobian_interval: 1}
  topology: tram
