# Grooved track in a tight curve: R 50 m without cant at 15 km/h, tram wheel on Ri60N
# (docs/scenarios.md, "Grooved track"), gauge widened by 5 mm to 1440 mm as in tight
# tram curves: the outer flanges get 2.5 mm more play and the inner rail's check face
# comes 2.5 mm nearer the inner wheel's back, which now bears on it and guides the
# wheelset (check-face force in the truth: /truth/ws<i>/contact_detail,
# left/right_check_normal_n).
name: "G5_R50"
description: "grooved track, R 50 m, no cant, 15 km/h, left-hand, tram wheel on Ri60N; tram"
speed_kmh: 15
track:
  lead_in_m: 15.0
  transition_m: 10.0
  arc_m: 30.0
  radius_m: 50
  hand: left
  cant_mm: 0
  run_out_m: 20.0
  structure: embedded    # rails in an elastomer compound in a slab (sim/data/track_structures.yaml)
friction: 0.32
contact:
  wheel_profile: tram
  rail_profile: Ri60N
  rail_inclination: 0.0
  flange_back_m: 1.380
  gauge_mm: 1440.0          # widened 5 mm in the tight curve (assumed)
irregularities: {quality: none}
sensors: {rate_hz: 100, anti_alias: true, noise: false}
topology: tram
