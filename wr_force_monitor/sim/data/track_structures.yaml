# Track structures under the reference vehicle (docs/reference-model.md, "Track flexibility").
# Read by wr_force_monitor.sim.track_structure; a scenario picks one with track.structure.
# Per rail and per rail seat (discrete support) or per metre of rail (continuous support).
# Every value names its source; "assumed" where no published value was found.
#
# Sources:
#   [T1] Model parameters of a ballasted track with 60 kg/m rail on concrete sleepers,
#        Table 1 of "Study on Transmission Characteristics of Vertical Rail Vibrations in
#        Ballast Track", Mathematical Problems in Engineering 2017, article 5872419
#        (https://www.hindawi.com/journals/mpe/2017/5872419/tab1/); the usual
#        Thompson / Knothe-Grassie set for a UIC60 line.
#   [T2] F. Huo, H. Dai, "Formulation of a Linearized Model for Vehicle-Track
#        Interactions", Shock and Vibration 2019, article 2015465, Table 2 (60 kg/m rail:
#        lateral second moment of area, fastener lateral stiffness and damping).

ballasted:
  description: "60E1 rail on concrete sleepers in ballast, 0.55 m sleeper spacing"
  rail:
    mass_kg_per_m: 60.02                      # rho A = 7750 kg/m^3 x 7.745e-3 m^2 [T1]
    bending_stiffness_vertical_n_m2: 6.756e6  # E I = 210 GPa x 3.217e-5 m^4 [T1]
    bending_stiffness_lateral_n_m2: 1.092e6   # E I = 210 GPa x 5.20e-6 m^4 [T2]
  support:
    kind: discrete
    spacing_m: 0.55                           # sleeper spacing [T1]
    pad_vertical_n_per_m: 2.25e8              # 225 kN/mm [T1]
    pad_vertical_loss_factor: 0.25            # [T1]
    pad_lateral_n_per_m: 1.5e7                # fastener lateral stiffness [T2]
    pad_lateral_loss_factor: 0.25             # assumed equal to the vertical one [T1]
    sleeper_mass_kg: 170.0                    # half sleeper (one rail seat) [T1]
    ballast_vertical_n_per_m: 2.0e7           # per half sleeper, 20 kN/mm [T1]
    ballast_vertical_loss_factor: 1.0         # [T1]
    ballast_lateral_n_per_m: 2.0e7            # per half sleeper: assumed equal to the vertical
    ballast_lateral_loss_factor: 1.0          # assumed equal to the vertical one [T1]

embedded:
  description: "grooved rail continuously embedded in an elastomer compound in a concrete slab (street track)"
  rail:
    mass_kg_per_m: 60.0                       # assumed: a 60 kg/m grooved rail (Ri60N class)
    bending_stiffness_vertical_n_m2: 6.8e6    # assumed: as 60E1 [T1]
    bending_stiffness_lateral_n_m2: 2.0e6     # assumed: the grooved rail's wide head and guard
  support:
    kind: continuous
    # the slab is taken as rigid: the elastomer is the only layer
    vertical_n_per_m2: 1.8e7                  # assumed: 1.2 mm rail deflection under 50 kN
    vertical_loss_factor: 0.25                # assumed: elastomer, as a rail pad [T1]
    lateral_n_per_m2: 1.0e7                   # assumed: the compound on the rail web, softer in shear
    lateral_loss_factor: 0.25                 # assumed as the vertical
