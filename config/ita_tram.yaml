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
        coefficients: [0.006307648884227504, -1.6503840460814807, 0.18762906774069998, 1909.606830089272,
          -59144.20248274462]
      vertical_outer:
        basis: ['1', V, V_over_R, d, inv_R, inv_R2, R, V_d]
        coefficients: [1109.834646776643, -0.3616018295448796, 617.2334338726802, 0.05134883285758353,
          -152524.38381290366, 5002905.572599397, -0.5037020918200396, 0.028097989480933474]
      vertical_inner:
        basis: ['1', V, V_over_R, d, inv_R, inv_R2, R, V_d]
        coefficients: [-1109.964395110837, 0.3612132716976973, -616.5123100870189, -0.05293549373573257,
          152452.4790210302, -5000812.739134826, 0.5027067344146551, -0.0281274449622312]
      per_wheelset:
        ws1:
          lateral:
            basis: [V2, V2_over_R, d, inv_R, inv_R2]
            coefficients: [0.03555844659151411, -0.07622937212366487, -0.33276082283081815, 856.5996276679598,
              1970.9730582765796]
          vertical_outer:
            basis: ['1', V, V_over_R, d, inv_R, inv_R2, R, V_d]
            coefficients: [896.9442966396447, 0.31221863451355, 405.5071681413692, 0.08737031748153865,
              2013.7412827276123, 234393.837670289, -0.418334402568422, 0.02172051348194897]
          vertical_inner:
            basis: ['1', V, V_over_R, d, inv_R, inv_R2, R, V_d]
            coefficients: [-896.3879925692888, -0.3082167027788106, -405.96121933149203, -0.09364114671100848,
              -1916.3872919597407, -237956.6589687989, 0.4194444407282862, -0.021663287092742792]
        ws2:
          lateral:
            basis: [V2, V2_over_R, d, inv_R, inv_R2]
            coefficients: [-0.02360794191658857, -0.3163197506488545, 0.289766718160617, -200.58491130604835,
              -25629.64270010632]
          vertical_outer:
            basis: ['1', V, V_over_R, d, inv_R, inv_R2, R, V_d]
            coefficients: [914.0104757402235, -0.4340172752777898, 467.66780220787734, 0.6993891858921085,
              -260864.1607989846, 8329825.981863978, -0.27337713701319794, 0.007995996710513648]
          vertical_inner:
            basis: ['1', V, V_over_R, d, inv_R, inv_R2, R, V_d]
            coefficients: [-912.2059922286704, 0.43477986044529865, -465.5065104897465, -0.6950379190000675,
              261086.41300918438, -8338208.681719097, 0.2769511656158327, -0.008168297444845386]
        ws3:
          lateral:
            basis: [V2, V2_over_R, d, inv_R, inv_R2]
            coefficients: [0.0436405949005156, -1.9619558502656467, -0.16783416386056024, -982.2743786309968,
              8552.9693485006]
          vertical_outer:
            basis: ['1', V, V_over_R, d, inv_R, inv_R2, R, V_d]
            coefficients: [1392.231731445536, 0.2880994649782454, 365.9839840105652, 0.4236844170197705,
              -11960.254733865277, 379394.0522895641, -0.7153985857617299, 0.02148191378332363]
          vertical_inner:
            basis: ['1', V, V_over_R, d, inv_R, inv_R2, R, V_d]
            coefficients: [-1395.596997443589, -0.2970887041073552, -363.94907886704965, -0.4292692702934385,
              11478.080983219419, -363777.6340741587, 0.708953738318924, -0.021524554348841866]
        ws4:
          lateral:
            basis: [V2, V2_over_R, d, inv_R, inv_R2]
            coefficients: [-0.03518617154938931, -3.777529717349743, 0.8614545214985564, 6960.276415191377,
              -203628.90091757712]
          vertical_outer:
            basis: ['1', V, V_over_R, d, inv_R, inv_R2, R, V_d]
            coefficients: [1700.508875889876, -1.08372030574638, 712.6505426279422, 2.7648582449976677,
              -395314.33596720727, 12401024.358991852, -0.8738916364660297, -0.04411551324615579]
          vertical_inner:
            basis: ['1', V, V_over_R, d, inv_R, inv_R2, R, V_d]
            coefficients: [-1704.3200492129295, 1.0756244321507178, -711.3686663390189, -2.762646886364261,
              394944.2360984488, -12389364.661615077, 0.8680302792360336, 0.04401815851105199]
        ws5:
          lateral:
            basis: [V2, V2_over_R, d, inv_R, inv_R2]
            coefficients: [0.0367418435117266, -1.5528825529658081, -0.18435415850730313, -370.9844191426414,
              5076.466533735462]
          vertical_outer:
            basis: ['1', V, V_over_R, d, inv_R, inv_R2, R, V_d]
            coefficients: [926.1936344826358, 0.007807722266429708, 448.5476768450797, -0.11447246378034226,
              -17161.528420726998, 124619.19513047424, -0.46564614105574953, 0.0248109153035556]
          vertical_inner:
            basis: ['1', V, V_over_R, d, inv_R, inv_R2, R, V_d]
            coefficients: [-923.7980049333576, -0.007128690526815042, -448.7083417771622, 0.11127562210655108,
              17329.6051247836, -130245.0379450751, 0.46804152660002135, -0.024824635079631552]
        ws6:
          lateral:
            basis: [V2, V2_over_R, d, inv_R, inv_R2]
            coefficients: [-0.019059225668970683, -2.2574786189587384, 0.685744167747854, 4953.0909469834305,
              -135151.66039070603]
          vertical_outer:
            basis: ['1', V, V_over_R, d, inv_R, inv_R2, R, V_d]
            coefficients: [920.669428916013, -2.748374236645272, 955.2260203157958, 2.461066534017016,
              -226719.37853230853, 7978479.402392375, -0.33993359535039497, -0.04452712247545831]
          vertical_inner:
            basis: ['1', V, V_over_R, d, inv_R, inv_R2, R, V_d]
            coefficients: [-920.0438394935364, 2.747281272285145, -954.250562989224, -2.4615648023672074,
              226798.18643597446, -7981594.87028358, 0.3410241530250324, 0.04454369073369532]
    distribution:
      model: creep
      canted_threshold_mm: 5.0
      non_canted:
        outer:
          basis: [V, R]
          coefficients: [585.11073297539, -8.665823727150261]
        inner:
          basis: [V, R]
          coefficients: [-585.7471906113556, 8.6101485292596]
      canted:
        outer:
          basis: [V, R, d]
          coefficients: [480.90658258637603, -9.910555859921796, -64.13425157068482]
        inner:
          basis: [V, R, d]
          coefficients: [-445.4661624759805, 9.010105304585387, 64.19338061871474]
      creep:
        inner_yq:
          basis: ['1', inv_R, inv_R2, R, d, V_d]
          coefficients: [-0.0988894009571262, -17.449371993092655, 293.5646349221075, 9.950504977459641e-05,
            0.0007869159201635425, -7.591874636278309e-06]
      per_wheelset:
        ws1:
          non_canted:
            outer:
              basis: [V, R]
              coefficients: [855.2244845904279, -10.52247797006269]
            inner:
              basis: [V, R]
              coefficients: [-1198.2131470329716, 17.516641572879795]
          canted:
            outer:
              basis: [V, R, d]
              coefficients: [691.5634706309003, -13.237125857078718, -120.37163498446297]
            inner:
              basis: [V, R, d]
              coefficients: [-831.2050779071836, 17.136787957864662, 98.94879571240006]
          creep:
            inner_yq:
              basis: ['1', inv_R, inv_R2, R, d, V_d]
              coefficients: [-0.23634389917793355, -10.512226747193637, 254.1782025305342, 0.00011708080317327593,
                0.0002949645909620269, -2.9085094084812464e-06]
        ws2:
          non_canted:
            outer:
              basis: [V, R]
              coefficients: [311.47291098284535, -6.865913008580134]
            inner:
              basis: [V, R]
              coefficients: [-312.23383921112634, 7.145121518774948]
          canted:
            outer:
              basis: [V, R, d]
              coefficients: [231.37761490345713, -6.409407587785071, -25.195390441355553]
            inner:
              basis: [V, R, d]
              coefficients: [-215.88042733778704, 6.4348033998679535, 28.060916498028412]
          creep:
            inner_yq:
              basis: ['1', inv_R, inv_R2, R, d, V_d]
              coefficients: [0.032786271510000964, -44.42409047185554, 606.922889426993, 0.0001243335536458041,
                0.0009136795423054421, -7.556380269310115e-06]
        ws3:
          non_canted:
            outer:
              basis: [V, R]
              coefficients: [1191.474119792207, -15.441202663880253]
            inner:
              basis: [V, R]
              coefficients: [-1486.536475206133, 21.593026999678504]
          canted:
            outer:
              basis: [V, R, d]
              coefficients: [968.1657228806654, -18.3711697703292, -151.02289010476537]
            inner:
              basis: [V, R, d]
              coefficients: [-1047.7589156272454, 20.859691971711545, 124.60269048727804]
          creep:
            inner_yq:
              basis: ['1', inv_R, inv_R2, R, d, V_d]
              coefficients: [-0.26357143428091145, -11.092421088277874, 365.40874071123204, 0.0001773549852657414,
                0.00026605412303321155, -4.890036999648282e-06]
        ws4:
          non_canted:
            outer:
              basis: [V, R]
              coefficients: [245.9761203027969, -5.334809691034677]
            inner:
              basis: [V, R]
              coefficients: [-260.37767116903103, 5.711821859474932]
          canted:
            outer:
              basis: [V, R, d]
              coefficients: [169.796358308921, -4.7067999560654865, -24.419233939356605]
            inner:
              basis: [V, R, d]
              coefficients: [-165.8060363150378, 4.794784764794471, 26.59838754372322]
          creep:
            inner_yq:
              basis: ['1', inv_R, inv_R2, R, d, V_d]
              coefficients: [0.050290378875317274, -25.89335165917414, 466.6772924339013, 6.45771095308536e-05,
                0.001083486278989995, -1.4197236013811865e-05]
        ws5:
          non_canted:
            outer:
              basis: [V, R]
              coefficients: [621.5554559422553, -6.290462730870835]
            inner:
              basis: [V, R]
              coefficients: [-711.1596975432756, 8.179399628822193]
          canted:
            outer:
              basis: [V, R, d]
              coefficients: [511.5820484925467, -8.224652759870633, -84.04196216810459]
            inner:
              basis: [V, R, d]
              coefficients: [-541.4098756623969, 9.608413660745844, 71.8618671162121]
          creep:
            inner_yq:
              basis: ['1', inv_R, inv_R2, R, d, V_d]
              coefficients: [-0.2718721146368439, -11.80532673885033, 482.06509673235126, 0.00015354952391012457,
                0.00022471339342146828, -5.164191491439926e-06]
        ws6:
          non_canted:
            outer:
              basis: [V, R]
              coefficients: [105.90876614501356, -2.195246011399771]
            inner:
              basis: [V, R]
              coefficients: [-111.32866066165808, 2.3509945985079894]
          canted:
            outer:
              basis: [V, R, d]
              coefficients: [73.46668665845738, -2.036997669761885, -9.067881175707429]
            inner:
              basis: [V, R, d]
              coefficients: [-68.04147664393923, 1.9816862446714067, 12.480763207732657]
          creep:
            inner_yq:
              basis: ['1', inv_R, inv_R2, R, d, V_d]
              coefficients: [0.028444256591269448, -12.8398175920506, 731.1256468696262, 9.944234749221609e-05,
                0.0009965500327692345, -1.166613190660102e-05]
    safety: {window_length_m: 2.0, yq_limit_small_radius: 1.2, yq_limit_large_radius: 0.8, yq_radius_boundary_m: 250.0,
      use_nadal_for_flange_climb: true, flange_climb_duration_s: 0.05, flange_climb_friction: 0.5, climb_split_friction: 0.5,
      prudhomme_alpha: 1.0, unloading_limit: 0.6, warn_fraction: 0.8, hysteresis_fraction: 0.05, min_speed_m_s: 0.5,
      alarm_coverage_factor: 0.0, override_standard_limits: false}
    zeroing: {enabled: true, max_curvature_1_per_m: 0.0001, min_speed_m_s: 2.0, window_s: 60.0, min_time_s: 3.0,
      max_deflection_offset_m: 0.0005, max_acceleration_offset_m_s2: 0.3}
    uncertainty:
      accelerometer_noise_m_s2: 0.02
      rough_threshold_m_s2: 0.020417379446695295
      tangent: {H: 118.7713865481201, Q_out: 35.78040642262073, Q_in: 44.865425611580676, Y_out: 122.98531278382357,
        Y_in: 119.10149225729349}
      curve: {H: 59.61753002207922, Q_out: 142.4693818774851, Q_in: 141.98406851872198, Y_out: 1550.4154296911279,
        Y_in: 1601.3308120251334}
      tangent_rough: {H: 112.58976800217633, Q_out: 155.7659303325366, Q_in: 150.40102056643912, Y_out: 185.97486614218272,
        Y_in: 184.80523278782894}
      curve_rough: {H: 122.16459111376317, Q_out: 178.23325966796722, Q_in: 177.28352137290167, Y_out: 1116.8264531160787,
        Y_in: 1132.553129512495}
      per_wheelset:
        ws1:
          tangent: {H: 118.90467430608376, Q_out: 35.467254240063646, Q_in: 44.619173534785574, Y_out: 111.0304852166813,
            Y_in: 106.16982712727267}
          curve: {H: 58.316337922849684, Q_out: 84.44305273368501, Q_in: 83.56104171568433, Y_out: 1569.2847980160452,
            Y_in: 1627.3492140660962}
          tangent_rough: {H: 111.35271421178429, Q_out: 132.78006248091586, Q_in: 124.6242950579603, Y_out: 168.481545057477,
            Y_in: 165.8885117614759}
          curve_rough: {H: 120.59316215924423, Q_out: 90.73795451017997, Q_in: 87.40391881654531, Y_out: 947.0844886773475,
            Y_in: 967.4127414159398}
        ws2:
          tangent: {H: 118.97629403596672, Q_out: 35.53298128695553, Q_in: 44.70854906372347, Y_out: 110.84214199137057,
            Y_in: 107.69526234949502}
          curve: {H: 58.37095306242964, Q_out: 139.12757047357655, Q_in: 138.69646271475267, Y_out: 1461.5227211049203,
            Y_in: 1515.800862546161}
          tangent_rough: {H: 111.49514378282882, Q_out: 123.51393571968408, Q_in: 114.44544884939516,
            Y_out: 172.37259651298305, Y_in: 174.18491559508328}
          curve_rough: {H: 120.50271449806115, Q_out: 190.82063198963687, Q_in: 191.21379494391076, Y_out: 1079.8441549091415,
            Y_in: 1094.9556987537185}
        ws3:
          tangent: {H: 118.66794468652681, Q_out: 37.50302160367785, Q_in: 45.7676109526352, Y_out: 124.89445718660913,
            Y_in: 121.34237683994516}
          curve: {H: 59.500611623803735, Q_out: 94.61178804227022, Q_in: 94.25859450265062, Y_out: 1834.947367149585,
            Y_in: 1891.4382451584386}
          tangent_rough: {H: 112.43442367142666, Q_out: 195.39719125791828, Q_in: 188.11045404415734,
            Y_out: 198.3750550555545, Y_in: 196.7262550407526}
          curve_rough: {H: 122.16061358941782, Q_out: 111.07964900064671, Q_in: 109.00014763207443, Y_out: 1185.489676148847,
            Y_in: 1194.1335937411623}
        ws4:
          tangent: {H: 119.61229114694473, Q_out: 36.327041440535176, Q_in: 45.29803154033435, Y_out: 127.47921992427341,
            Y_in: 121.38917588897901}
          curve: {H: 62.06319027837466, Q_out: 192.89580886206528, Q_in: 192.42846639535807, Y_out: 1626.1880389271778,
            Y_in: 1678.8325794045481}
          tangent_rough: {H: 119.32622427106298, Q_out: 181.52835820126305, Q_in: 173.60222503598845,
            Y_out: 199.39381660476442, Y_in: 205.399039644167}
          curve_rough: {H: 125.37233673675738, Q_out: 262.99431261315783, Q_in: 261.80327778246664, Y_out: 1309.5776006297986,
            Y_in: 1324.8987882602016}
        ws5:
          tangent: {H: 118.31028822102688, Q_out: 35.45875236494121, Q_in: 44.88680236105383, Y_out: 109.08029720689201,
            Y_in: 104.95776269724041}
          curve: {H: 58.45747598609699, Q_out: 84.15512416616298, Q_in: 83.23017064922485, Y_out: 1641.0914706007834,
            Y_in: 1699.1809043086241}
          tangent_rough: {H: 111.69335344778099, Q_out: 157.30769061055076, Q_in: 152.1067799861113, Y_out: 185.67615479305675,
            Y_in: 183.73930910211828}
          curve_rough: {H: 121.11375665665832, Q_out: 79.53319894269185, Q_in: 75.35064861881341, Y_out: 984.2869220370224,
            Y_in: 995.6837401074425}
        ws6:
          tangent: {H: 118.45859790130199, Q_out: 35.13093240498849, Q_in: 44.42111973384206, Y_out: 109.85750328111814,
            Y_in: 104.41881937408183}
          curve: {H: 60.38701768451544, Q_out: 147.02853152086797, Q_in: 146.61683207588857, Y_out: 1472.0284308874557,
            Y_in: 1528.9432063844315}
          tangent_rough: {H: 113.13901453100964, Q_out: 151.86254965607375, Q_in: 145.15739701331458,
            Y_out: 195.65266759077087, Y_in: 201.59611642205914}
          curve_rough: {H: 122.46887753892862, Q_out: 206.80505986434196, Q_in: 205.653007226005, Y_out: 1202.441905264662,
            Y_in: 1213.5036612225808}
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
