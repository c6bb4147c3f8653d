# Written by `wr-force-monitor demo` (docs/evaluation.md); `make calibrated-config`
# copies it to config/ita_tram.yaml. Comments on every key: the base file and
# docs/parameters.md.
# Base parameters: ita_tram_paper.yaml
# Calibrated on: grid_R89_V10_h0, grid_R89_V10_h52, grid_R89_V15_h0, grid_R89_V15_h52, grid_R89_V15_h100, grid_R89_V20_h0, grid_R89_V20_h52, grid_R89_V20_h100, grid_R89_V25_h0, grid_R89_V25_h52, grid_R89_V25_h100, grid_R89_V30_h0, grid_R89_V30_h52, grid_R89_V30_h100, grid_R150_V10_h0, grid_R150_V10_h52, grid_R150_V15_h0, grid_R150_V15_h52, grid_R150_V20_h0, grid_R150_V20_h52, grid_R150_V20_h100, grid_R150_V25_h0, grid_R150_V25_h52, grid_R150_V25_h100, grid_R150_V30_h0, grid_R150_V30_h52, grid_R150_V30_h100, grid_R240_V10_h0, grid_R240_V10_h52, grid_R240_V15_h0, grid_R240_V15_h52, grid_R240_V20_h0, grid_R240_V20_h52, grid_R240_V25_h0, grid_R240_V25_h52, grid_R240_V25_h100, grid_R240_V30_h0, grid_R240_V30_h52, grid_R240_V30_h100, grid_R300_V10_h0, grid_R300_V10_h52, grid_R300_V15_h0, grid_R300_V15_h52, grid_R300_V20_h0, grid_R300_V20_h52, grid_R300_V25_h0, grid_R300_V25_h52, grid_R300_V30_h0, grid_R300_V30_h52, grid_R300_V30_h100, grid_T_V10, grid_T_V15, grid_T_V20, grid_T_V25, grid_T_V30
# Chosen on held-out runs (HO_clean, HO_noise, HO_noise_bias, HO_irregular, OUT_speed, OUT_radius, OUT_cant, OUT_friction): creep, per-wheelset, rich bases
# Uncertainty (model part): evaluation.calibration.fit_uncertainty on the same grid runs.
/**:
  ros__parameters:
    alarm_period_s: 1.0
    check_period_s: 0.05
    allow_runtime_safety_changes: false
    vehicle:
      name: ITA articulated tram (Bulduk & Metin 2025, Table 1)
      total_mass_kg: 35000.0
      wheel_radius_m: 0.35
      contact_spacing_m: 1.5
      rail_centre_distance_m: 1.5
      gauge_mm: 1435.0
      friction_coefficient: 0.32
      static_friction_coefficient: 0.4
      flange_angle_deg: 70.0
      bogie_distance_m: 8.6
      primary: {spring_spacing_m: 2.0, kz_n_per_m: 1200000.0, cz_n_s_per_m: 8000.0, ky_n_per_m: 5000000.0,
        cy_n_s_per_m: 4000.0, kx_n_per_m: 10000000.0}
      bogie: {half_wheelbase_m: 0.9, centre_height_above_axle_m: 0.05}
      wheelset_ids: [ws1, ws2, ws3, ws4, ws5, ws6]
      wheelsets:
        ws1: {bogie: bogie1, position_m: 0.0, static_spring_load_left_n: 18946.0, static_spring_load_right_n: 18946.0,
          mass_kg: 1100.0}
        ws2: {bogie: bogie1, position_m: 1.8, static_spring_load_left_n: 18946.0, static_spring_load_right_n: 18946.0,
          mass_kg: 1100.0}
        ws3: {bogie: bogie2, position_m: 8.6, static_spring_load_left_n: 31760.0, static_spring_load_right_n: 31760.0,
          mass_kg: 1100.0}
        ws4: {bogie: bogie2, position_m: 10.4, static_spring_load_left_n: 31760.0, static_spring_load_right_n: 31760.0,
          mass_kg: 1100.0}
        ws5: {bogie: bogie3, position_m: 17.2, static_spring_load_left_n: 18946.0, static_spring_load_right_n: 18946.0,
          mass_kg: 1100.0}
        ws6: {bogie: bogie3, position_m: 19.0, static_spring_load_left_n: 18946.0, static_spring_load_right_n: 18946.0,
          mass_kg: 1100.0}
      wheelset_mass_kg: 1100.0
    inputs: {axlebox_left_imu_topic: '{ws}/axlebox/left/imu', axlebox_right_imu_topic: '{ws}/axlebox/right/imu',
      deflection_topic: '{ws}/primary/deflection', bogie_imu_topic: '{bogie}/imu', speed_topic: speed,
      stamp_tolerance_s: 0.002, stale_timeout_s: 0.5, deflection_rates: estimate, nominal_rate_hz: 100.0,
      future_stamp_tolerance_s: 1.0, clock_reset_after_s: 2.0}
    track: {source: estimate, file: '', start_chainage_m: 0.0, curvature_noise_1_per_m: 0.0005, curvature_change_1_per_m2: 0.0005,
      min_speed_m_s: 1.0}
    plausibility: {max_axlebox_acceleration_m_s2: 2000.0, max_yaw_rate_rad_s: 3.0, max_deflection_m: 0.1,
      max_deflection_rate_m_s: 5.0, max_speed_m_s: 45.0}
    corrections:
      enabled: true
      full_weight_radius_m: 1000.0
      lateral:
        basis: [V2, V2_over_R, d, inv_R]
        coefficients: [0.005982889828144958, -0.8831499160806885, 0.005413888018261781, 459.7077287996732]
      vertical_outer:
        basis: ['1', V, V_over_R, d, inv_R, R, V_d]
        coefficients: [781.2656933091093, 0.008070229990127945, 529.3926469170515, 0.25803785743005825,
          -71073.9865919189, -0.20872920245493598, 0.021339203641993373]
      vertical_inner:
        basis: ['1', V, V_over_R, d, inv_R, R, V_d]
        coefficients: [-787.7397641936059, 0.23069807544781856, -554.2715228267546, -0.3485606064102022,
          71475.4910072375, 0.2114667841568809, -0.01841839760976043]
      per_wheelset:
        ws1:
          lateral:
            basis: [V2, V2_over_R, d, inv_R]
            coefficients: [0.009574347029307113, -1.0464199089289472, -0.02111136317221105, 1109.3968060975149]
          vertical_outer:
            basis: ['1', V, V_over_R, d, inv_R, R, V_d]
            coefficients: [883.5688607203712, 0.10992225600014735, 415.6014547092782, 0.2740070130856624,
              5807.466843295986, -0.40479581430741884, 0.016001594198232508]
          vertical_inner:
            basis: ['1', V, V_over_R, d, inv_R, R, V_d]
            coefficients: [-887.8270616987165, 0.16354785729169713, -447.8559322187737, -0.2788773056597767,
              -5390.337532463537, 0.4048046956312846, -0.016184309628439263]
        ws2:
          lateral:
            basis: [V2, V2_over_R, d, inv_R]
            coefficients: [0.004024802523214026, -1.42020775525113, 0.06896362967629592, 505.3807502156338]
          vertical_outer:
            basis: ['1', V, V_over_R, d, inv_R, R, V_d]
            coefficients: [305.4088598900974, 0.4302633442426246, 265.1676954945732, 1.6658984053879666,
              -117549.76635729085, 0.27219682146053015, -0.027350766164269992]
          vertical_inner:
            basis: ['1', V, V_over_R, d, inv_R, R, V_d]
            coefficients: [-312.8606265532883, -0.5629257499620252, -225.3615050896461, -2.103375409368313,
              116935.91815396333, -0.26519223588261925, 0.04075936409806875]
        ws3:
          lateral:
            basis: [V2, V2_over_R, d, inv_R]
            coefficients: [0.01409158341045211, -1.8550571446052821, -0.00838255770781295, 925.5628149513257]
          vertical_outer:
            basis: ['1', V, V_over_R, d, inv_R, R, V_d]
            coefficients: [1369.920985128867, 0.12772617688384091, 379.6216134117938, 0.6805343835112025,
              -5377.121503448307, -0.6852085870158614, 0.011661188531709573]
          vertical_inner:
            basis: ['1', V, V_over_R, d, inv_R, R, V_d]
            coefficients: [-1374.9829895116154, 0.31445215413133953, -435.4947589071899, -0.6732746411277227,
              6056.191343983407, 0.680327341509721, -0.011950654716917126]
        ws4:
          lateral:
            basis: [V2, V2_over_R, d, inv_R]
            coefficients: [-0.0024967800548757477, 0.2907240631255384, 0.009761068550026026, -301.2418253088902]
          vertical_outer:
            basis: ['1', V, V_over_R, d, inv_R, R, V_d]
            coefficients: [931.9824854852452, -1.912976311737638, 813.6252952157715, 2.393010292107766,
              -200746.84423600824, -0.16085655770890647, -0.02807539060075964]
          vertical_inner:
            basis: ['1', V, V_over_R, d, inv_R, R, V_d]
            coefficients: [-932.3272511073037, 1.860638065515477, -792.8718436144371, -2.4210024733553297,
              200318.57325892657, 0.1616377422013211, 0.02890877250623584]
        ws5:
          lateral:
            basis: [V2, V2_over_R, d, inv_R]
            coefficients: [0.01202380701267907, -1.6695245547442488, -0.0019376497691729149, 814.8023041933352]
          vertical_outer:
            basis: ['1', V, V_over_R, d, inv_R, R, V_d]
            coefficients: [896.5145027367507, 0.6233815614845882, 321.2184244527983, 0.19664984630244545,
              -11584.151797457453, -0.4438727482791199, 0.01452063832075174]
          vertical_inner:
            basis: ['1', V, V_over_R, d, inv_R, R, V_d]
            coefficients: [-917.9574383073555, 0.29204085493061716, -447.54720482389075, -0.2735575160119812,
              14064.541105423712, 0.4583713989581017, -0.010328500455191765]
        ws6:
          lateral:
            basis: [V2, V2_over_R, d, inv_R]
            coefficients: [-0.0009901019886440702, 0.2397305366334264, -0.0013598672306851232, -261.27038398310174]
          vertical_outer:
            basis: ['1', V, V_over_R, d, inv_R, R, V_d]
            coefficients: [395.6823030759029, -0.6418822024670866, 542.2060351809301, 1.7333201263949802,
              -94658.04144275315, 0.10376704962461963, -0.016411773142798406]
          vertical_inner:
            basis: ['1', V, V_over_R, d, inv_R, R, V_d]
            coefficients: [-396.21888787285195, 0.6371315509019991, -541.6377722388654, -1.7301076719790576,
              94629.62198109041, -0.10425741261069224, 0.015872264066445773]
    distribution:
      model: creep
      canted_threshold_mm: 5.0
      non_canted:
        outer:
          basis: [V, R]
          coefficients: [474.2837784146395, -5.824234714931147]
        inner:
          basis: [V, R]
          coefficients: [-476.90801983895835, 5.860350251741839]
      canted:
        outer:
          basis: [V, R, d]
          coefficients: [480.8556116808046, -9.724891730435981, -70.96040003855342]
        inner:
          basis: [V, R, d]
          coefficients: [-444.4097003330741, 8.824845924714893, 69.99745787615805]
      creep:
        inner_yq:
          basis: ['1', inv_R, R, d, V_d]
          coefficients: [-0.11660274917095674, -12.913086377311386, 0.00011419993271050742, 0.0007728415291480316,
            -6.1337201380296015e-06]
      per_wheelset:
        ws1:
          non_canted:
            outer:
              basis: [V, R]
              coefficients: [710.0751334981492, -6.6518523390316675]
            inner:
              basis: [V, R]
              coefficients: [-988.1533889522126, 12.502281057272981]
          canted:
            outer:
              basis: [V, R, d]
              coefficients: [679.8270033772712, -12.710539297729449, -131.5593574948935]
            inner:
              basis: [V, R, d]
              coefficients: [-824.8210575127652, 16.779779410645233, 110.59861781800794]
          creep:
            inner_yq:
              basis: ['1', inv_R, R, d, V_d]
              coefficients: [-0.2481320172755482, -6.888982887822248, 0.00012237599830747345, 0.00023385783928132946,
                -5.139030490264555e-08]
        ws2:
          non_canted:
            outer:
              basis: [V, R]
              coefficients: [184.4122892425245, -3.663491955446286]
            inner:
              basis: [V, R]
              coefficients: [-183.58644415654626, 3.696759423757168]
          canted:
            outer:
              basis: [V, R, d]
              coefficients: [245.0956108007044, -6.481775121351997, -27.148364646842552]
            inner:
              basis: [V, R, d]
              coefficients: [-225.0087638181611, 6.469330645275507, 30.015467458901696]
          creep:
            inner_yq:
              basis: ['1', inv_R, R, d, V_d]
              coefficients: [-0.01592008191823299, -33.96947958816528, 0.0001760877391223878, 0.0010078320881553948,
                -1.0093912901431588e-05]
        ws3:
          non_canted:
            outer:
              basis: [V, R]
              coefficients: [1016.1727645614012, -10.920559658289992]
            inner:
              basis: [V, R]
              coefficients: [-1263.7344597383178, 16.325431768510274]
          canted:
            outer:
              basis: [V, R, d]
              coefficients: [962.2525170786589, -17.827427361875507, -164.2376472889501]
            inner:
              basis: [V, R, d]
              coefficients: [-1046.2812203872693, 20.45662761249717, 136.18130015352827]
          creep:
            inner_yq:
              basis: ['1', inv_R, R, d, V_d]
              coefficients: [-0.2830854118126438, -5.57750966877123, 0.00018778323644912142, 0.0002168041244158448,
                -2.626730318933269e-06]
        ws4:
          non_canted:
            outer:
              basis: [V, R]
              coefficients: [138.34391045878786, -2.6300219739682142]
            inner:
              basis: [V, R]
              coefficients: [-146.9217608091398, 2.7776277438920123]
          canted:
            outer:
              basis: [V, R, d]
              coefficients: [180.8543069440799, -4.822350837357817, -24.39575950969503]
            inner:
              basis: [V, R, d]
              coefficients: [-175.10922155846916, 4.971652072309733, 27.257936616153376]
          creep:
            inner_yq:
              basis: ['1', inv_R, R, d, V_d]
              coefficients: [0.01593354944252416, -18.333132048597825, 0.00010485052932914908, 0.0010251088082387184,
                -1.0917141994996765e-05]
        ws5:
          non_canted:
            outer:
              basis: [V, R]
              coefficients: [581.1599128285737, -5.289056593291513]
            inner:
              basis: [V, R]
              coefficients: [-675.6587473105856, 7.458046967264937]
          canted:
            outer:
              basis: [V, R, d]
              coefficients: [510.6258817176444, -7.876974276662194, -87.91557544212823]
            inner:
              basis: [V, R, d]
              coefficients: [-540.7755333087191, 9.305758234495462, 74.65821709391096]
          creep:
            inner_yq:
              basis: ['1', inv_R, R, d, V_d]
              coefficients: [-0.29992046460458016, -4.376400315848006, 0.00017372903404732728, 0.00015843135805629824,
                -2.389606735609192e-06]
        ws6:
          non_canted:
            outer:
              basis: [V, R]
              coefficients: [79.42530384657792, -1.5927538452417145]
            inner:
              basis: [V, R]
              coefficients: [-83.01659354063793, 1.6494059747206828]
          canted:
            outer:
              basis: [V, R, d]
              coefficients: [74.76120057711391, -1.9500743048100353, -8.725450617710534]
            inner:
              basis: [V, R, d]
              coefficients: [-69.02773984582085, 1.9796345647354423, 12.761672696191285]
          creep:
            inner_yq:
              basis: ['1', inv_R, R, d, V_d]
              coefficients: [-0.01878043136080842, -1.1073839568234531, 0.00014827934504344406, 0.0009934174879259845,
                -1.133336823042505e-05]
    safety: {window_length_m: 2.0, yq_limit_small_radius: 1.2, yq_limit_large_radius: 0.8, yq_radius_boundary_m: 250.0,
      use_nadal_for_flange_climb: true, flange_climb_duration_s: 0.05, flange_climb_friction: 0.5, prudhomme_alpha: 1.0,
      unloading_limit: 0.6, warn_fraction: 0.8, hysteresis_fraction: 0.05, min_speed_m_s: 0.5, alarm_coverage_factor: 0.0,
      override_standard_limits: false}
    zeroing: {enabled: true, max_curvature_1_per_m: 0.0001, min_speed_m_s: 2.0, window_s: 60.0, min_time_s: 3.0,
      max_deflection_offset_m: 0.0005, max_acceleration_offset_m_s2: 0.3}
    uncertainty:
      accelerometer_noise_m_s2: 0.02
      tangent: {H: 0.0, Q_out: 0.19615758856818238, Q_in: 0.19615758856818238, Y_out: 75.97547427630863,
        Y_in: 75.97547427630863}
      curve: {H: 29.608620507679873, Q_out: 150.36113799794364, Q_in: 152.12905571849777, Y_out: 539.4596383953613,
        Y_in: 541.42332850369}
      per_wheelset:
        ws1:
          tangent: {H: 0.0, Q_out: 0.19615758955008347, Q_in: 0.19615758955008347, Y_out: 49.773043588015,
            Y_in: 49.773043588015}
          curve: {H: 27.293460464552567, Q_out: 75.37352185139835, Q_in: 73.57407943901404, Y_out: 269.1733542430915,
            Y_in: 266.96876307595613}
        ws2:
          tangent: {H: 0.0, Q_out: 0.16517745197902156, Q_in: 0.16517745197902156, Y_out: 49.77316774843701,
            Y_in: 49.77316774843701}
          curve: {H: 29.42266757208588, Q_out: 163.08832637507294, Q_in: 177.37752344485557, Y_out: 606.6189160000348,
            Y_in: 604.7508351518389}
        ws3:
          tangent: {H: 0.0, Q_out: 0.14887837867170536, Q_in: 0.14887837867170536, Y_out: 75.97547427632561,
            Y_in: 75.97547427632561}
          curve: {H: 27.138038506266998, Q_out: 82.38609693126419, Q_in: 79.42529179610625, Y_out: 397.0375654416601,
            Y_in: 398.12396208383774}
        ws4:
          tangent: {H: 0.0, Q_out: 0.14887845526370333, Q_in: 0.14887845526370333, Y_out: 75.97547427632135,
            Y_in: 75.97547427632135}
          curve: {H: 37.07581299190826, Q_out: 203.83284687512372, Q_in: 204.14666240322828, Y_out: 759.2199140532789,
            Y_in: 757.0685725983604}
        ws5:
          tangent: {H: 0.0, Q_out: 0.16517749136272195, Q_in: 0.16517749136272195, Y_out: 49.77316774841948,
            Y_in: 49.77316774841948}
          curve: {H: 23.032415920198634, Q_out: 54.4722845099196, Q_in: 53.17859566871039, Y_out: 243.49151012907927,
            Y_in: 242.84113182597264}
        ws6:
          tangent: {H: 0.0, Q_out: 0.19615755029065204, Q_in: 0.19615755029065204, Y_out: 49.7730435880012,
            Y_in: 49.7730435880012}
          curve: {H: 29.706054783446305, Q_out: 150.0379044523507, Q_in: 150.04986827102056, Y_out: 574.4090212755862,
            Y_in: 573.7664483406413}
    recorder:
      enabled: false
      folder: recordings
      topics: [inputs, outputs]
      max_file_size_mb: 512.0
      max_duration_s: 600.0
      compression: zstd
      chunk_size_kb: 1024.0
      queue_length: 20000
    provenance:
      coefficients: calibrated
      source: wr-force-monitor 0.1.0 demo (creep, per-wheelset, rich bases; chosen on held-out runs HO_clean,
        HO_noise, HO_noise_bias, HO_irregular, OUT_speed, OUT_radius, OUT_cant, OUT_friction)
      vehicle_sha256: d96821eaccfb5d13ba02b4db4a918e9191bb3ec058ed87f4044b8baf1959aa09
      calibrated_on: [grid_R89_V10_h0, grid_R89_V10_h52, grid_R89_V15_h0, grid_R89_V15_h52, grid_R89_V15_h100,
        grid_R89_V20_h0, grid_R89_V20_h52, grid_R89_V20_h100, grid_R89_V25_h0, grid_R89_V25_h52, grid_R89_V25_h100,
        grid_R89_V30_h0, grid_R89_V30_h52, grid_R89_V30_h100, grid_R150_V10_h0, grid_R150_V10_h52, grid_R150_V15_h0,
        grid_R150_V15_h52, grid_R150_V20_h0, grid_R150_V20_h52, grid_R150_V20_h100, grid_R150_V25_h0,
        grid_R150_V25_h52, grid_R150_V25_h100, grid_R150_V30_h0, grid_R150_V30_h52, grid_R150_V30_h100,
        grid_R240_V10_h0, grid_R240_V10_h52, grid_R240_V15_h0, grid_R240_V15_h52, grid_R240_V20_h0, grid_R240_V20_h52,
        grid_R240_V25_h0, grid_R240_V25_h52, grid_R240_V25_h100, grid_R240_V30_h0, grid_R240_V30_h52,
        grid_R240_V30_h100, grid_R300_V10_h0, grid_R300_V10_h52, grid_R300_V15_h0, grid_R300_V15_h52,
        grid_R300_V20_h0, grid_R300_V20_h52, grid_R300_V25_h0, grid_R300_V25_h52, grid_R300_V30_h0, grid_R300_V30_h52,
        grid_R300_V30_h100, grid_T_V10, grid_T_V15, grid_T_V20, grid_T_V25, grid_T_V30]
