# Derailment risk 2: a twist at a curve entry (docs/scenarios.md, "Derailment risk").
# R 60 m at 15 km/h on dry rail (mu 0.45); the outer (right) rail drops 20 mm at 1:150
# over 3 m where the clothoid begins and rises again at the same gradient 6 m on: the
# leading outer wheel of each bogie is unloaded while it starts to take the flange force.
name: "derail_R60_twist_entry"
description: "R 60 m, 15 km/h, mu 0.45, outer rail twisted 1:150 over 3 m at the curve entry; tram"
speed_kmh: 15
track:
  lead_in_m: 15.0
  transition_m: 10.0
  arc_m: 30.0
  radius_m: 60
  hand: left
  cant_mm: 0
  run_out_m: 20.0
friction: 0.45
track_features:
  - {type: twist, chainage_m: 15.0, length_m: 3.0, gradient: "1:150", hold_m: 6.0, rail: right}
irregularities: {quality: none}
sensors: {rate_hz: 100, anti_alias: true, noise: false}
topology: tram
