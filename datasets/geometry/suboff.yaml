# DARPA SUBOFF (DTRC model 5470) from its geometry, to compare the estimates with Roddy's (1990)
# captive-model derivatives (docs/estimation.md). Sources, via docs/spec/reference_data.md §4:
# - hull: Groves, Huang & Chang 1989 (DTRC/SHD-1298-01) equations for the bow, parallel middle
#   body, afterbody and cap (R_max = 0.8333333 ft), sampled at the stations below and converted
#   to metres (they agree with Roddy's Table 2 offsets to 5 digits; tests/estimation);
# - stern appendages: Groves Table 3, four identical fins at 0, 90, 180, 270 deg, chord
#   c(y) = 0.88859 - 0.466308 y ft, trailing edge 13.146284 ft from the nose. The tip radius is
#   ASSUMED at R_max (0.8333 ft; the transcribed table does not give the span). Integrating the
#   chord over the exposed span (the root follows the afterbody) gives one fin's planform area
#   0.2695 ft^2 (0.02504 m^2), geometric span 0.562 ft (aspect ratio 1.17, effective 2.34 with
#   the hull as a reflection plane), the fin's exposed section from 12.4895 ft to the trailing
#   edge, and the quarter chord of the mean chord at 12.7396 ft;
# - axes: Roddy's, 6.6042 ft (2.01296 m) aft of the nose, primes on L_BP = 13.9792 ft (4.26086 m);
# - mass: m' = 0.01833, the value that reproduces Roddy's G [D]: V = m' (L^3 / 2) = 0.70904 m^3;
#   CG and CB at the origin and a uniform solid's inertias (placeholders: none of them enters
#   an estimate).
# Not modelled: the sail (it acts in the horizontal plane; Roddy's vertical-plane Config 1 has it)
# and ring wing 1 of Roddy's Config 1 (its geometry is not among the public data here).
name: suboff_estimated
description: DARPA SUBOFF model 5470 estimated from its geometry (hull and stern appendages)
units: si
rho: 998.2             # kg/m^3, fresh water at 20 C (the DTRC basin; the primes do not depend on it)
g: 9.81
nu: 1.004e-6           # m^2/s, fresh water at 20 C
length: 4.26086        # m, L_BP (Roddy p. 3)
origin_from_nose: 2.01296
design_speed: 3.3439   # m/s, Roddy's 6.5 kn statics
hull:
  offsets:             # [distance aft of the nose, radius], m
    - [0.00000, 0.00000]   # 0.0000 ft
    - [0.00610, 0.04141]   # 0.0200 ft
    - [0.01524, 0.06335]   # 0.0500 ft
    - [0.03048, 0.08651]   # 0.1000 ft
    - [0.04572, 0.10303]   # 0.1500 ft
    - [0.06096, 0.11606]   # 0.2000 ft
    - [0.09144, 0.13594]   # 0.3000 ft
    - [0.12192, 0.15075]   # 0.4000 ft
    - [0.15240, 0.16238]   # 0.5000 ft
    - [0.21336, 0.17969]   # 0.7000 ft
    - [0.27432, 0.19233]   # 0.9000 ft
    - [0.36576, 0.20693]   # 1.2000 ft
    - [0.45720, 0.21902]   # 1.5000 ft
    - [0.54864, 0.22970]   # 1.8000 ft
    - [0.64008, 0.23893]   # 2.1000 ft
    - [0.73152, 0.24622]   # 2.4000 ft
    - [0.82296, 0.25111]   # 2.7000 ft
    - [0.91440, 0.25350]   # 3.0000 ft
    - [1.01600, 0.25400]   # 3.3333 ft
    - [3.24485, 0.25400]   # 10.6458 ft
    - [3.30835, 0.25360]   # 10.8542 ft
    - [3.37185, 0.25117]   # 11.0625 ft
    - [3.43535, 0.24562]   # 11.2708 ft
    - [3.49885, 0.23657]   # 11.4792 ft
    - [3.56235, 0.22405]   # 11.6875 ft
    - [3.62585, 0.20839]   # 11.8958 ft
    - [3.68935, 0.19011]   # 12.1042 ft
    - [3.75285, 0.16981]   # 12.3125 ft
    - [3.81635, 0.14818]   # 12.5208 ft
    - [3.87985, 0.12595]   # 12.7292 ft
    - [3.94335, 0.10388]   # 12.9375 ft
    - [4.00685, 0.08273]   # 13.1458 ft
    - [4.07035, 0.06334]   # 13.3542 ft
    - [4.13385, 0.04672]   # 13.5625 ft
    - [4.19735, 0.03458]   # 13.7708 ft
    - [4.26085, 0.02984]   # 13.9792 ft
    - [4.28244, 0.02907]   # 14.0500 ft
    - [4.30378, 0.02664]   # 14.1200 ft
    - [4.32206, 0.02287]   # 14.1800 ft
    - [4.33730, 0.01780]   # 14.2300 ft
    - [4.34645, 0.01309]   # 14.2600 ft
    - [4.35254, 0.00808]   # 14.2800 ft
    - [4.35610, 0.00000]   # 14.2917 ft
  crossflow_cd: 1.1    # Hoerner's circular cylinder, as for REMUS
fins:
  span: 0.254          # m, tip radius (ASSUMED at R_max)
  area: 0.02504        # m^2, one fin's exposed planform
  x_post: -1.87006     # m, the mean chord's quarter chord (12.7396 ft from the nose)
  x_fore: -1.79392     # m, the exposed root's leading edge (12.4895 ft)
  x_aft: -1.99397      # m, the trailing edge (13.146284 ft)
  aspect_ratio: 2.34   # effective: twice the geometric 1.17
  crossflow_cd: 0.56
mass:
  weight: 6943.0       # N, rho g V with V = 0.70904 m^3
  buoyancy: 6943.0
  cg: [0.0, 0.0, 0.0]
  cb: [0.0, 0.0, 0.0]
  inertia: {ixx: 21.15, iyy: 748.1, izz: 748.1}   # kg m^2, a uniform solid of the hull's shape (placeholder)
propulsion:
  model: none          # towed captive model
