# Written by `wr-force-monitor demo` (docs/evaluation.md); `make calibrated-config`
# copies it to config/ita_tram.yaml. Comments on every key: the base file and
# docs/parameters.md.
# Base parameters: ita_tram_paper.yaml
# Calibrated on: grid_R89_V10_h0, grid_R89_V10_h52, grid_R89_V15_h0, grid_R89_V15_h52, grid_R89_V15_h100, grid_R89_V20_h0, grid_R89_V20_h52, grid_R89_V20_h100, grid_R89_V25_h0, grid_R89_V25_h52, grid_R89_V25_h100, grid_R89_V30_h0, grid_R89_V30_h52, grid_R89_V30_h100, grid_R150_V10_h0, grid_R150_V10_h52, grid_R150_V15_h0, grid_R150_V15_h52, grid_R150_V20_h0, grid_R150_V20_h52, grid_R150_V20_h100, grid_R150_V25_h0, grid_R150_V25_h52, grid_R150_V25_h100, grid_R150_V30_h0, grid_R150_V30_h52, grid_R150_V30_h100, grid_R240_V10_h0, grid_R240_V10_h52, grid_R240_V15_h0, grid_R240_V15_h52, grid_R240_V20_h0, grid_R240_V20_h52, grid_R240_V25_h0, grid_R240_V25_h52, grid_R240_V25_h100, grid_R240_V30_h0, grid_R240_V30_h52, grid_R240_V30_h100, grid_R300_V10_h0, grid_R300_V10_h52, grid_R300_V15_h0, grid_R300_V15_h52, grid_R300_V20_h0, grid_R300_V20_h52, grid_R300_V25_h0, grid_R300_V25_h52, grid_R300_V30_h0, grid_R300_V30_h52, grid_R300_V30_h100, grid_T_V10, grid_T_V15, grid_T_V20, grid_T_V25, grid_T_V30, C_mu020_R89_V15_h0, C_mu020_R300_V25_h52, C_mu045_R89_V15_h0, C_mu045_R300_V25_h52
# Chosen on validation runs (V_smooth_R150_V20_h30_L, V_smooth_R200_V22_h40_R, V_offgrid_R55_V14_h0_L, V_offgrid_R600_V30_h20_L, V_offgrid_R180_V34_h60_R, V_cant_excess_R260_V12_h120_L, V_cant_def_R100_V33_h0_R, V_mu015_R150_V20_h30_L, V_mu050_R120_V18_h0_R, V_rate10_R150_V20_h30_L, V_rate25_R240_V25_h52_R, V_good_bias_R120_V20_h0_L, V_vgood_bias_R260_V22_h45_R, V_good_bias_rate10_R150_V20_h30_L, V_qn1_R200_V20_h40_L, V_derail_R55_dry, V_twist_entry_R65): creep, per-wheelset, rich bases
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
        coefficients: [0.009665664790359983, -1.8208446849373623, 0.15977557198859746, 1252.821509030409]
      vertical_outer:
        basis: ['1', V, V_over_R, d, inv_R, R, V_d]
        coefficients: [786.608972007343, 0.38985487781377276, 440.1063039766877, 0.4511248483387057, -68998.59943512267,
          -0.2351454187681117, 0.014277241878415952]
      vertical_inner:
        basis: ['1', V, V_over_R, d, inv_R, R, V_d]
        coefficients: [-789.6158987014815, -0.15384416220990174, -489.43098845380905, -0.4190779720484738,
          69698.83270372513, 0.23198598970690593, -0.016193884437633303]
      per_wheelset:
        ws1:
          lateral:
            basis: [V2, V2_over_R, d, inv_R]
            coefficients: [0.040852529766321956, -0.7163520267243066, -0.3594115468826851, 785.6100985764839]
          vertical_outer:
            basis: ['1', V, V_over_R, d, inv_R, R, V_d]
            coefficients: [880.6284978267583, 0.4275567156829808, 420.1486000610633, 0.10643152336159811,
              5562.60020010439, -0.40516153881548583, 0.02017906366834053]
          vertical_inner:
            basis: ['1', V, V_over_R, d, inv_R, R, V_d]
            coefficients: [-883.8790531542842, -0.13401754813667224, -458.17582295257694, -0.12080954175922994,
              -4970.377039496136, 0.4045652086156669, -0.01970405116592158]
        ws2:
          lateral:
            basis: [V2, V2_over_R, d, inv_R]
            coefficients: [-0.027135867307689625, 1.0505802401008997, 0.2562288976057158, -372.9670905369647]
          vertical_outer:
            basis: ['1', V, V_over_R, d, inv_R, R, V_d]
            coefficients: [360.2602746742592, 0.6688341861379733, 181.0149466389758, 1.170469814270042,
              -119553.06507889269, 0.19376467945791942, -0.007378787980340967]
          vertical_inner:
            basis: ['1', V, V_over_R, d, inv_R, R, V_d]
            coefficients: [-362.1695498928484, -0.5140912431837376, -268.4462180411439, -1.335528505824432,
              121098.02332998683, -0.18821500181188405, 0.016229740469766697]
        ws3:
          lateral:
            basis: [V2, V2_over_R, d, inv_R]
            coefficients: [0.05403327573752563, -3.9550234443694996, -0.17883230146459228, -728.5830959314324]
          vertical_outer:
            basis: ['1', V, V_over_R, d, inv_R, R, V_d]
            coefficients: [1362.3981878366187, 0.8184338718147215, 306.8556527339766, 0.45625636709998146,
              -5116.055887032163, -0.6992177000110252, 0.019872357575871635]
          vertical_inner:
            basis: ['1', V, V_over_R, d, inv_R, R, V_d]
            coefficients: [-1374.430072741722, -0.20908424450086874, -385.6426409455644, -0.452202815778976,
              6056.133635436698, 0.6862177492348128, -0.020186999328744706]
        ws4:
          lateral:
            basis: [V2, V2_over_R, d, inv_R]
            coefficients: [-0.034722544840422316, -2.69500981493403, 0.809493938752412, 4488.44158708109]
          vertical_outer:
            basis: ['1', V, V_over_R, d, inv_R, R, V_d]
            coefficients: [934.6796004009614, -0.9518533977081101, 652.8816955850725, 3.3084518817653477,
              -195696.60629766743, -0.2191722693842694, -0.06345286206270684]
          vertical_inner:
            basis: ['1', V, V_over_R, d, inv_R, R, V_d]
            coefficients: [-937.0913466558261, 1.018760966060041, -706.6725930735229, -2.958573501158472,
              196390.80139855994, 0.2091326363929488, 0.04397304054126949]
        ws5:
          lateral:
            basis: [V2, V2_over_R, d, inv_R]
            coefficients: [0.04338659481707843, -2.6581656833940435, -0.1967100216083936, -366.143937464411]
          vertical_outer:
            basis: ['1', V, V_over_R, d, inv_R, R, V_d]
            coefficients: [917.7641907985779, 0.21549651476273873, 438.252461434254, -0.1219067606333915,
              -15359.897648904276, -0.46092403070588484, 0.024591372013076474]
          vertical_inner:
            basis: ['1', V, V_over_R, d, inv_R, R, V_d]
            coefficients: [-918.2029718315805, 0.053342668496322715, -471.72803275874276, 0.12309492386040206,
              15870.460886430667, 0.4615021045319166, -0.024896214468127443]
        ws6:
          lateral:
            basis: [V2, V2_over_R, d, inv_R]
            coefficients: [-0.018251365411522988, -2.04761522907335, 0.6599164373902201, 3558.2948156970792]
          vertical_outer:
            basis: ['1', V, V_over_R, d, inv_R, R, V_d]
            coefficients: [367.7061180682421, -0.15536639000169525, 333.5786487751641, 2.7091489666806474,
              -86180.13852116963, 0.10460825556153543, -0.05063995894720594]
          vertical_inner:
            basis: ['1', V, V_over_R, d, inv_R, R, V_d]
            coefficients: [-366.2833915584385, 0.16585578262189196, -335.3715868830958, -2.6958907675183545,
              86118.43339590997, -0.10451104993907456, 0.04999512542068496]
    distribution:
      model: creep
      canted_threshold_mm: 5.0
      non_canted:
        outer:
          basis: [V, R]
          coefficients: [517.0954179269675, -6.938262096534845]
        inner:
          basis: [V, R]
          coefficients: [-517.8186079497754, 6.924632908501336]
      canted:
        outer:
          basis: [V, R, d]
          coefficients: [472.3467518513673, -9.866211670445551, -69.72066623711116]
        inner:
          basis: [V, R, d]
          coefficients: [-437.3546668266422, 8.97633125634807, 69.1851059600764]
      creep:
        inner_yq:
          basis: ['1', inv_R, R, d, V_d]
          coefficients: [-0.11788735706686644, -12.639015606821015, 0.00011700436655672756, 0.0008159459927698053,
            -8.08982889538048e-06]
      per_wheelset:
        ws1:
          non_canted:
            outer:
              basis: [V, R]
              coefficients: [771.4467814896675, -8.403424564917495]
            inner:
              basis: [V, R]
              coefficients: [-1067.156400410534, 14.504812875605845]
          canted:
            outer:
              basis: [V, R, d]
              coefficients: [678.0150214857958, -13.12531355355663, -129.67961348136612]
            inner:
              basis: [V, R, d]
              coefficients: [-813.3076139307735, 17.007988448495468, 109.11358163686141]
          creep:
            inner_yq:
              basis: ['1', inv_R, R, d, V_d]
              coefficients: [-0.25166648375575107, -6.474703671126476, 0.0001301182793751464, 0.00030998187008789954,
                -3.2423347475411878e-06]
        ws2:
          non_canted:
            outer:
              basis: [V, R]
              coefficients: [216.84416487432836, -4.446013201139233]
            inner:
              basis: [V, R]
              coefficients: [-214.88381443217264, 4.486412465385991]
          canted:
            outer:
              basis: [V, R, d]
              coefficients: [231.31446217819348, -6.409181542803393, -25.236498628174918]
            inner:
              basis: [V, R, d]
              coefficients: [-215.7504747852174, 6.44370153156372, 28.09566947126776]
          creep:
            inner_yq:
              basis: ['1', inv_R, R, d, V_d]
              coefficients: [-0.008582729066550348, -34.33218732616579, 0.0001643434657711367, 0.000946050961352318,
                -8.192195498495512e-06]
        ws3:
          non_canted:
            outer:
              basis: [V, R]
              coefficients: [1092.1335092920172, -13.050386875053885]
            inner:
              basis: [V, R]
              coefficients: [-1351.7089575140258, 18.54605600649076]
          canted:
            outer:
              basis: [V, R, d]
              coefficients: [952.0775842568987, -18.25179771353693, -161.91046009440004]
            inner:
              basis: [V, R, d]
              coefficients: [-1028.6646849542688, 20.71550694042699, 135.8144266829299]
          creep:
            inner_yq:
              basis: ['1', inv_R, R, d, V_d]
              coefficients: [-0.28618451402564593, -5.218171429547268, 0.0001967157333527337, 0.000285077637154582,
                -5.43704247698557e-06]
        ws4:
          non_canted:
            outer:
              basis: [V, R]
              coefficients: [159.43246855872388, -3.0903063123368466]
            inner:
              basis: [V, R]
              coefficients: [-168.42164702329566, 3.296467082920262]
          canted:
            outer:
              basis: [V, R, d]
              coefficients: [169.87853192064156, -4.708403272400187, -24.48863594859894]
            inner:
              basis: [V, R, d]
              coefficients: [-166.04910834378308, 4.807175499714139, 26.603462797506957]
          creep:
            inner_yq:
              basis: ['1', inv_R, R, d, V_d]
              coefficients: [0.017425320053413514, -17.969352125341846, 9.668549752365697e-05, 0.0011341245031987295,
                -1.5595221956721258e-05]
        ws5:
          non_canted:
            outer:
              basis: [V, R]
              coefficients: [614.3338646371133, -6.270243390006655]
            inner:
              basis: [V, R]
              coefficients: [-709.1039614659163, 8.338848082413149]
          canted:
            outer:
              basis: [V, R, d]
              coefficients: [506.1521290406948, -8.153852295518279, -87.25463343158717]
            inner:
              basis: [V, R, d]
              coefficients: [-535.5601902759145, 9.54173521119989, 75.1063397515078]
          creep:
            inner_yq:
              basis: ['1', inv_R, R, d, V_d]
              coefficients: [-0.30207505432204246, -4.03695564680811, 0.00018013740571541049, 0.00024489493319217116,
                -5.94345206711383e-06]
        ws6:
          non_canted:
            outer:
              basis: [V, R]
              coefficients: [88.67960684622876, -1.7810021898031971]
            inner:
              basis: [V, R]
              coefficients: [-92.43827788229679, 1.879794696211821]
          canted:
            outer:
              basis: [V, R, d]
              coefficients: [73.50646159097377, -2.038269301616853, -9.091526578944668]
            inner:
              basis: [V, R, d]
              coefficients: [-68.14750574609548, 1.987195246266642, 12.45941977707926]
          creep:
            inner_yq:
              basis: ['1', inv_R, R, d, V_d]
              coefficients: [-0.01809704778256741, -1.0191362985980659, 0.00014251250013622613, 0.0010395337868933283,
                -1.327088182776209e-05]
    safety: {window_length_m: 2.0, yq_limit_small_radius: 1.2, yq_limit_large_radius: 0.8, yq_radius_boundary_m: 250.0,
      use_nadal_for_flange_climb: true, flange_climb_duration_s: 0.05, flange_climb_friction: 0.5, climb_split_friction: 0.5, prudhomme_alpha: 1.0,
      unloading_limit: 0.6, warn_fraction: 0.8, hysteresis_fraction: 0.05, min_speed_m_s: 0.5, alarm_coverage_factor: 0.0,
      override_standard_limits: false}
    zeroing: {enabled: true, max_curvature_1_per_m: 0.0001, min_speed_m_s: 2.0, window_s: 60.0, min_time_s: 3.0,
      max_deflection_offset_m: 0.0005, max_acceleration_offset_m_s2: 0.3}
    uncertainty:
      accelerometer_noise_m_s2: 0.02
      tangent: {H: 0.0, Q_out: 0.0, Q_in: 0.0, Y_out: 0.0, Y_in: 0.0}
      curve: {H: 21.859005805477373, Q_out: 136.45701626230024, Q_in: 135.69019570963349, Y_out: 615.9881189633944,
        Y_in: 616.6298776065292}
      per_wheelset:
        ws1:
          tangent: {H: 0.0, Q_out: 0.0, Q_in: 0.0, Y_out: 0.0, Y_in: 0.0}
          curve: {H: 17.752967351306122, Q_out: 60.63818367518183, Q_in: 58.26799371387092, Y_out: 428.6467438439651,
            Y_in: 426.0486046156348}
        ws2:
          tangent: {H: 0.0, Q_out: 0.0, Q_in: 0.0, Y_out: 0.0, Y_in: 0.0}
          curve: {H: 19.17447794935457, Q_out: 148.94129817085957, Q_in: 152.76262959279268, Y_out: 560.7374476830403,
            Y_in: 555.1338624922523}
        ws3:
          tangent: {H: 0.0, Q_out: 0.0, Q_in: 0.0, Y_out: 0.0, Y_in: 0.0}
          curve: {H: 22.244693007147582, Q_out: 66.29337803268213, Q_in: 64.50634455391373, Y_out: 629.2922535402159,
            Y_in: 624.1477691275201}
        ws4:
          tangent: {H: 0.0, Q_out: 0.0, Q_in: 0.0, Y_out: 0.0, Y_in: 0.0}
          curve: {H: 28.564871936617113, Q_out: 185.39654860441107, Q_in: 186.14178029552187, Y_out: 755.7956520310561,
            Y_in: 759.2279531741979}
        ws5:
          tangent: {H: 0.0, Q_out: 0.0, Q_in: 0.0, Y_out: 0.0, Y_in: 0.0}
          curve: {H: 18.288936739300716, Q_out: 49.80766013102197, Q_in: 47.35930736082755, Y_out: 392.66167376839377,
            Y_in: 390.7838985957592}
        ws6:
          tangent: {H: 0.0, Q_out: 0.0, Q_in: 0.0, Y_out: 0.0, Y_in: 0.0}
          curve: {H: 22.069140586233726, Q_out: 139.95195086407887, Q_in: 141.39939923847297, Y_out: 520.6506359320018,
            Y_in: 520.3655668461656}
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
        V_twist_entry_R65)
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
        grid_R300_V30_h100, grid_T_V10, grid_T_V15, grid_T_V20, grid_T_V25, grid_T_V30, C_mu020_R89_V15_h0,
        C_mu020_R300_V25_h52, C_mu045_R89_V15_h0, C_mu045_R300_V25_h52]
