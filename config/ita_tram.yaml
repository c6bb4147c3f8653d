# Written by `wr-force-monitor demo` (docs/evaluation.md); `make calibrated-config`
# copies it to config/ita_tram.yaml. Comments on every key: the base file and
# docs/parameters.md.
# Base parameters: ita_tram_paper.yaml
# Calibrated on: grid_R89_V10_h0, grid_R89_V10_h52, grid_R89_V15_h0, grid_R89_V15_h52, grid_R89_V15_h100, grid_R89_V20_h0, grid_R89_V20_h52, grid_R89_V20_h100, grid_R89_V25_h0, grid_R89_V25_h52, grid_R89_V25_h100, grid_R89_V30_h0, grid_R89_V30_h52, grid_R89_V30_h100, grid_R150_V10_h0, grid_R150_V10_h52, grid_R150_V15_h0, grid_R150_V15_h52, grid_R150_V20_h0, grid_R150_V20_h52, grid_R150_V20_h100, grid_R150_V25_h0, grid_R150_V25_h52, grid_R150_V25_h100, grid_R150_V30_h0, grid_R150_V30_h52, grid_R150_V30_h100, grid_R240_V10_h0, grid_R240_V10_h52, grid_R240_V15_h0, grid_R240_V15_h52, grid_R240_V20_h0, grid_R240_V20_h52, grid_R240_V25_h0, grid_R240_V25_h52, grid_R240_V25_h100, grid_R240_V30_h0, grid_R240_V30_h52, grid_R240_V30_h100, grid_R300_V10_h0, grid_R300_V10_h52, grid_R300_V15_h0, grid_R300_V15_h52, grid_R300_V20_h0, grid_R300_V20_h52, grid_R300_V25_h0, grid_R300_V25_h52, grid_R300_V30_h0, grid_R300_V30_h52, grid_R300_V30_h100, grid_T_V10, grid_T_V15, grid_T_V20, grid_T_V25, grid_T_V30, C_R50_V10_h0, C_R50_V15_h0, C_R50_V20_h0, C_mu020_R89_V15_h0, C_mu020_R300_V25_h52, C_mu045_R89_V15_h0, C_mu045_R300_V25_h52
# Chosen on validation runs (V_smooth_R150_V20_h30_L, V_smooth_R200_V22_h40_R, V_offgrid_R55_V14_h0_L, V_offgrid_R600_V30_h20_L, V_offgrid_R180_V34_h60_R, V_cant_excess_R260_V12_h120_L, V_cant_def_R100_V33_h0_R, V_mu015_R150_V20_h30_L, V_mu050_R120_V18_h0_R, V_rate10_R150_V20_h30_L, V_rate25_R240_V25_h52_R, V_good_bias_R120_V20_h0_L, V_vgood_bias_R260_V22_h45_R, V_good_bias_rate10_R150_V20_h30_L, V_qn1_R200_V20_h40_L, V_derail_R55_dry, V_twist_entry_R65, V_derail_climb_R52, V_derail_nadal_R48): creep, per-wheelset, rich bases
# Uncertainty (model part): evaluation.calibration.fit_uncertainty for the chosen
# candidate's coefficients: cross-validated on the calibration runs, validation
# component on V_smooth_R150_V20_h30_L, V_smooth_R200_V22_h40_R, V_offgrid_R55_V14_h0_L, V_offgrid_R600_V30_h20_L, V_offgrid_R180_V34_h60_R, V_cant_excess_R260_V12_h120_L, V_cant_def_R100_V33_h0_R, V_mu015_R150_V20_h30_L, V_mu050_R120_V18_h0_R, V_rate10_R150_V20_h30_L, V_rate25_R240_V25_h52_R, V_good_bias_R120_V20_h0_L, V_vgood_bias_R260_V22_h45_R, V_good_bias_rate10_R150_V20_h30_L.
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
        basis: [V2, V2_over_R, d, inv_R, inv_R2]
        coefficients: [0.006324052046126287, -1.4559542358746933, 0.17660025923117492, 1888.8325604441152,
          -59867.04767876491]
      vertical_outer:
        basis: ['1', V, V_over_R, d, inv_R, inv_R2, R, V_d]
        coefficients: [1108.2434043268106, -0.19048059031373146, 598.5562202511029, 0.056678421754459134,
          -152393.65279635612, 5008145.6546058245, -0.5057716483123755, 0.027760609408008573]
      vertical_inner:
        basis: ['1', V, V_over_R, d, inv_R, inv_R2, R, V_d]
        coefficients: [-1109.955936220703, 0.35337395031748875, -632.2578218114569, -0.01579629131506979,
          152849.11078515957, -5010622.140819797, 0.5025858917034512, -0.030080891955058288]
      per_wheelset:
        ws1:
          lateral:
            basis: [V2, V2_over_R, d, inv_R, inv_R2]
            coefficients: [0.03982619411077606, -0.5130013016869286, -0.34889938834265327, 742.6218944502846,
              11488.729204463218]
          vertical_outer:
            basis: ['1', V, V_over_R, d, inv_R, inv_R2, R, V_d]
            coefficients: [893.6813165185633, 0.5640518227292138, 388.0073251768144, 0.07500023838306161,
              2226.919519635045, 237416.72456475152, -0.41912584131787195, 0.02153417472672021]
          vertical_inner:
            basis: ['1', V, V_over_R, d, inv_R, inv_R2, R, V_d]
            coefficients: [-895.713243583751, -0.3150790252736778, -416.0173704371789, -0.0860111120943147,
              -1881.9924600683714, -235288.8550733573, 0.41816788331341215, -0.021228007962880917]
        ws2:
          lateral:
            basis: [V2, V2_over_R, d, inv_R, inv_R2]
            coefficients: [-0.02891561403985307, 0.9982325641042065, 0.25841733854996723, 252.40033038108385,
              -59419.02952714544]
          vertical_outer:
            basis: ['1', V, V_over_R, d, inv_R, inv_R2, R, V_d]
            coefficients: [913.4613905396625, -0.4055546935182112, 458.91834553769763, 0.7038172335741,
              -260767.03792745696, 8331047.4028578065, -0.27362834166351324, 0.008160240542401956]
          vertical_inner:
            basis: ['1', V, V_over_R, d, inv_R, inv_R2, R, V_d]
            coefficients: [-911.2811597768559, 0.41751857759766736, -514.3727798037777, -0.8580590885662148,
              261454.2888938685, -8318558.157852866, 0.27766524585923447, 0.00010744146171780958]
        ws3:
          lateral:
            basis: [V2, V2_over_R, d, inv_R, inv_R2]
            coefficients: [0.05148787220780208, -3.0566823967761168, -0.17402962659950214, -1062.8701751527922,
              20653.18128529192]
          vertical_outer:
            basis: ['1', V, V_over_R, d, inv_R, inv_R2, R, V_d]
            coefficients: [1386.438090674843, 0.8135346457877393, 313.7646458201781, 0.4359972970648423,
              -11336.357954578154, 382399.6436336753, -0.7217960893615429, 0.020534540366884763]
          vertical_inner:
            basis: ['1', V, V_over_R, d, inv_R, inv_R2, R, V_d]
            coefficients: [-1395.2285477156922, -0.30254400410510485, -370.31133829241304, -0.4269352811025792,
              11537.201325201217, -363757.7417574245, 0.7075443279666624, -0.02115300209193418]
        ws4:
          lateral:
            basis: [V2, V2_over_R, d, inv_R, inv_R2]
            coefficients: [-0.041973850640806866, -2.326008972785561, 0.8476372644171425, 6566.542106220269,
              -194876.8467186633]
          vertical_outer:
            basis: ['1', V, V_over_R, d, inv_R, inv_R2, R, V_d]
            coefficients: [1702.1295382246128, -1.0998816146691979, 708.4012360343321, 2.7736259869271866,
              -395523.0483022418, 12411102.796479834, -0.8767507712618936, -0.0444140889841568]
          vertical_inner:
            basis: ['1', V, V_over_R, d, inv_R, inv_R2, R, V_d]
            coefficients: [-1708.3265254476958, 1.0744540650656313, -747.957837491814, -2.3885081658211327,
              397303.48147947324, -12482528.154468574, 0.8715552088408174, 0.023606706634254442]
        ws5:
          lateral:
            basis: [V2, V2_over_R, d, inv_R, inv_R2]
            coefficients: [0.04082719602507242, -2.1409487788910617, -0.18005178560759194, -385.14225987194453,
              8854.955086997665]
          vertical_outer:
            basis: ['1', V, V_over_R, d, inv_R, inv_R2, R, V_d]
            coefficients: [924.8986938319171, 0.23427956014690904, 429.68120581710144, -0.10814161094759436,
              -17224.73748073079, 138097.51818731872, -0.46752810555664776, 0.02415703448391838]
          vertical_inner:
            basis: ['1', V, V_over_R, d, inv_R, inv_R2, R, V_d]
            coefficients: [-923.580865343901, -0.01484103566942242, -452.50133625714665, 0.1115197703582289,
              17381.172709796818, -130853.60770100678, 0.46715959358397924, -0.024600112799412738]
        ws6:
          lateral:
            basis: [V2, V2_over_R, d, inv_R, inv_R2]
            coefficients: [-0.023061124658148753, -1.743779426662838, 0.6832249983042257, 4984.513084469944,
              -140109.0975724342]
          vertical_outer:
            basis: ['1', V, V_over_R, d, inv_R, inv_R2, R, V_d]
            coefficients: [920.1957261506286, -2.738414276401033, 944.8436728160314, 2.4696104265380594,
              -226579.59695441337, 7978702.386587652, -0.3397975051041216, -0.044457072187233077]
          vertical_inner:
            basis: ['1', V, V_over_R, d, inv_R, inv_R2, R, V_d]
            coefficients: [-918.1421580636827, 2.7427971746384965, -943.0440503430624, -2.46094643675704,
              226290.00366504875, -7968343.817436623, 0.33949158652016287, 0.04395466694480572]
    distribution:
      model: creep
      canted_threshold_mm: 5.0
      non_canted:
        outer:
          basis: [V, R]
          coefficients: [585.0722696535187, -8.664167240398298]
        inner:
          basis: [V, R]
          coefficients: [-585.7973563653286, 8.611948719099166]
      canted:
        outer:
          basis: [V, R, d]
          coefficients: [480.84319246923064, -9.906845383432229, -64.13821872260444]
        inner:
          basis: [V, R, d]
          coefficients: [-445.3935204286341, 9.006700722686368, 64.2029840757544]
      creep:
        inner_yq:
          basis: ['1', inv_R, inv_R2, R, d, V_d]
          coefficients: [-0.09890434506289296, -17.442795291159754, 293.245545488315, 9.949789069903845e-05,
            0.0007868679975070496, -7.595724571850805e-06]
      per_wheelset:
        ws1:
          non_canted:
            outer:
              basis: [V, R]
              coefficients: [855.1606877689488, -10.518055880256588]
            inner:
              basis: [V, R]
              coefficients: [-1198.335001732758, 17.523120477718674]
          canted:
            outer:
              basis: [V, R, d]
              coefficients: [691.419977087732, -13.229140702152819, -120.37420496574552]
            inner:
              basis: [V, R, d]
              coefficients: [-831.2975642747924, 17.138284685629678, 98.99730993239237]
          creep:
            inner_yq:
              basis: ['1', inv_R, inv_R2, R, d, V_d]
              coefficients: [-0.2363297713863911, -10.513436800499129, 254.16102696977387, 0.00011705715385311836,
                0.00029482178217826325, -2.8869203748205575e-06]
        ws2:
          non_canted:
            outer:
              basis: [V, R]
              coefficients: [311.45116814808915, -6.8678029149021755]
            inner:
              basis: [V, R]
              coefficients: [-312.2412458166495, 7.140361288793957]
          canted:
            outer:
              basis: [V, R, d]
              coefficients: [231.2038861113513, -6.406892692075544, -25.13998837966122]
            inner:
              basis: [V, R, d]
              coefficients: [-215.4458367518887, 6.419951470617685, 28.066288454960702]
          creep:
            inner_yq:
              basis: ['1', inv_R, inv_R2, R, d, V_d]
              coefficients: [0.0328481892911243, -44.40602196956383, 605.9637923183834, 0.00012413448229484677,
                0.0009106165004669295, -7.466351007124627e-06]
        ws3:
          non_canted:
            outer:
              basis: [V, R]
              coefficients: [1191.2823682055187, -15.43163718878221]
            inner:
              basis: [V, R]
              coefficients: [-1486.7389954424625, 21.60747047103018]
          canted:
            outer:
              basis: [V, R, d]
              coefficients: [968.0233125954469, -18.3603252208469, -151.03133430965542]
            inner:
              basis: [V, R, d]
              coefficients: [-1047.9191583475263, 20.86543128092765, 124.66358470215039]
          creep:
            inner_yq:
              basis: ['1', inv_R, inv_R2, R, d, V_d]
              coefficients: [-0.26359745979016597, -11.088582627071377, 365.2229250986672, 0.00017742443410923657,
                0.00026622136205726587, -4.883420526649314e-06]
        ws4:
          non_canted:
            outer:
              basis: [V, R]
              coefficients: [246.0990741543376, -5.34039280831008]
            inner:
              basis: [V, R]
              coefficients: [-260.32042737666666, 5.703738717319775]
          canted:
            outer:
              basis: [V, R, d]
              coefficients: [169.8357460520839, -4.709859664077064, -24.441184225458713]
            inner:
              basis: [V, R, d]
              coefficients: [-165.7580301411842, 4.789499091358844, 26.57609320655179]
          creep:
            inner_yq:
              basis: ['1', inv_R, inv_R2, R, d, V_d]
              coefficients: [0.050330871524404665, -25.90458985799972, 467.2017145981531, 6.445326746894516e-05,
                0.0010828717452501754, -1.4170853910053469e-05]
        ws5:
          non_canted:
            outer:
              basis: [V, R]
              coefficients: [621.455779798413, -6.284971354238133]
            inner:
              basis: [V, R]
              coefficients: [-711.2897481135834, 8.188035487745196]
          canted:
            outer:
              basis: [V, R, d]
              coefficients: [511.51877295687297, -8.219336626062217, -84.04446043895089]
            inner:
              basis: [V, R, d]
              coefficients: [-541.4593496259366, 9.608620101636681, 71.89549278092245]
          creep:
            inner_yq:
              basis: ['1', inv_R, inv_R2, R, d, V_d]
              coefficients: [-0.2719142546729944, -11.79849350087196, 481.7674682427465, 0.00015362599058736147,
                0.000224901816131187, -5.1604289163683366e-06]
        ws6:
          non_canted:
            outer:
              basis: [V, R]
              coefficients: [105.96299814797328, -2.1992863048279068]
            inner:
              basis: [V, R]
              coefficients: [-111.23481750660406, 2.343408643769517]
          canted:
            outer:
              basis: [V, R, d]
              coefficients: [73.47420542393661, -2.0372035060673515, -9.07223198627725]
            inner:
              basis: [V, R, d]
              coefficients: [-68.00307193019233, 1.9786496928106336, 12.471187191336442]
          creep:
            inner_yq:
              basis: ['1', inv_R, inv_R2, R, d, V_d]
              coefficients: [0.028446769314081227, -12.838467344568384, 731.0892216795844, 9.934214767795469e-05,
                0.0009960634371151925, -1.1639014777621968e-05]
    safety: {window_length_m: 2.0, yq_limit_small_radius: 1.2, yq_limit_large_radius: 0.8, yq_radius_boundary_m: 250.0,
      use_nadal_for_flange_climb: true, flange_climb_duration_s: 0.05, flange_climb_friction: 0.5, climb_split_friction: 0.5,
      prudhomme_alpha: 1.0, unloading_limit: 0.6, warn_fraction: 0.8, hysteresis_fraction: 0.05, min_speed_m_s: 0.5,
      alarm_coverage_factor: 0.0, override_standard_limits: false}
    zeroing: {enabled: true, max_curvature_1_per_m: 0.0001, min_speed_m_s: 2.0, window_s: 60.0, min_time_s: 3.0,
      max_deflection_offset_m: 0.0005, max_acceleration_offset_m_s2: 0.3}
    uncertainty:
      accelerometer_noise_m_s2: 0.02
      rough_threshold_m_s2: 0.020417379446695295
      tangent: {H: 118.38902020644252, Q_out: 36.46549113860593, Q_in: 45.59065516450409, Y_out: 122.95554047831426,
        Y_in: 119.21622058851963}
      curve: {H: 60.16373058527498, Q_out: 142.99190150007513, Q_in: 141.6590283599361, Y_out: 1550.2251631649308,
        Y_in: 1601.0338582622708}
      tangent_rough: {H: 114.20234105739505, Q_out: 161.2343162153383, Q_in: 156.78349958635744, Y_out: 182.80491291245926,
        Y_in: 184.31930419768125}
      curve_rough: {H: 204.71156843710705, Q_out: 395.58383240635084, Q_in: 201.89175077690183, Y_out: 1135.6076186226053,
        Y_in: 1125.330635873975}
      per_wheelset:
        ws1:
          tangent: {H: 118.52778890556345, Q_out: 36.18667254742539, Q_in: 45.35899951365534, Y_out: 111.03905945933144,
            Y_in: 106.36054035494317}
          curve: {H: 58.890914270235385, Q_out: 83.84296520138454, Q_in: 82.67542495476228, Y_out: 1570.4192545037968,
            Y_in: 1627.5712653967103}
          tangent_rough: {H: 111.34433337568585, Q_out: 137.01793247922598, Q_in: 129.16088971624802,
            Y_out: 165.7292992203258, Y_in: 164.87413507561482}
          curve_rough: {H: 203.26053761199685, Q_out: 362.8893767326518, Q_in: 112.14304932569479, Y_out: 967.67767169929,
            Y_in: 957.5958895698034}
        ws2:
          tangent: {H: 118.61527006893634, Q_out: 36.22038270196097, Q_in: 45.444359997725144, Y_out: 110.85923011235803,
            Y_in: 107.86068679204574}
          curve: {H: 59.15848900939794, Q_out: 139.05755659576943, Q_in: 138.7994508163603, Y_out: 1461.979924762383,
            Y_in: 1515.8605033577337}
          tangent_rough: {H: 112.07611900422073, Q_out: 131.36750311838975, Q_in: 122.60193978486369,
            Y_out: 168.91570219004947, Y_in: 174.9537285592515}
          curve_rough: {H: 207.06195759353267, Q_out: 399.85159620298134, Q_in: 246.3279363546698, Y_out: 1100.6094836325135,
            Y_in: 1086.7083099985673}
        ws3:
          tangent: {H: 118.28528674465313, Q_out: 38.11996698011334, Q_in: 46.488266460792, Y_out: 124.86828297459996,
            Y_in: 121.48390719012124}
          curve: {H: 60.08861959197243, Q_out: 94.3061890602886, Q_in: 93.31230975383721, Y_out: 1836.4008676974147,
            Y_in: 1891.6074992648616}
          tangent_rough: {H: 113.92677239711496, Q_out: 199.78917378639957, Q_in: 195.73986269764066,
            Y_out: 194.7442342707815, Y_in: 196.734151150963}
          curve_rough: {H: 204.2941737017755, Q_out: 369.52104675005944, Q_in: 129.33020920935078, Y_out: 1190.4148285386896,
            Y_in: 1176.999179047137}
        ws4:
          tangent: {H: 119.26180224324003, Q_out: 37.01445417971977, Q_in: 45.99556810189571, Y_out: 127.43906842462967,
            Y_in: 121.50174408830564}
          curve: {H: 62.587838896103726, Q_out: 192.177434752476, Q_in: 191.02621041741884, Y_out: 1625.7349630871026,
            Y_in: 1678.3452736564714}
          tangent_rough: {H: 121.51390178208537, Q_out: 185.19322278799103, Q_in: 177.3922497327351, Y_out: 196.8376170779637,
            Y_in: 203.79933913182686}
          curve_rough: {H: 207.25025923985856, Q_out: 437.98664991691635, Q_in: 287.67432976854366, Y_out: 1326.4782721442598,
            Y_in: 1315.6743229246401}
        ws5:
          tangent: {H: 117.89772715849048, Q_out: 36.18421433632988, Q_in: 45.591358394867505, Y_out: 109.1894340785582,
            Y_in: 105.10082993585993}
          curve: {H: 59.06926790304311, Q_out: 83.62022100823188, Q_in: 82.42704038760462, Y_out: 1641.9745812443887,
            Y_in: 1699.3961294053306}
          tangent_rough: {H: 113.89693036331512, Q_out: 160.75471735179417, Q_in: 155.30756851644583,
            Y_out: 181.83422128782465, Y_in: 182.81924490690346}
          curve_rough: {H: 203.52385425697886, Q_out: 360.7160201119185, Q_in: 103.4504532232411, Y_out: 1001.8882438916918,
            Y_in: 987.0332893456881}
        ws6:
          tangent: {H: 118.0411939168243, Q_out: 35.90628540470067, Q_in: 45.19458284381122, Y_out: 109.8192562240598,
            Y_in: 104.54149858219684}
          curve: {H: 60.83773820821982, Q_out: 146.92216015477274, Q_in: 148.06447358600673, Y_out: 1471.3815409213719,
            Y_in: 1528.056757091666}
          tangent_rough: {H: 118.91893424707868, Q_out: 159.45303091053185, Q_in: 154.6443086592355, Y_out: 191.45849764407188,
            Y_in: 202.28607629760424}
          curve_rough: {H: 205.0578030957089, Q_out: 407.4883845731029, Q_in: 222.24630350669943, Y_out: 1221.163342216682,
            Y_in: 1207.423181948119}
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
