# Derailment risk 4: a wheel that climbs (docs/scenarios.md, "Derailment risk").
# As derail_nadal_R50 with the outer rail dropping 40 mm at 1:75 over 3 m: the leading
# outer wheel climbs its flange to the tip and the run stops there, cleanly, with the
# wheel, time and chainage in the message and in the recording's run_end metadata.
name: "derail_climb_R50"
description: "one bogie, R 50 m, 15 km/h, mu 0.5, outer rail twisted 1:75 over 3 m: flange climb"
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
  - {type: twist, chainage_m: 14.0, length_m: 3.0, gradient: "1:75", hold_m: 10.0, rail: right}
irregularities: {quality: none}
sensors: {rate_hz: 100, anti_alias: true, noise: false}
topology: one_bogie
