# NPS AUV II: Healey & Lienard's complete prime (Gertler-Hagen) coefficient set.
#
# Source: A. J. Healey and D. Lienard, "Multivariable sliding mode control for autonomous diving
# and steering of unmanned underwater vehicles", IEEE J. Oceanic Eng. 18(3):327-339, 1993, as
# transcribed in Fossen's MSS toolbox (CRAFT/AUV/models/npsauv.m, rev. 2025-06-05; original
# VESSELS/npsauv.m by T. Lauvdal 1994). Transcription: docs/spec/reference_data.md §2.
# Values marked "H&L" are from that table, in the published sign convention.
#
# Conversions made here (docs/vehicles.md):
# - H&L have one stern-plane angle ds for both planes; subsim has a starboard and a port plane.
#   With both planes at ds, the per-plane coefficient is half the published one (Zds = ZDSS + ZDSP).
# - H&L have two bow planes (dbs, dbp) with the same coefficient (Zdb2 (dbs + dbp)); subsim has one
#   bow-plane angle db for both, so ZDB = 2 Zdb2 and likewise for X, M and K.
# - The propeller-race "n" terms multiply Healey's epsilon (the eta model below); they are the
#   XQDSN, XWDSN, XDSDSN (mean stern-plane angle), ZQN, ZWN, KPN, MQN, MWN, and the per-plane
#   *DSSN/*DSPN terms.
# - Kprop = Nprop = 0 in the published set: they would be KSTAR and NSTAR (u^2 terms), both 0.
name: nps_auv2
description: NPS AUV II, Healey & Lienard 1993 prime set (SI, 5.3 m, eta propulsion model)
units: si
constants:
  rho: 1025.0        # kg/m^3, MSS npsauv.m (current version; the original used 1000)
  g: 9.81            # m/s^2, MSS npsauv.m
  nu: 1.19e-6        # m^2/s, sea water at 15 C (not used by the Revised model)
length: 5.3          # m, H&L
mass:
  weight: 53400.0    # N, H&L (W = B)
  buoyancy: 53400.0  # N, H&L
  cg: [0.0, 0.0, 0.061]   # m, H&L
  cb: [0.0, 0.0, 0.0]     # m, H&L
  inertia:                # kg m^2, H&L
    ixx: 2038.0
    iyy: 13587.0
    izz: 13587.0
    ixy: -13.58
    iyz: -13.58
    ixz: -13.58
geometry:
  x_stern: -2.4      # m, ASSUMED (fins near the tail); enters no term of this set
  x_forward: 2.65    # m, bow at +L/2 (H&L crossflow strips over -L/2..L/2)
hull:
  # Block body of H&L's crossflow: breadth = height = 0.53 m over the length, 11 strips
  # (MSS npsauv.m). Rows: [distance aft of FP, half-breadth, half-height], m.
  offsets:
    - [0.00, 0.265, 0.265]
    - [0.53, 0.265, 0.265]
    - [1.06, 0.265, 0.265]
    - [1.59, 0.265, 0.265]
    - [2.12, 0.265, 0.265]
    - [2.65, 0.265, 0.265]
    - [3.18, 0.265, 0.265]
    - [3.71, 0.265, 0.265]
    - [4.24, 0.265, 0.265]
    - [4.77, 0.265, 0.265]
    - [5.30, 0.265, 0.265]
propulsion:
  model: eta
  x_prop: -2.65      # m, ASSUMED at the tail; the eta model does not use it
  eta:
    k_eta: 0.012     # eta = 0.012 n/u, n in rad/s (H&L)
    cd0: 0.00385     # X_prop' = Cd0 (|eta| eta - 1) (H&L)
    ct: 0.11236      # Ct = 0.008 L^2 |eta| eta / 2 = 0.11236 |eta| eta (H&L, L = 5.3)
# Autopilot gains made by the tuning rule of docs/maneuvers.md at the design speed, 1.59 m/s
# (`subsim describe --vehicle nps_auv2` prints them): used by maneuvers whose autopilot loops
# give no gains of their own.
autopilot_gains:
  heading: {kp: 2.022, ki: 0.09965, kd: 2.462}   # rad rudder / rad heading error, /s, s
  pitch: {kp: 4.42, ki: 0.3864, kd: 3.317}       # rad stern plane / rad pitch error
  depth: {kp: 7.874, ki: 0.3441, kd: 0}          # deg pitch / m depth error
coefficients:
  # crossflow drag (pure numbers), H&L Cdy, Cdz; moments use the same coefficients
  CDY: 0.5
  CDZ: 0.6
  CDM: 0.6
  CDN: 0.5
  # ---- X ----
  XPP: 7.0e-3        # H&L Xpp
  XQQ: -1.5e-2       # H&L Xqq
  XRR: 4.0e-3        # H&L Xrr
  XRP: 7.5e-4        # H&L Xpr
  XUDOT: -7.6e-3     # H&L Xudot
  XWQ: -2.0e-1       # H&L Xwq
  XVP: -3.0e-3       # H&L Xvp
  XVR: 2.0e-2        # H&L Xvr
  XQDSS: 1.25e-2     # H&L Xqds = 2.5e-2, per plane
  XQDSP: 1.25e-2     # H&L Xqds = 2.5e-2, per plane
  XQDB: -2.6e-3      # H&L Xqdb2 = -1.3e-3, two bow planes
  XRDR: -1.0e-3      # H&L Xrdr
  XVV: 5.3e-2        # H&L Xvv
  XWW: 1.7e-1        # H&L Xww
  XVDR: 1.7e-3       # H&L Xvdr
  XWDSS: 2.3e-2      # H&L Xwds = 4.6e-2, per plane
  XWDSP: 2.3e-2      # H&L Xwds = 4.6e-2, per plane
  XWDB: 1.0e-2       # H&L Xwdb2 = 0.5e-2, two bow planes
  XDSSDSS: -5.0e-3   # H&L Xdsds = -1.0e-2, per plane
  XDSPDSP: -5.0e-3   # H&L Xdsds = -1.0e-2, per plane
  XDRDR: -1.0e-2     # H&L Xdrdr
  XDBDB: -8.0e-3     # H&L Xdbdb2 = -4.0e-3 (original version only), two bow planes, ASSUMED
                     # to act as Xdbdb2 (dbs^2 + dbp^2)
  XQDSN: 2.0e-3      # H&L Xqdsn (x epsilon)
  XWDSN: 3.5e-3      # H&L Xwdsn (x epsilon)
  XDSDSN: -1.6e-3    # H&L Xdsdsn (x epsilon)
  # ---- Y ----
  YPDOT: 1.2e-4      # H&L Ypdot
  YRDOT: 1.2e-3      # H&L Yrdot
  YPQ: 4.0e-3        # H&L Ypq
  YQR: -6.5e-3       # H&L Yqr
  YVDOT: -5.5e-2     # H&L Yvdot
  YPU: 3.0e-3        # H&L Yp
  YRU: 3.0e-2        # H&L Yr
  YVQ: 2.4e-2        # H&L Yvq
  YWP: 2.3e-1        # H&L Ywp
  YWR: -1.9e-2       # H&L Ywr
  YVU: -1.0e-1       # H&L Yv
  YVW: 6.8e-2        # H&L Yvw
  YDR: 2.7e-2        # H&L Ydr
  # ---- Z ----
  ZQDOT: -6.8e-3     # H&L Zqdot
  ZPP: 1.3e-4        # H&L Zpp
  ZPR: 6.7e-3        # H&L Zpr
  ZRR: -7.4e-3       # H&L Zrr
  ZWDOT: -2.4e-1     # H&L Zwdot
  ZQU: -1.4e-1       # H&L Zq
  ZVP: -4.8e-2       # H&L Zvp
  ZVR: 4.5e-2        # H&L Zvr
  ZWU: -3.0e-1       # H&L Zw
  ZVV: -6.8e-2       # H&L Zvv
  ZDSS: -3.65e-2     # H&L Zds = -7.3e-2, per plane
  ZDSP: -3.65e-2     # H&L Zds = -7.3e-2, per plane
  ZDB: -2.6e-2       # H&L Zdb2 = -1.3e-2, two bow planes
  ZQN: -2.9e-3       # H&L Zqn (x epsilon)
  ZWN: -5.1e-3       # H&L Zwn (x epsilon)
  ZDSSN: -5.0e-3     # H&L Zdsn = -1.0e-2 (x epsilon), per plane
  ZDSPN: -5.0e-3     # H&L Zdsn = -1.0e-2 (x epsilon), per plane
  # ---- K ----
  KPDOT: -1.0e-3     # H&L Kpdot
  KRDOT: -3.4e-5     # H&L Krdot
  KPQ: -6.9e-5       # H&L Kpq
  KQR: 1.7e-2        # H&L Kqr
  KVDOT: 1.2e-4      # H&L Kvdot
  KPU: -1.1e-2       # H&L Kp
  KRU: -8.4e-4       # H&L Kr
  KVQ: -5.1e-3       # H&L Kvq
  KWP: -1.3e-4       # H&L Kwp
  KWR: 1.4e-2        # H&L Kwr
  KVU: 3.1e-3        # H&L Kv
  KVW: -1.9e-1       # H&L Kvw
  KDB: 0.0           # H&L Kdb2 = 0
  KPN: -5.7e-4       # H&L Kpn (x epsilon)
  KSTAR: 0.0         # H&L Kprop = 0
  # ---- M ----
  MQDOT: -1.7e-2     # H&L Mqdot
  MPP: 5.3e-5        # H&L Mpp
  MRP: 5.0e-3        # H&L Mpr
  MRR: 2.9e-3        # H&L Mrr
  MWDOT: -6.8e-3     # H&L Mwdot
  MQU: -6.8e-2       # H&L Muq
  MVP: 1.2e-3        # H&L Mvp
  MVR: 1.7e-2        # H&L Mvr
  MWU: 1.0e-1        # H&L Muw
  MVV: -2.6e-2       # H&L Mvv
  MDSS: -2.05e-2     # H&L Mds = -4.1e-2, per plane
  MDSP: -2.05e-2     # H&L Mds = -4.1e-2, per plane
  MDB: 7.0e-3        # H&L Mdb2 = 3.5e-3, two bow planes
  MQN: -1.6e-3       # H&L Mqn (x epsilon)
  MWN: -2.9e-3       # H&L Mwn (x epsilon; the 2014 fix Mwn w u)
  MDSSN: -2.6e-3     # H&L Mdsn = -5.2e-3 (x epsilon), per plane
  MDSPN: -2.6e-3     # H&L Mdsn = -5.2e-3 (x epsilon), per plane
  # ---- N ----
  NPDOT: -3.4e-5     # H&L Npdot
  NRDOT: -3.4e-3     # H&L Nrdot
  NPQ: -2.1e-2       # H&L Npq
  NQR: 2.7e-3        # H&L Nqr
  NVDOT: 1.2e-3      # H&L Nvdot
  NPU: -8.4e-4       # H&L Np
  NRU: -1.6e-2       # H&L Nr
  NVQ: -1.0e-2       # H&L Nvq
  NWP: -1.7e-2       # H&L Nwp
  NWR: 7.4e-3        # H&L Nwr
  NVU: -7.4e-3       # H&L Nv
  NVW: -2.7e-2       # H&L Nvw
  NDR: -1.3e-2       # H&L Ndr
  NSTAR: 0.0         # H&L Nprop = 0
