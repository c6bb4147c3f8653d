# Paper scenario S1 on embedded grooved track: the same run as S1.yaml (Table 2) with a
# tram wheel on Ri60N grooved rails (docs/scenarios.md, "Grooved track"; profiles in
# docs/contact-geometry.md) on embedded track (track.structure: embedded).
# Schema: docs/scenarios.md. Tangent before and after the curve; 20 m clothoids
# with linear cant ramps; the arc (50 m) is long enough for the whole tram
# (19 m between first and last wheelset) to curve steadily for several seconds.
name: "G1"
description: "grooved track, Table 2 S1: 15 km/h, R 300 m, cant 52 mm, left-hand curve, tram wheel on Ri60N"
speed_kmh: 15
track:
  lead_in_m: 25.0        # first wheelset starts here at chainage 0
  transition_m: 20.0     # clothoid, curvature and cant linear in chainage
  arc_m: 50.0
  radius_m: 300
  hand: left
  cant_mm: 52            # on the outer (right) rail
  run_out_m: 25.0
  structure: embedded    # rails in an elastomer compound in a slab (sim/data/track_structures.yaml)
friction: 0.32
contact:                 # the vehicle file's S1002 / 60E1 1:40 replaced by
  wheel_profile: tram    # the tram wheel (built in, assumed profile)
  rail_profile: Ri60N    # the grooved rail with its check lip
  rail_inclination: 0.0 # embedded rails stand upright
  flange_back_m: 1.380   # tram wheelset back-to-back (assumed)
irregularities:
  quality: none          # none, very_good, good, qn1, poor (EN 13848 D1 sigma; docs/scenarios.md)
  seed: 1
sensors:
  rate_hz: 100
  anti_alias: true       # Butterworth, order 4, at cutoff_fraction * rate_hz
  cutoff_fraction: 0.4
  noise: false           # true: add bias, white noise and quantisation below
  seed: 11
  accelerometer: {noise_std: 0.02, bias: 0.0, quantum: 0.0}      # m/s^2
  gyroscope: {noise_std: 1.0e-4, bias: 0.0, quantum: 0.0}        # rad/s
  displacement: {noise_std: 2.0e-5, bias: 0.0, quantum: 1.0e-5}  # m
  displacement_rate: {noise_std: 1.0e-3, bias: 0.0, quantum: 0.0}  # m/s
  speed: {noise_std: 0.01, bias: 0.0, quantum: 0.0}              # m/s
start_time_s: 1767225600.0   # 2026-01-01T00:00:00Z
integrator:
  step_s: auto           # from the contact stiffness (docs/reference-model.md)
  jacobian_interval: 1
topology: tram           # tram or one_bogie
