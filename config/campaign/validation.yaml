# Validation runs of the evaluation campaign (docs/evaluation.md, "The campaign").
# They choose models, bases and tuning (the demo's candidate comparison; estimator
# changes are kept only if these runs improve) and are never calibrated on. No test
# run (test.yaml) repeats one of them: other speeds, radii, cants, seeds.
#
# Schema: calibration.yaml. Sensor noise (with its own seed per run) is on in every
# run: the issue's goals are judged with noise. Bias, where named: accelerometers
# 0.05 m/s^2, displacement sensors 50 um (every sensor of the kind, same sign).
role: validation
defaults:                  # merged into every run before its own changes
  sensors: {noise: true}
runs:
  # smooth track inside the grid's range, both hands
  - name: V_smooth_R150_V20_h30_L
    class: smooth
    from: S3
    changes: {speed_kmh: 20, track: {radius_m: 150, cant_mm: 30}, sensors: {seed: 101}}
  - name: V_smooth_R200_V22_h40_R
    class: smooth
    from: S3
    changes: {speed_kmh: 22, track: {radius_m: 200, cant_mm: 40, hand: right}, sensors: {seed: 102}}
  # off the grid: tight tram curves, large radius, high speed
  - name: V_offgrid_R55_V14_h0_L
    class: off_grid
    from: S2
    changes:
      speed_kmh: 14
      track: {radius_m: 55, cant_mm: 0, lead_in_m: 15.0, transition_m: 10.0, arc_m: 30.0, run_out_m: 20.0}
      sensors: {seed: 103}
  - name: V_offgrid_R600_V30_h20_L
    class: off_grid
    from: S3
    changes: {speed_kmh: 30, track: {radius_m: 600, cant_mm: 20}, sensors: {seed: 104}}
  - name: V_offgrid_R180_V34_h60_R
    class: off_grid
    from: S3
    changes: {speed_kmh: 34, track: {radius_m: 180, cant_mm: 60, hand: right}, sensors: {seed: 105}}
  # cant excess (d = 11.8 V^2/R - h = -113 mm) and deficiency (d = +129 mm) beyond the grid
  - name: V_cant_excess_R260_V12_h120_L
    class: cant
    from: S1
    changes: {speed_kmh: 12, track: {radius_m: 260, cant_mm: 120}, sensors: {seed: 106}}
  - name: V_cant_def_R100_V33_h0_R
    class: cant
    from: S4
    changes: {speed_kmh: 33, track: {radius_m: 100, cant_mm: 0, hand: right}, sensors: {seed: 107}}
  # friction 0.15-0.5
  - name: V_mu015_R150_V20_h30_L
    class: friction
    from: S3
    changes: {speed_kmh: 20, friction: 0.15, track: {radius_m: 150, cant_mm: 30}, sensors: {seed: 108}}
  - name: V_mu050_R120_V18_h0_R
    class: friction
    from: S4
    changes: {speed_kmh: 18, friction: 0.50, track: {radius_m: 120, hand: right}, sensors: {seed: 109}}
  # sensor rates below 100 Hz (the anti-alias filter follows the rate)
  - name: V_rate10_R150_V20_h30_L
    class: rate
    from: S3
    changes: {speed_kmh: 20, track: {radius_m: 150, cant_mm: 30}, sensors: {rate_hz: 10, seed: 110}}
  - name: V_rate25_R240_V25_h52_R
    class: rate
    from: S3
    changes: {track: {radius_m: 240, hand: right}, sensors: {rate_hz: 25, seed: 111}}
  # irregular track of a good class with sensor bias
  - name: V_good_bias_R120_V20_h0_L
    class: irregular
    from: S4
    changes:
      speed_kmh: 20
      track: {radius_m: 120}
      irregularities: {quality: good, seed: 5}
      sensors:
        seed: 112
        accelerometer: {bias: 0.05}
        displacement: {bias: 5.0e-5}
  - name: V_vgood_bias_R260_V22_h45_R
    class: irregular
    from: S1
    changes:
      speed_kmh: 22
      track: {radius_m: 260, cant_mm: 45, hand: right}
      irregularities: {quality: very_good, seed: 6}
      sensors:
        seed: 113
        accelerometer: {bias: -0.05}
        displacement: {bias: -5.0e-5}
  - name: V_good_bias_rate10_R150_V20_h30_L
    class: irregular
    from: S3
    changes:
      speed_kmh: 20
      track: {radius_m: 150, cant_mm: 30}
      irregularities: {quality: good, seed: 7}
      sensors:
        rate_hz: 10
        seed: 114
        accelerometer: {bias: 0.05}
        displacement: {bias: 5.0e-5}
  # worse track (no goal; reported)
  - name: V_qn1_R200_V20_h40_L
    class: irregular_poor
    from: S3
    changes:
      speed_kmh: 20
      track: {radius_m: 200, cant_mm: 40}
      irregularities: {quality: qn1, seed: 8}
      sensors: {seed: 115}
  # derailment risk (alarms): variants of the files in config/scenarios
  - name: V_derail_R55_dry
    class: derailment
    from: derail_R50_dry
    changes: {speed_kmh: 14, track: {radius_m: 55}, sensors: {seed: 116}}
  - name: V_twist_entry_R65
    class: derailment
    from: derail_R60_twist_entry
    changes: {speed_kmh: 14, track: {radius_m: 65}, sensors: {seed: 117}}
  # flange climb in the truth (the only validation positives of the Nadal criterion; the
  # two runs above stay below it): variants of the one-bogie twist scenarios
  - name: V_derail_climb_R52
    class: derailment
    from: derail_climb_R50
    changes: {speed_kmh: 14, track: {radius_m: 52}, sensors: {noise: true, seed: 118}}
  - name: V_derail_nadal_R48
    class: derailment
    from: derail_nadal_R50
    changes: {speed_kmh: 16, track: {radius_m: 48}, sensors: {noise: true, seed: 119}}
