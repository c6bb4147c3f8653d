# Wheel unloading on a twisted track (docs/scenarios.md, "Derailment risk"), and one
# example of each explicit track feature. Tangent track at 10 km/h:
#  - 20 m: the left rail drops 20 mm at 1:150 over 3 m and rises again after 6 m (each
#    bogie's leading left / trailing right wheels unload in turn, EN 14363's twist case);
#  - 45 m: a dipped weld, 1.5 mm deep over 1 m, on both rails;
#  - 55 m: a cant-ramp kink, the cross level rising at 1:400 for 4 m and falling back.
name: "unloading_twisted_track"
description: "tangent, 10 km/h, twist 1:150 over 3 m, dipped weld 1.5 mm, cant kink 1:400; tram"
speed_kmh: 10
track:
  tangent: true
  lead_in_m: 90.0
  run_out_m: 0.0
friction: 0.4
track_features:
  - {type: twist, chainage_m: 20.0, length_m: 3.0, gradient: "1:150", hold_m: 6.0, rail: left}
  - {type: dipped_weld, chainage_m: 45.0, length_m: 1.0, depth_mm: 1.5, rail: both}
  - {type: cant_kink, chainage_m: 55.0, length_m: 4.0, gradient_change: "1:400", rail: right}
irregularities: {quality: none}
sensors: {rate_hz: 100, anti_alias: true, noise: false}
topology: tram
