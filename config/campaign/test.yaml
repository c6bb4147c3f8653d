# Test runs of the evaluation campaign (docs/evaluation.md, "The campaign").
# Used for nothing but the final figures: no coefficient is fitted and no model,
# basis or tuning is chosen on them. The demo's verdict, the README's figures and
# the alarm validation are computed on these runs only.
#
# Schema: calibration.yaml. Sensor noise (own seed per run) on in every run but the
# paper's S1-S4, which stay noise-free as in the paper (compared with its tables).
role: test
defaults:
  sensors: {noise: true}
runs:
  # the paper's scenarios, noise-free (Table 2)
  - {name: S1, class: paper, from: S1, changes: {sensors: {noise: false}}}
  - {name: S2, class: paper, from: S2, changes: {sensors: {noise: false}}}
  - {name: S3, class: paper, from: S3, changes: {sensors: {noise: false}}}
  - {name: S4, class: paper, from: S4, changes: {sensors: {noise: false}}}
  # smooth track inside the grid's range, both hands
  - name: T_smooth_R130_V24_h20_L
    class: smooth
    from: S4
    changes: {speed_kmh: 24, track: {radius_m: 130, cant_mm: 20}, sensors: {seed: 201}}
  - name: T_smooth_R280_V16_h70_R
    class: smooth
    from: S1
    changes: {speed_kmh: 16, track: {radius_m: 280, cant_mm: 70, hand: right}, sensors: {seed: 202}}
  - name: T_smooth_R95_V12_h0_R
    class: smooth
    from: S2
    changes: {speed_kmh: 12, track: {radius_m: 95, hand: right}, sensors: {seed: 203}}
  # off the grid: R 50-60 m, R 500+ m, speeds above 30 km/h
  - name: T_offgrid_R50_V12_h0_L
    class: off_grid
    from: S2
    changes:
      speed_kmh: 12
      track: {radius_m: 50, lead_in_m: 15.0, transition_m: 10.0, arc_m: 30.0, run_out_m: 20.0}
      sensors: {seed: 204}
  - name: T_offgrid_R60_V16_h0_R
    class: off_grid
    from: S2
    changes:
      speed_kmh: 16
      track: {radius_m: 60, hand: right, lead_in_m: 15.0, transition_m: 10.0, arc_m: 30.0, run_out_m: 20.0}
      sensors: {seed: 205}
  - name: T_offgrid_R520_V30_h30_L
    class: off_grid
    from: S3
    changes: {speed_kmh: 30, track: {radius_m: 520, cant_mm: 30}, sensors: {seed: 206}}
  - name: T_offgrid_R800_V35_h25_R
    class: off_grid
    from: S3
    changes: {speed_kmh: 35, track: {radius_m: 800, cant_mm: 25, hand: right}, sensors: {seed: 207}}
  # cant excess (d = -96 mm) and deficiency (d = +142 mm) beyond the grid
  - name: T_cant_excess_R300_V10_h100_L
    class: cant
    from: S1
    changes: {speed_kmh: 10, track: {radius_m: 300, cant_mm: 100}, sensors: {seed: 208}}
  - name: T_cant_def_R90_V33_h0_R
    class: cant
    from: S4
    changes: {speed_kmh: 33, track: {radius_m: 90, hand: right}, sensors: {seed: 209}}
  # friction 0.15-0.5
  - name: T_mu018_R140_V20_h20_L
    class: friction
    from: S4
    changes: {speed_kmh: 20, friction: 0.18, track: {radius_m: 140, cant_mm: 20}, sensors: {seed: 210}}
  - name: T_mu045_R100_V18_h0_R
    class: friction
    from: S4
    changes: {speed_kmh: 18, friction: 0.45, track: {radius_m: 100, hand: right}, sensors: {seed: 211}}
  - name: T_mu025_R250_V25_h52_L
    class: friction
    from: S3
    changes: {friction: 0.25, track: {radius_m: 250}, sensors: {seed: 212}}
  # sensor rates 10-50 Hz
  - name: T_rate10_S2
    class: rate
    from: S2
    changes: {sensors: {rate_hz: 10, seed: 213}}
  - name: T_rate10_R180_V20_h40_R
    class: rate
    from: S3
    changes: {speed_kmh: 20, track: {radius_m: 180, cant_mm: 40, hand: right}, sensors: {rate_hz: 10, seed: 214}}
  - name: T_rate50_R120_V22_h10_L
    class: rate
    from: S4
    changes: {speed_kmh: 22, track: {radius_m: 120, cant_mm: 10}, sensors: {rate_hz: 50, seed: 215}}
  # irregular track of a good class with sensor bias (100 Hz and 10 Hz)
  - name: T_good_bias_R140_V20_h20_L
    class: irregular
    from: S4
    changes:
      speed_kmh: 20
      track: {radius_m: 140, cant_mm: 20}
      irregularities: {quality: good, seed: 11}
      sensors: {seed: 216, accelerometer: {bias: 0.05}, displacement: {bias: 5.0e-5}}
  - name: T_good_bias_R300_V25_h52_R
    class: irregular
    from: S3
    changes:
      track: {hand: right}
      irregularities: {quality: good, seed: 12}
      sensors: {seed: 217, accelerometer: {bias: -0.05}, displacement: {bias: -5.0e-5}}
  - name: T_vgood_bias_R110_V18_h0_L
    class: irregular
    from: S4
    changes:
      speed_kmh: 18
      track: {radius_m: 110}
      irregularities: {quality: very_good, seed: 13}
      sensors: {seed: 218, accelerometer: {bias: 0.05}, displacement: {bias: 5.0e-5}}
  - name: T_good_bias_rate10_R200_V20_h40_R
    class: irregular
    from: S3
    changes:
      speed_kmh: 20
      track: {radius_m: 200, cant_mm: 40, hand: right}
      irregularities: {quality: good, seed: 14}
      sensors: {rate_hz: 10, seed: 219, accelerometer: {bias: 0.05}, displacement: {bias: 5.0e-5}}
  # worse track (no goal; reported)
  - name: T_qn1_R150_V20_h30_L
    class: irregular_poor
    from: S3
    changes:
      speed_kmh: 20
      track: {radius_m: 150, cant_mm: 30}
      irregularities: {quality: qn1, seed: 15}
      sensors: {seed: 220}
  - name: T_poor_R250_V22_h40_R
    class: irregular_poor
    from: S3
    changes:
      speed_kmh: 22
      track: {radius_m: 250, cant_mm: 40, hand: right}
      irregularities: {quality: poor, seed: 16}
      sensors: {seed: 221}
  # derailment risk (alarms): the files of config/scenarios, with sensor noise
  - {name: T_derail_R50_dry, class: derailment, from: derail_R50_dry, changes: {sensors: {seed: 222}}}
  - {name: T_derail_R60_twist_entry, class: derailment, from: derail_R60_twist_entry, changes: {sensors: {seed: 223}}}
  - {name: T_unloading_twisted_track, class: derailment, from: unloading_twisted_track, changes: {sensors: {seed: 224}}}
  - {name: T_derail_nadal_R50, class: derailment, from: derail_nadal_R50, changes: {sensors: {seed: 225}}}
  - {name: T_derail_climb_R50, class: derailment, from: derail_climb_R50, changes: {sensors: {seed: 226}}}
