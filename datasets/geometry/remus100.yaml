# REMUS 100's geometry as Prestero (2001) gives it (docs/spec/reference_data.md §1.2):
# the Myring hull of Table 2.1, the fins of Table 2.2 and Fig. 2-3 (with the section ends of T6),
# the mass properties of Table 2.3, and his constant thrust and torque at 1500 rpm (Table C.9).
# `subsim estimate --geometry remus100` turns it into a vehicle file; docs/estimation.md compares
# the estimates with Prestero's computed coefficients.
name: remus100_estimated
description: REMUS 100 estimated from its geometry (Prestero 2001 methods)
units: si
rho: 1030.0            # kg/m^3 (T3, T4)
g: 9.81
length: 1.33           # m, Table 2.1
origin_from_nose: 0.611  # m: the body axes at the centre of buoyancy (T1)
design_speed: 1.54     # m/s, 1500 rpm
hull:
  myring: {a: 0.191, a_offset: 0.0165, b: 0.654, c: 0.541, c_offset: 0.0368, n: 2, theta: 0.436, d: 0.191}
  crossflow_cd: 1.1    # Hoerner's circular cylinder (Prestero eq. 3.13)
  friction: prestero   # his C_sf on π l d (eq. 3.6); the default is the ITTC 1957 line on the wetted area
fins:
  span: 0.131          # m, a_fin: the tip's height above the centreline (Fig. 2-3)
  area: 6.65e-3        # m^2, planform area of one fin (T4, T6)
  x_post: -0.638       # m, the fin post (Table 2.2)
  x_fore: -0.611       # m, fore end of the fin section (T6)
  x_aft: -0.685        # m, aft end of the fin section (T6)
  aspect_ratio: 2.21   # effective (T4, T6): c_La 3.12 by Whicker & Fehlner
  crossflow_cd: 0.56   # Hoerner's flat fin (Prestero eq. 3.14)
  effectiveness: 0.902 # Prestero's fin lift is 0.902 x 1/2 rho c_La S_fin (Table C.10, per T1)
mass:
  weight: 299.0        # N, Table 2.3
  buoyancy: 299.0      # N, neutrally trimmed as in Prestero's runs (306 N as weighed)
  cg: [0.0, 0.0, 0.0196]
  cb: [0.0, 0.0, 0.0]
  inertia: {ixx: 0.177, iyy: 3.45, izz: 3.45}
propulsion:
  model: quadratic
  x_prop: -0.7217
  quadratic:
    t_nn: 0.0001564399075   # 3.86 N at 1500 rpm (Table C.9), T = t_nn n|n|, n in rad/s
    q_nn: -2.200696109e-05  # -0.543 N m at 1500 rpm
