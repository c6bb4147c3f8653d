# Reference vehicle model (wr_force_monitor.sim; `simulate --vehicle`): the
# project's open stand-in for the SIMPACK model, what the estimator does not
# know. ALL VALUES ASSUMED: plausible for a 35 t low-floor tram (not given by the
# paper); see docs/reference-model.md. Topology: body 1 rests on bogie 1 (front)
# and on the articulation above bogie 2 (rear), body 2 on the articulation above
# bogie 2 (front) and on bogie 3 (rear); each body end carries half a body, which
# with 1100 kg wheelsets, 2500 kg frames and 10450 kg bodies reproduces the
# static spring loads of the vehicle block.
#
# What the operator knows and the estimator also uses (masses, wheel radius,
# primary rates, spring spacing, wheelset positions, static loads) is not
# repeated here: `vehicle_file` names the parameter file whose vehicle block the
# model reads (relative to this file). Not a ROS node's file: the block keeps
# its own name.
wr_force_monitor_reference_model:
  ros__parameters:
    vehicle_file: "ita_tram_paper.yaml"  # its /** block's vehicle section
    primary:
      cx_n_s_per_m: 2.0e3             # assumed, per axle box (the other rates: vehicle.primary)
    wheelset:                         # mass: vehicle.wheelset_mass_kg
      ixx_kg_m2: 600.0                # assumed, roll
      iyy_kg_m2: 80.0                 # assumed, about the axle (spin)
      izz_kg_m2: 600.0                # assumed, yaw
      spin_inertia_kg_m2: 80.0        # assumed, gyroscopic moments
    bogie_frame:
      mass_kg: 2500.0                 # assumed; with the bodies reproduces the static loads
      ixx_kg_m2: 1400.0
      iyy_kg_m2: 1100.0
      izz_kg_m2: 2300.0
    car_body:                         # each of the two bodies
      mass_kg: 10450.0                # assumed; 6*1100 + 3*2500 + 2*10450 = 35000 kg
      ixx_kg_m2: 11500.0              # ~ m (w^2 + h^2) / 12, w = 2.65 m, h = 2.5 m
      iyy_kg_m2: 92000.0              # ~ m (L^2 + h^2) / 12, L = 10 m
      izz_kg_m2: 93000.0
    car_body_com_above_rail_m: 1.45   # assumed (low floor)
    speed_held_bogie: "bogie1"        # its wheelsets carry the imposed speed (traction); the
                                      # others are free in x (docs/reference-model.md)
    secondary:                        # four springs per body end, at the bogie centre
      spring_lateral_spacing_m: 1.9   # assumed
      spring_longitudinal_spacing_m: 1.2
      height_above_rail_m: 0.70
      kx_n_per_m: 6.0e4               # assumed, per spring (shear)
      ky_n_per_m: 6.0e4
      kz_n_per_m: 8.0e4               # ~1.25 Hz body bounce
      cz_n_s_per_m: 4.0e3             # per spring (vertical dampers lumped)
      lateral_damper_n_s_per_m: 1.5e4 # one per bogie
      bump_stop_clearance_m: 0.03     # lateral, per bogie
      bump_stop_stiffness_n_per_m: 2.0e6
      traction_rod_stiffness_n_per_m: 5.0e6  # longitudinal link, per body end
      traction_rod_damping_n_s_per_m: 2.0e4
    articulation:                     # joint between the bodies above bogie 2
      stiffness_n_per_m: 5.0e7        # translational, each direction
      damping_n_s_per_m: 2.0e5
      roll_stiffness_n_m_per_rad: 5.0e6  # roll-coupled articulation
      roll_damping_n_m_s_per_rad: 5.0e4
      yaw_stiffness_n_m_per_rad: 0.0  # free in yaw
      pitch_stiffness_n_m_per_rad: 0.0  # free in pitch
    contact:
      wheel_profile: "S1002"          # EN 13715 (stand-in for the ITA tram wheel)
      rail_profile: "60E1"            # EN 13674-1 (stand-in for the grooved rail)
      rail_inclination: 0.025         # 1:40
      flange_back_m: 1.360
      young_pa: 2.1e11
      poisson: 0.28
