# Derailment risk 1: a low-speed tight curve on dry rail (docs/scenarios.md, "Derailment risk").
# R 50 m without cant at 15 km/h (uncompensated 0.35 m/s^2), friction 0.5 on tread and
# flange (dry rail, no lubrication): the leading outer wheels run in flange contact at a
# large angle of attack, the largest quasi-static Y/Q of this set without a track defect.
name: "derail_R50_dry"
description: "R 50 m, no cant, 15 km/h, dry rail (mu 0.5), left-hand; tram"
speed_kmh: 15
track:
  lead_in_m: 15.0
  transition_m: 10.0       # short clothoid, as on tram lines
  arc_m: 30.0
  radius_m: 50
  hand: left
  cant_mm: 0
  run_out_m: 20.0          # the whole tram back on tangent
friction: 0.5
irregularities: {quality: none}
sensors: {rate_hz: 100, anti_alias: true, noise: false}
topology: tram
