# Derailment risk 3: the truth Y/Q of a wheel above Nadal's limit for longer than the
# duration rule (docs/scenarios.md, "Derailment risk"; limit and rule docs/safety-assessment.md).
# The leading bogie (one_bogie set-up) in R 50 m at 15 km/h on dry rail (mu 0.5); in the
# arc the outer (right) rail drops 30 mm at 1:100 over 3 m: the leading outer wheel, in
# flange contact, is unloaded while its flange force stays. Its Y/Q exceeds Nadal's
# 0.947 (70 deg flank, mu 0.5) for about 0.3 s and the wheel begins to rise on its
# flange (lift below 1 mm) but does not climb.
name: "derail_nadal_R50"
description: "one bogie, R 50 m, 15 km/h, mu 0.5, outer rail twisted 1:100 over 3 m in the arc"
speed_kmh: 15
track:
  lead_in_m: 8.0
  transition_m: 5.0
  arc_m: 20.0
  radius_m: 50
  hand: left
  cant_mm: 0
  run_out_m: 5.0
friction: 0.5
track_features:
  - {type: twist, chainage_m: 14.0, length_m: 3.0, gradient: "1:100", hold_m: 10.0, rail: right}
irregularities: {quality: none}
sensors: {rate_hz: 100, anti_alias: true, noise: false}
topology: one_bogie
