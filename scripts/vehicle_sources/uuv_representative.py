# SPDX-License-Identifier: BSD-3-Clause
"""A UUV at the thesis's scale: uuv_representative.yaml (its hull the SUBOFF profile, scaled)."""
import math
import os

from .common import OUT, fmt
from .suboff import integrate, suboff_radius


# ---------------------------------------------------------------------------------------------
# A UUV at the thesis's scale (docs/vehicles.md, "uuv_representative")
# ---------------------------------------------------------------------------------------------
# Wageningen B4-70, P/D = 1.0, Re = 2e6 (reference_data.md §8, evaluated from Bernitsas et al.
# 1981 via MSS WageningData): J, KT, 10 KQ.
B4_70 = [(0.0, 0.4547, 0.6754), (0.1, 0.4254, 0.6377), (0.2, 0.3919, 0.5942),
         (0.3, 0.3547, 0.5456), (0.4, 0.3142, 0.4921), (0.5, 0.2710, 0.4343),
         (0.6, 0.2256, 0.3727), (0.7, 0.1783, 0.3077), (0.8, 0.1297, 0.2397),
         (0.9, 0.0804, 0.1693), (1.0, 0.0307, 0.0969)]
# DNV-RP-C205 smooth-cylinder C_D at the listing's RETAB points (spec §4.4; reference_data §7).
CD_RE = [(1.0e4, 1.208), (1.425e4, 1.205), (2e4, 1.206), (3e4, 1.210), (4e4, 1.211),
         (5e4, 1.211), (6e4, 1.211), (7e4, 1.210), (8e4, 1.209), (9e4, 1.209), (1.0e5, 1.210),
         (1.425e5, 1.211), (2e5, 1.212), (3e5, 1.101), (4e5, 0.745), (5e5, 0.468), (6e5, 0.311),
         (7e5, 0.292), (8e5, 0.311), (9e5, 0.339), (1.0e6, 0.370), (1.425e6, 0.476),
         (2e6, 0.558), (3e6, 0.632), (4e6, 0.657), (5e6, 0.678), (6e6, 0.678), (7e6, 0.678),
         (8e6, 0.678), (9e6, 0.678), (1.0e7, 0.678)]


def interp(table, x, col):
    for i in range(len(table) - 1):
        if table[i][0] <= x <= table[i + 1][0]:
            f = (x - table[i][0]) / (table[i + 1][0] - table[i][0])
            return table[i][col] + f * (table[i + 1][col] - table[i][col])
    raise ValueError(x)


def four_quadrant():
    """Open-water rows [J, KT, 10 KQ] covering JB in [-1, 1] (ASSUMED outside B4-70's J <= 1).

    Written through KTT = KT JB^2 and KQQ = KQ JB^2 (JB = sign(J)/sqrt(1+J^2)), which are
    finite at n = 0: first quadrant from B4-70 for J <= 1; for J > 1 a linear blend in JB from
    the J = 1 value to a locked-propeller drag KTT(0) = -0.15 and torque 10 KQQ(0) = -0.10
    (flow drives the shaft ahead); backing at ahead speed (J < 0) blends from those values to
    bollard astern KT(-0) = -0.70 KT(0), KQ(-0) = -0.70 KQ(0) (astern efficiency 70 %).
    """
    rows = []
    jb_of = lambda j: (1.0 if j >= 0 and not str(j).startswith("-") else -1.0) / math.sqrt(1 + j * j)
    ktt0, kqq0 = -0.15, -0.10
    # J > 1 region
    jb1 = 1 / math.sqrt(2.0)
    ktt1, kqq1 = 0.0307 * 0.5, 0.0969 * 0.5
    for j in [20.0, 7.0, 3.5, 2.2, 1.6, 1.25]:
        jb = 1 / math.sqrt(1 + j * j)
        f = jb / jb1
        ktt = ktt0 + f * (ktt1 - ktt0)
        kqq = kqq0 + f * (kqq1 - kqq0)
        rows.append((j, ktt / jb ** 2, kqq / jb ** 2))
    rows += [(j, kt, kq) for j, kt, kq in B4_70]
    kt_ast, kq_ast = -0.70 * 0.4547, -0.70 * 0.6754
    for j in [-20.0, -7.0, -3.5, -2.2, -1.6, -1.0, -0.6, -0.3]:
        jb = 1 / math.sqrt(1 + j * j)  # |JB|
        ktt = ktt0 + jb * (kt_ast - ktt0)
        kqq = kqq0 + jb * (kq_ast - kqq0)
        rows.append((j, ktt / jb ** 2, kqq / jb ** 2))
    rows.append(("-0.0", kt_ast, kq_ast))
    return rows


def uuv():
    rho, g = 1.9905, 32.2
    L, D_hull = 42.0, 4.0
    scale = D_hull / (2 * 0.8333333)  # SUBOFF bow and afterbody scaled to 4 ft diameter
    bow, aft = 3.333333 * scale, (14.291667 - 10.645833) * scale

    def radius(x):
        if x < bow:
            return scale * suboff_radius(x / scale)
        if x <= L - aft:
            return D_hull / 2
        return scale * suboff_radius(10.645833 + (x - (L - aft)) / scale)

    n = 51
    stations = [L * i / (n - 1) for i in range(n)]
    xs = [L * i / 8400 for i in range(8401)]
    area = [math.pi * radius(x) ** 2 for x in xs]
    vol = integrate(xs, area)
    wetted = integrate(xs, [2 * math.pi * radius(x) for x in xs])
    mass = rho * vol
    weight = mass * g
    x_fwd = 21.0
    iyy = mass / vol * integrate(xs, [a * (x_fwd - x) ** 2 + a * radius(x) ** 2 / 4
                                      for a, x in zip(area, xs)])
    ixx = mass / vol * integrate(xs, [a * radius(x) ** 2 / 2 for a, x in zip(area, xs)])
    m_prime = mass / (0.5 * rho * L ** 3)

    # Propeller and self propulsion: thrust (1 - t) balances R = rho/2 S C_T V^2.
    D, w, t, eta_s, c_t = 3.0, 0.2, 0.1, 0.95, 3.2e-3
    K = 0.5 * wetted * c_t / ((1 - t) * D * D * (1 - w) ** 2)
    # The simulator reads the open-water table as KTT = KT JB^2 interpolated linearly in
    # JB = 1/sqrt(1 + J^2) (ahead), so the balance is solved in that reading: thrust
    # rho D^2 (Va^2 + (nD)^2) KTT(JB) (1 - t) = R, i.e. KTT(JB) (1 + J^2) / J^2 = K.
    ow = [(1.0 / math.sqrt(1 + j * j), kt / (1 + j * j), kq / 10 / (1 + j * j))
          for j, kt, kq in four_quadrant() if not str(j).startswith("-")]
    ow.sort()

    def kt_kq(j):  # KT, KQ at advance ratio j > 0 as the simulator reads them
        jb = 1.0 / math.sqrt(1 + j * j)
        return (interp(ow, jb, 1) * (1 + j * j), interp(ow, jb, 2) * (1 + j * j))

    lo, hi = 0.3, 1.0  # KT(J)/J^2 = K, decreasing in J
    for _ in range(200):
        mid = 0.5 * (lo + hi)
        if kt_kq(mid)[0] / mid ** 2 > K:
            lo = mid
        else:
            hi = mid
    J = 0.5 * (lo + hi)
    kq = kt_kq(J)[1]
    sp = []
    for kt_speed in range(0, 22, 2):
        V = kt_speed * 1.6878
        R = 0.5 * rho * wetted * c_t * V * V
        nps = (1 - w) * V / (J * D)
        Q = rho * nps ** 2 * D ** 5 * kq
        sp.append((kt_speed, 60 * nps, R * V / 550, 2 * math.pi * nps * Q / (550 * eta_s)))

    xs_fin = -18.5
    x_prop = -20.0
    a_lift = 3.0  # /rad, fin lift slope (ASSUMED, aspect ratio about 2)
    # Steady race at the fins (spec §6.3, with the race areas below): the Revised control
    # derivatives hold the fins at the steady race c0, so the race coefficients are scaled to
    # give the same force there: Y_dre c0² = Y_dr u², i.e. Y_dre = Y_dr (u/c0)².
    racet3 = racet5 = 1.0 / 2.8
    racet4 = racet6 = 0.5 * (0.9 / 1.4 + 0.9 / 1.4)
    shp_max, v_max, rpm_max = sp[-1][3], sp[-1][0] * 1.6878, sp[-1][1]
    ktss = 550 * shp_max * eta_s * 3600 / (v_max * rho * rpm_max ** 2 * D ** 4)
    k_fwd = 0.118  # Savart table at x' = 2 (x_s - x_p) / D = 1.0
    V = 10 * 1.6878
    Va, nD = (1 - w) * V, sp[5][1] / 60 * D
    uss = -Va + math.sqrt(Va * Va + 8 * ktss * nD * nD / math.pi)
    c0 = math.sqrt(racet3 * (Va + k_fwd * uss) ** 2 + racet4 * Va * Va)
    race_scale = (V / c0) ** 2
    S_fin = 1.4
    ydr = 2 * S_fin * a_lift / L ** 2
    ndr = xs_fin / L * ydr
    zds = -S_fin * a_lift / L ** 2
    mds = -(xs_fin / L) * zds
    yhv = -1.19 * 2 * S_fin / L ** 2
    nhv = xs_fin / L * yhv
    mhw = -(xs_fin / L) * yhv
    cubic = -1.0 / (3 * 0.5585 ** 2)  # 32-degree rule, spec §7.3

    c = []  # (name, value, note)
    sub = [("ZWU", -0.013910), ("MWU", 0.010324), ("ZQU", -0.007545), ("MQU", -0.003702),
           ("ZWDOT", -0.014529), ("MWDOT", -0.000561), ("ZQDOT", -0.000633),
           ("MQDOT", -0.000860)]
    for nme, val in sub:
        c.append((nme, val, "SUBOFF, Roddy 1990 Table 4 Config 1"))
    c += [("YVU", -0.013910, "axisymmetric: Z_w (SUBOFF)"),
          ("NVU", -0.010324, "axisymmetric: -M_w (SUBOFF)"),
          ("YRU", 0.007545, "axisymmetric: -Z_q (SUBOFF)"),
          ("NRU", -0.003702, "axisymmetric: M_q (SUBOFF)"),
          ("YVDOT", -0.014529, "axisymmetric: Z_wdot (SUBOFF)"),
          ("NRDOT", -0.000860, "axisymmetric: M_qdot (SUBOFF)"),
          ("YRDOT", 0.000633, "axisymmetric: -Z_qdot (SUBOFF)"),
          ("NVDOT", 0.000561, "axisymmetric: -M_wdot (SUBOFF)"),
          ("XUDOT", -0.022 * m_prime, "Lamb k1 = 0.022 for L/D = 10.5, times m'")]
    # Added-mass (Kirchhoff) cross terms of an axisymmetric body with diagonal added mass:
    # X = Zwdot w q - Yvdot v r, Y = -Zwdot w p, Z = Yvdot v p, M = (A66 - A44) p r,
    # N = (A44 - A55) p q (A44 = -Kpdot, A55 = -Mqdot, A66 = -Nrdot). Terms odd under either
    # reflection of a body with no sail (Z_vv, N_vw, K_vw, ...) vanish by symmetry.
    zwd, yvd, kpd, mqd, nrd = -0.014529, -0.014529, -2.0e-5, -0.000860, -0.000860
    c += [("XWQ", zwd, "Kirchhoff: Z_wdot"), ("XVR", -yvd, "Kirchhoff: -Y_vdot"),
          ("YWP", -zwd, "Kirchhoff: -Z_wdot"), ("ZVP", yvd, "Kirchhoff: Y_vdot"),
          ("MRP", -nrd + kpd, "Kirchhoff: K_pdot - N_rdot"),
          ("NPQ", -kpd + mqd, "Kirchhoff: M_qdot - K_pdot")]
    # Roll damping of the four fins: linear K_p = -4 S a r_f^2 u, quadratic from their drag,
    # with the fin centre of pressure r_f = 1.5 ft off the axis (ASSUMED).
    rf = 1.5
    c += [("KPU", -4 * S_fin * a_lift * rf ** 2 / L ** 4, "fins: -4 S a r_f^2 / L^4"),
          ("KPABP", -1.19 * 4 * S_fin * rf ** 3 / L ** 5, "fins: -C_D 4 S r_f^3 / L^5")]
    c += [("KPDOT", -2.0e-5, "ASSUMED: fins only on a round hull"),
          ("YDR", ydr, f"fins: 2 x {S_fin} ft^2 x {a_lift}/rad / L^2"),
          ("NDR", ndr, "fins: x_s/L x Y_dr"),
          ("ZDSS", zds, f"fins: -{S_fin} ft^2 x {a_lift}/rad / L^2, per plane"),
          ("ZDSP", zds, "per plane"),
          ("MDSS", mds, "fins: -(x_s/L) x Z_ds, per plane"),
          ("MDSP", mds, "per plane"),
          ("XDRDR", -0.37 * ydr, "NPS ratio Xdrdr/Ydr = -0.37 applied to Y_dr"),
          ("XDSSDSS", 0.37 * zds, "NPS ratio applied to Z_ds, per plane"),
          ("XDSPDSP", 0.37 * zds, "per plane"),
          ("YHVABV", yhv, "spec §3.4: flat plate C_D 1.19 on 2 x 1.4 ft^2, / L^2"),
          ("ZHWABW", yhv, "spec §3.4"),
          ("NHVABV", nhv, "spec §3.4: x_s/L x Y_HV|V|"),
          ("MHWABW", mhw, "spec §3.4: -x_s/L x Z_HW|W|"),
          ("YDRE", race_scale * ydr, f"Y_dr (u/c0)^2 = Y_dr x {race_scale:.4f}: the same force at the steady race"),
          ("NDRE", race_scale * ndr, "N_dr (u/c0)^2"),
          ("ZDSSE", race_scale * zds, "Z_dss (u/c0)^2"), ("ZDSPE", race_scale * zds, "Z_dsp (u/c0)^2"),
          ("MDSSE", race_scale * mds, "M_dss (u/c0)^2"), ("MDSPE", race_scale * mds, "M_dsp (u/c0)^2"),
          ("YDRE3", cubic * race_scale * ydr, "32-degree rule, spec §7.3"),
          ("NDRE3", cubic * race_scale * ndr, "32-degree rule"),
          ("ZDSSE3", cubic * race_scale * zds, "32-degree rule"),
          ("ZDSPE3", cubic * race_scale * zds, "32-degree rule"),
          ("MDSSE3", cubic * race_scale * mds, "32-degree rule"),
          ("MDSPE3", cubic * race_scale * mds, "32-degree rule"),
          ("YDRE3R", cubic * race_scale * ydr, "reversed flow = forward (listing, AMBIG-16)"),
          ("NDRE3R", cubic * race_scale * ndr, "reversed flow = forward"),
          ("ZDSSE3R", cubic * race_scale * zds, "reversed flow = forward"),
          ("ZDSPE3R", cubic * race_scale * zds, "reversed flow = forward"),
          ("MDSSE3R", cubic * race_scale * mds, "reversed flow = forward"),
          ("MDSPE3R", cubic * race_scale * mds, "reversed flow = forward"),
          ("XDRE2", -0.37 * race_scale * ydr, "as XDRDR, (u/c0)^2"),
          ("XDSSE2", 0.37 * race_scale * zds, "as XDSSDSS, (u/c0)^2"),
          ("XDSPE2", 0.37 * race_scale * zds, "as XDSPDSP, (u/c0)^2"),
          ("CDY", 0.6, "ASSUMED: supercritical cylinder, DNV C_D near 0.6 at Re ~ 2e6"),
          ("CDZ", 0.6, "as CDY"), ("CDM", 0.6, "as CDY"), ("CDN", 0.6, "as CDY")]

    lines = f"""# A UUV at the scale of Hickey's thesis vehicle, for the thesis maneuvers.
# GENERATED by scripts/make_vehicles.py; edit the script, not this file. Construction and
# caveats: docs/vehicles.md. Not a real vehicle: no coefficient set of the thesis vehicle is
# public (spec AMBIG-45); this one is assembled from the public data, each value's source beside it.
#
# - Scale from the thesis (spec §1.6): hull diameter 4 ft; four fins of 1.4 ft^2, quarter chord
#   18.5 ft aft of the CG; BG = 1/2 in (z_G = 0.04166 ft, buoyant-rise run).
# - Hull: the SUBOFF bow and afterbody (Groves et al. 1989) scaled to 4 ft diameter, with the
#   parallel mid-body stretched to {L:g} ft overall (L/D = 10.5); {n} uniform stations.
#   Weight = buoyancy = rho g V with V = {fmt(vol)} ft^3 from the profile (m' = {fmt(m_prime)}).
#   Inertias of a uniform solid of revolution (ASSUMED).
# - Linear heave/pitch derivatives and added masses: SUBOFF, Roddy 1990 Table 4 (measured);
#   the horizontal plane by axisymmetry (no sail).
# - Cross terms: the added-mass (Kirchhoff) terms of an axisymmetric body from those added
#   masses; terms that the two reflection symmetries of a hull without a sail make zero are
#   zero. Roll damping from the fins. (NPS AUV II's cross and roll terms belong to a much
#   fuller, box-like body and made this hull's roll stiff and unstable; they are not used.)
# - Control derivatives from the fin geometry (lift slope 3.0/rad, ASSUMED). Stern planes in
#   the DTNSRDC sign convention (Z_ds < 0 for trailing edge down).
# - Zero-speed fin terms by spec §3.4; race coefficients Y_dre = Y_dr (u/c0)^2 (the Revised
#   derivatives hold the fins at the steady race c0, spec §7.4) and stall by the 32-degree rule.
# - Propeller: Wageningen B4-70, P/D = 1.0, D = {D} ft, 4 quadrants as stated in the script;
#   self-propulsion table from R = rho/2 S C_T V^2 (S = {fmt(wetted)} ft^2, C_T = {c_t}, ASSUMED)
#   with wake fraction {w}, thrust deduction {t}, shaft efficiency {eta_s}.
name: uuv_representative
description: thesis-scale UUV (fss, 42 ft x 4 ft, fins 1.4 ft^2 at 18.5 ft, B4-70 propeller)
units: fss
constants:
  rho: {rho}        # slug/ft^3, sea water (spec AMBIG-49 default)
  g: {g}            # ft/s^2 (spec §1.3)
  nu: 1.2e-5         # ft^2/s (listing VISCOS)
length: {L}
mass:
  weight: {fmt(weight)}   # lbf = rho g V
  buoyancy: {fmt(weight)}
  cg: [0.0, 0.0, 0.04166]   # ft, BG = 1/2 in (thesis §3.3.1)
  cb: [0.0, 0.0, 0.0]
  inertia:
    ixx: {fmt(ixx)}   # slug ft^2, ASSUMED uniform solid
    iyy: {fmt(iyy)}
    izz: {fmt(iyy)}
geometry:
  x_stern: {xs_fin}     # ft, fin quarter chord (thesis §3.2: about 18.5 ft aft)
  x_forward: {x_fwd}    # ft, nose ahead of the CG (mid-length)
hull:
  offsets:           # [distance aft of nose, half-breadth, half-height], ft
""".splitlines()
    lines += [f"    - [{fmt(x)}, {fmt(radius(x))}, {fmt(radius(x))}]" for x in stations]
    lines += ["  cd_re_table:       # DNV-RP-C205 smooth cylinder at the listing's RETAB (spec §4.4)"]
    lines += [f"    - [{r:g}, {cd}]" for r, cd in CD_RE]
    lines += f"""propulsion:
  model: rihsim
  x_prop: -20.0      # ft, 1 ft forward of the tail; 1.0 propeller radius aft of the fins
  rihsim:
    diameter: {D}
    wake_fraction: {w}       # ASSUMED (DSTO REMUS value)
    thrust_deduction: {t}    # ASSUMED (DSTO REMUS value)
    wake_beta: 0.0
    thrust_beta: 0.0
    shaft_efficiency: {eta_s}
    shaft_inertia: 1.5       # slug ft^2, ASSUMED (motor, shaft and propeller)
    open_water:              # [J, KT, 10 KQ]; J = -0.0 is bollard astern
""".splitlines()
    for j, kt, kq in four_quadrant():
        jj = j if isinstance(j, str) else fmt(j)
        lines.append(f"      - [{jj}, {fmt(kt)}, {fmt(kq)}]")
    lines.append("    self_propulsion:         # [speed kt, rpm, EHP hp, SHP hp] (derived, see header)")
    for row in sp:
        lines.append("      - [" + ", ".join(fmt(x) for x in row) + "]")
    lines += f"""race:                # spec §6.2 (ASSUMED: race radius about 1.3 ft at the fins)
  rudder_area_top: 1.4
  rudder_area_bottom: 1.4
  rudder_in_race_top: 0.5
  rudder_in_race_bottom: 0.5
  stern_plane_area: 2.8
  stern_plane_in_race: 1.0
coefficients:
""".splitlines()
    for nme, val, note in c:
        lines.append(f"  {nme}: {fmt(val)}   # {note}")
    with open(os.path.join(OUT, "uuv_representative.yaml"), "w") as f:
        f.write("\n".join(lines) + "\n")
    print(f"uuv: V = {vol:.1f} ft^3, S = {wetted:.1f} ft^2, m' = {m_prime:.5f}, J = {J:.4f}, "
          f"c0/u = {c0 / V:.4f}, race scale {race_scale:.4f}")
    for row in sp:
        print("  ", [round(x, 2) for x in row])
