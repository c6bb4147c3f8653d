# Written by `wr-force-monitor demo` (docs/evaluation.md); `make calibrated-config`
# copies it to config/ita_tram.yaml. Comments on every key: the base file and
# docs/parameters.md.
# Base parameters: ita_tram_paper.yaml
# Calibrated on: grid_R89_V10_h0, grid_R89_V10_h52, grid_R89_V15_h0, grid_R89_V15_h52, grid_R89_V15_h100, grid_R89_V20_h0, grid_R89_V20_h52, grid_R89_V20_h100, grid_R89_V25_h0, grid_R89_V25_h52, grid_R89_V25_h100, grid_R89_V30_h0, grid_R89_V30_h52, grid_R89_V30_h100, grid_R150_V10_h0, grid_R150_V10_h52, grid_R150_V15_h0, grid_R150_V15_h52, grid_R150_V20_h0, grid_R150_V20_h52, grid_R150_V20_h100, grid_R150_V25_h0, grid_R150_V25_h52, grid_R150_V25_h100, grid_R150_V30_h0, grid_R150_V30_h52, grid_R150_V30_h100, grid_R240_V10_h0, grid_R240_V10_h52, grid_R240_V15_h0, grid_R240_V15_h52, grid_R240_V20_h0, grid_R240_V20_h52, grid_R240_V25_h0, grid_R240_V25_h52, grid_R240_V25_h100, grid_R240_V30_h0, grid_R240_V30_h52, grid_R240_V30_h100, grid_R300_V10_h0, grid_R300_V10_h52, grid_R300_V15_h0, grid_R300_V15_h52, grid_R300_V20_h0, grid_R300_V20_h52, grid_R300_V25_h0, grid_R300_V25_h52, grid_R300_V30_h0, grid_R300_V30_h52, grid_R300_V30_h100, grid_T_V10, grid_T_V15, grid_T_V20, grid_T_V25, grid_T_V30, C_R50_V10_h0, C_R50_V15_h0, C_R50_V20_h0, C_mu020_R89_V15_h0, C_mu020_R300_V25_h52, C_mu045_R89_V15_h0, C_mu045_R300_V25_h52
# Chosen on validation runs (V_smooth_R150_V20_h30_L, V_smooth_R200_V22_h40_R, V_offgrid_R55_V14_h0_L, V_offgrid_R600_V30_h20_L, V_offgrid_R180_V34_h60_R, V_cant_excess_R260_V12_h120_L, V_cant_def_R100_V33_h0_R, V_mu015_R150_V20_h30_L, V_mu050_R120_V18_h0_R, V_rate10_R150_V20_h30_L, V_rate25_R240_V25_h52_R, V_good_bias_R120_V20_h0_L, V_vgood_bias_R260_V22_h45_R, V_good_bias_rate10_R150_V20_h30_L, V_qn1_R200_V20_h40_L, V_derail_R55_dry, V_twist_entry_R65, V_derail_climb_R52, V_derail_nadal_R48): creep, per-wheelset, rich bases
# Uncertainty (model part): evaluation.calibration.with_uncertainty on the
# calibration runs, for the chosen candidate's coefficients.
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
        coefficients: [0.010081451794822024, -1.4258266302649587, 0.15211694933738093, 1010.0768071722104]
      vertical_outer:
        basis: ['1', V, V_over_R, d, inv_R, R, V_d]
        coefficients: [530.1120510256212, 4.14448387514224, -447.24839938829575, 1.6421762494777417, -27224.880037409068,
          -0.019575918884318387, -0.02805734683242828]
      vertical_inner:
        basis: ['1', V, V_over_R, d, inv_R, R, V_d]
        coefficients: [-531.5387017920347, -3.9837341188747004, 414.0639394810927, -1.6020781344770831,
          27618.44311309783, 0.016149742546364067, 0.025764665798724124]
      per_wheelset:
        ws1:
          lateral:
            basis: [V2, V2_over_R, d, inv_R]
            coefficients: [0.03911080038984724, -0.5202209094780049, -0.344151231230173, 911.9231144661986]
          vertical_outer:
            basis: ['1', V, V_over_R, d, inv_R, R, V_d]
            coefficients: [866.4445534416558, 0.7655881232643394, 338.4061748975502, 0.15245209289107411,
              8156.879384641559, -0.3962135726428599, 0.01880800344344229]
          vertical_inner:
            basis: ['1', V, V_over_R, d, inv_R, R, V_d]
            coefficients: [-868.7205925309727, -0.5148090379573378, -366.8607750839054, -0.16276879714749487,
              -7758.80450785572, 0.3954609679789515, -0.018526270243466775]
        ws2:
          lateral:
            basis: [V2, V2_over_R, d, inv_R]
            coefficients: [-0.025179168089153336, 1.0261626686196341, 0.23413645599037175, -618.16218597487]
          vertical_outer:
            basis: ['1', V, V_over_R, d, inv_R, R, V_d]
            coefficients: [-45.68095911822278, 6.724396440945208, -1267.4849320322944, 3.3488905476297433,
              -52885.28931979582, 0.533013784301328, -0.08485947206674897]
          vertical_inner:
            basis: ['1', V, V_over_R, d, inv_R, R, V_d]
            coefficients: [46.42331980056572, -6.701743900051589, 1209.4424110025375, -3.4991671186571938,
              53884.180103491955, -0.5277676262560818, 0.0929877063009921]
        ws3:
          lateral:
            basis: [V2, V2_over_R, d, inv_R]
            coefficients: [0.050200613321273416, -3.0691835236316103, -0.16552436181872968, -759.0477929497627]
          vertical_outer:
            basis: ['1', V, V_over_R, d, inv_R, R, V_d]
            coefficients: [1342.3953731354918, 1.146839432457894, 233.14992326586113, 0.5582794204052767,
              -1773.0810825914143, -0.6850448738101441, 0.016244848785257338]
          vertical_inner:
            basis: ['1', V, V_over_R, d, inv_R, R, V_d]
            coefficients: [-1353.3329033559357, -0.6196002528086915, -293.62656643930353, -0.5432561767523412,
              2440.13218125767, 0.6725847264126826, -0.017072432069061925]
        ws4:
          lateral:
            basis: [V2, V2_over_R, d, inv_R]
            coefficients: [-0.02968276785881134, -2.2430599825163764, 0.7684895479629505, 3712.7485594715527]
          vertical_outer:
            basis: ['1', V, V_over_R, d, inv_R, R, V_d]
            coefficients: [267.1035966579605, 9.822551710794517, -1896.2284665030902, 6.635023188955814,
              -85186.39345840216, 0.32006432873747137, -0.17971243014221863]
          vertical_inner:
            basis: ['1', V, V_over_R, d, inv_R, R, V_d]
            coefficients: [-265.04207186319155, -9.910837390184964, 1871.6613959505155, -6.272127541174246,
              85180.85265469649, -0.33214751012082194, 0.15968368387413534]
        ws5:
          lateral:
            basis: [V2, V2_over_R, d, inv_R]
            coefficients: [0.04027356249980786, -2.1458801373396135, -0.17641011233962584, -255.0402870365703]
          vertical_outer:
            basis: ['1', V, V_over_R, d, inv_R, R, V_d]
            coefficients: [908.9184901066042, 0.3533661970084282, 400.92855815272395, -0.06421109072205364,
              -13772.293104012895, -0.4539696719097266, 0.022602396743026394]
          vertical_inner:
            basis: ['1', V, V_over_R, d, inv_R, R, V_d]
            coefficients: [-908.4389038032317, -0.1276809785362606, -425.25690980238437, 0.06989362721568072,
              14109.826432104817, 0.454312368081579, -0.02312702363941792]
        ws6:
          lateral:
            basis: [V2, V2_over_R, d, inv_R]
            coefficients: [-0.0141676839996582, -1.696043644969557, 0.6267473839040086, 2933.6389928084645]
          vertical_outer:
            basis: ['1', V, V_over_R, d, inv_R, R, V_d]
            coefficients: [-7.618868013552276, 4.231030342049288, -713.1290441851822, 4.9239497701323724,
              -26979.57680441426, 0.4467210472166938, -0.1312582276037248]
          vertical_inner:
            basis: ['1', V, V_over_R, d, inv_R, R, V_d]
            coefficients: [8.467875362759099, -4.217599171232305, 712.776158116355, -4.91209936700005,
              26949.11971428252, -0.44600584652360326, 0.13064313038117314]
    distribution:
      model: creep
      canted_threshold_mm: 5.0
      non_canted:
        outer:
          basis: [V, R]
          coefficients: [585.1681154586545, -8.662505385328004]
        inner:
          basis: [V, R]
          coefficients: [-585.9199201447096, 8.621971879288697]
      canted:
        outer:
          basis: [V, R, d]
          coefficients: [480.97813853894564, -9.903666982619843, -64.30019533715989]
        inner:
          basis: [V, R, d]
          coefficients: [-445.79382535639485, 9.042513274203865, 64.15895774453246]
      creep:
        inner_yq:
          basis: ['1', inv_R, R, d, V_d]
          coefficients: [-0.13142422623567648, -10.875229824595506, 0.0001340022158422316, 0.0009062050194895621,
            -1.2959117788323895e-05]
      per_wheelset:
        ws1:
          non_canted:
            outer:
              basis: [V, R]
              coefficients: [855.2050653947981, -10.519670444069286]
            inner:
              basis: [V, R]
              coefficients: [-1198.3572114188125, 17.52387400457898]
          canted:
            outer:
              basis: [V, R, d]
              coefficients: [691.3930338792936, -13.227005765288451, -120.37149847414925]
            inner:
              basis: [V, R, d]
              coefficients: [-831.2553646837889, 17.137220951020574, 98.98950943418005]
          creep:
            inner_yq:
              basis: ['1', inv_R, R, d, V_d]
              coefficients: [-0.2606389947026828, -5.19881661069197, 0.00014102392660857892, 0.0003773918288149236,
                -6.524647979543293e-06]
        ws2:
          non_canted:
            outer:
              basis: [V, R]
              coefficients: [310.52236994979694, -6.829472446059451]
            inner:
              basis: [V, R]
              coefficients: [-312.04376408923815, 7.150958155686261]
          canted:
            outer:
              basis: [V, R, d]
              coefficients: [232.48259163081087, -6.45602676632653, -25.443299280179307]
            inner:
              basis: [V, R, d]
              coefficients: [-216.1843405167029, 6.484673514875667, 28.10077646940385]
          creep:
            inner_yq:
              basis: ['1', inv_R, R, d, V_d]
              coefficients: [-0.0422992162998361, -30.143302495981047, 0.00020877710410146025, 0.0011932889808247303,
                -2.009921022556412e-05]
        ws3:
          non_canted:
            outer:
              basis: [V, R]
              coefficients: [1191.3091518851818, -15.432855719337494]
            inner:
              basis: [V, R]
              coefficients: [-1486.7286015532059, 21.607239337396134]
          canted:
            outer:
              basis: [V, R, d]
              coefficients: [968.007640072376, -18.35865220633873, -151.03214752164192]
            inner:
              basis: [V, R, d]
              coefficients: [-1047.890315353773, 20.865385154083743, 124.6564215606194]
          creep:
            inner_yq:
              basis: ['1', inv_R, R, d, V_d]
              coefficients: [-0.30117570951670597, -3.1535623082229325, 0.00021531814919215935, 0.0004020320865791257,
                -1.0958221884603838e-05]
        ws4:
          non_canted:
            outer:
              basis: [V, R]
              coefficients: [245.7496872572613, -5.317297652602496]
            inner:
              basis: [V, R]
              coefficients: [-261.11039069394104, 5.740868090478819]
          canted:
            outer:
              basis: [V, R, d]
              coefficients: [170.6658433420224, -4.7450912949571125, -24.705779645685244]
            inner:
              basis: [V, R, d]
              coefficients: [-166.1609350655719, 4.828826426852712, 26.582001500700255]
          creep:
            inner_yq:
              basis: ['1', inv_R, R, d, V_d]
              coefficients: [-0.0039152461973020435, -15.232922447104698, 0.00012312229683525338, 0.0012849191688906383,
                -2.3274009057500705e-05]
        ws5:
          non_canted:
            outer:
              basis: [V, R]
              coefficients: [621.4596019683735, -6.285317158189304]
            inner:
              basis: [V, R]
              coefficients: [-711.2582660243929, 8.186820852772097]
          canted:
            outer:
              basis: [V, R, d]
              coefficients: [511.5198843563157, -8.219141050649597, -84.04471897917219]
            inner:
              basis: [V, R, d]
              coefficients: [-541.4588108930827, 9.608869182285204, 71.89483519414965]
          creep:
            inner_yq:
              basis: ['1', inv_R, R, d, V_d]
              coefficients: [-0.3240253192947367, -1.0596179558702872, 0.0002071404472349738, 0.00042167788693455723,
                -1.4054743728742357e-05]
        ws6:
          non_canted:
            outer:
              basis: [V, R]
              coefficients: [106.91511429023362, -2.225990979172253]
            inner:
              basis: [V, R]
              coefficients: [-111.92643785936895, 2.3763627043724713]
          canted:
            outer:
              basis: [V, R, d]
              coefficients: [73.51274594339779, -2.0446120065022115, -9.17742639116494]
            inner:
              basis: [V, R, d]
              coefficients: [-67.89966001670938, 1.984956394915905, 12.457780576992446]
          creep:
            inner_yq:
              basis: ['1', inv_R, R, d, V_d]
              coefficients: [-0.05055392305326983, 3.2309554784804497, 0.0001834943252065373, 0.0012792037958514243,
                -2.4491554029444558e-05]
    safety: {window_length_m: 2.0, yq_limit_small_radius: 1.2, yq_limit_large_radius: 0.8, yq_radius_boundary_m: 250.0,
      use_nadal_for_flange_climb: true, flange_climb_duration_s: 0.05, flange_climb_friction: 0.5, climb_split_friction: 0.5,
      prudhomme_alpha: 1.0, unloading_limit: 0.6, warn_fraction: 0.8, hysteresis_fraction: 0.05, min_speed_m_s: 0.5,
      alarm_coverage_factor: 0.0, override_standard_limits: false}
    zeroing: {enabled: true, max_curvature_1_per_m: 0.0001, min_speed_m_s: 2.0, window_s: 60.0, min_time_s: 3.0,
      max_deflection_offset_m: 0.0005, max_acceleration_offset_m_s2: 0.3}
    uncertainty:
      accelerometer_noise_m_s2: 0.02
      tangent: {H: 0.0, Q_out: 0.0, Q_in: 0.0, Y_out: 0.0, Y_in: 0.0}
      curve: {H: 22.125919077507977, Q_out: 171.72566259296343, Q_in: 172.2372431127841, Y_out: 661.8252832345165,
        Y_in: 654.9915532217223}
      per_wheelset:
        ws1:
          tangent: {H: 0.0, Q_out: 0.0, Q_in: 0.0, Y_out: 0.0, Y_in: 0.0}
          curve: {H: 17.616714837198952, Q_out: 59.78376984785763, Q_in: 57.42028818345992, Y_out: 397.9632531504989,
            Y_in: 395.2345837498599}
        ws2:
          tangent: {H: 0.0, Q_out: 0.0, Q_in: 0.0, Y_out: 0.0, Y_in: 0.0}
          curve: {H: 18.922629935441513, Q_out: 181.65065289620216, Q_in: 186.97584627844117, Y_out: 627.3512920466031,
            Y_in: 621.544897022579}
        ws3:
          tangent: {H: 0.0, Q_out: 0.0, Q_in: 0.0, Y_out: 0.0, Y_in: 0.0}
          curve: {H: 22.297296430903565, Q_out: 65.89580543228054, Q_in: 64.15608068837338, Y_out: 643.9889271690472,
            Y_in: 639.8866783455146}
        ws4:
          tangent: {H: 0.0, Q_out: 0.0, Q_in: 0.0, Y_out: 0.0, Y_in: 0.0}
          curve: {H: 30.81932387152827, Q_out: 245.35748042928947, Q_in: 245.73047797454157, Y_out: 809.620728201555,
            Y_in: 812.9989467500352}
        ws5:
          tangent: {H: 0.0, Q_out: 0.0, Q_in: 0.0, Y_out: 0.0, Y_in: 0.0}
          curve: {H: 18.18538980419716, Q_out: 47.916179886557885, Q_in: 45.767569594969444, Y_out: 402.01223947381834,
            Y_in: 401.42598284769787}
        ws6:
          tangent: {H: 0.0, Q_out: 0.0, Q_in: 0.0, Y_out: 0.0, Y_in: 0.0}
          curve: {H: 22.75926694048816, Q_out: 170.59182533995542, Q_in: 170.4457331911513, Y_out: 560.1228602477879,
            Y_in: 562.0457542937107}
    recorder:
      enabled: false
      folder: recordings
      topics: [inputs, outputs]
      max_file_size_mb: 512.0
      max_duration_s: 600.0
      compression: zstd
      chunk_size_kb: 1024.0
      queue_length: 20000
      vehicle_id: ''
    provenance:
      coefficients: calibrated
      source: wr-force-monitor 0.1.0 demo (creep, per-wheelset, rich bases; chosen on validation runs
        V_smooth_R150_V20_h30_L, V_smooth_R200_V22_h40_R, V_offgrid_R55_V14_h0_L, V_offgrid_R600_V30_h20_L,
        V_offgrid_R180_V34_h60_R, V_cant_excess_R260_V12_h120_L, V_cant_def_R100_V33_h0_R, V_mu015_R150_V20_h30_L,
        V_mu050_R120_V18_h0_R, V_rate10_R150_V20_h30_L, V_rate25_R240_V25_h52_R, V_good_bias_R120_V20_h0_L,
        V_vgood_bias_R260_V22_h45_R, V_good_bias_rate10_R150_V20_h30_L, V_qn1_R200_V20_h40_L, V_derail_R55_dry,
        V_twist_entry_R65, V_derail_climb_R52, V_derail_nadal_R48)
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
        grid_R300_V30_h100, grid_T_V10, grid_T_V15, grid_T_V20, grid_T_V25, grid_T_V30, C_R50_V10_h0,
        C_R50_V15_h0, C_R50_V20_h0, C_mu020_R89_V15_h0, C_mu020_R300_V25_h52, C_mu045_R89_V15_h0, C_mu045_R300_V25_h52]
