# Calibration runs of the evaluation campaign (docs/evaluation.md, "The campaign").
# The surrogate and distribution coefficients are fitted on these runs and on nothing
# else. Validation runs (validation.yaml) choose between models and bases; test runs
# (test.yaml) give the final figures and take part in no choice.
#
# Schema (wr_force_monitor.evaluation.campaign_files): `grids` names grid files of
# config/scenarios (sim.scenario.expand_grid: every run of the grid); every entry of
# `runs` is one scenario: `from` a scenario file of config/scenarios (its stem), with
# `changes` merged into its mapping key by key, a `name` unique over the three files
# and the condition class it belongs to (evaluation/conditions.py).
role: calibration
grids:
  - grid.yaml              # 55 runs: R 89-300 m and tangent, 10-30 km/h, cant 0-100 mm, mu 0.32
runs:
  # the tightest radius of the line (tram curves down to R 50 m): below R 89 m the creep
  # split's regression in 1/R extrapolated, and the trailing wheelsets' inner flange
  # contact grows there (docs/distribution.md, "Tight curves"); grid geometry, mu 0.32
  - name: C_R50_V10_h0
    class: off_grid
    from: S2
    changes: {speed_kmh: 10, track: {radius_m: 50}}
  - name: C_R50_V15_h0
    class: off_grid
    from: S2
    changes: {speed_kmh: 15, track: {radius_m: 50}}
  - name: C_R50_V20_h0
    class: off_grid
    from: S2
    changes: {speed_kmh: 20, track: {radius_m: 50}}
  # friction off the grid's 0.32, at three grid points (the creep split depends on mu):
  # for a friction-aware fit; the default calibration pools them with the grid
  - name: C_mu020_R89_V15_h0
    class: friction
    from: S2
    changes: {friction: 0.20}
  - name: C_mu020_R300_V25_h52
    class: friction
    from: S3
    changes: {friction: 0.20}
  - name: C_mu045_R89_V15_h0
    class: friction
    from: S2
    changes: {friction: 0.45}
  - name: C_mu045_R300_V25_h52
    class: friction
    from: S3
    changes: {friction: 0.45}
