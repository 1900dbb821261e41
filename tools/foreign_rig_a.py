"""Rig A recordings from a model that is not geartwin's (issue 5 §5: "judged on
recordings of rig A it has never seen, made by models that are not geartwin's").

A seed-000-style six-degree-of-freedom gear pair written here from the rig A
data sheet alone (shared/rigs/rig_a.md), with none of geartwin's code or tables:

- mesh stiffness: ROSS 3.0's single-pair stiffness (`tools/ross_tvms.py
  --csv-dir`, potential energy method with ROSS's own trochoid fillet and
  Sainsot foundation), laid over the path of contact as ROSS's `Mesh` lays it
  (see `pinion_stiffness_table`), summed over the pairs in contact;
- conjugate contact (no tip-corner contact), contact loss allowed:
  F = max(0, k(psi) d + c_m d') for d > 0, else 0 (seed 000 §2.1), with the
  constant mesh damping c_m = 2 zeta sqrt(k_mean m_e), zeta = 0.07 (rig A sheet;
  `--damping-follows-k`: 2 zeta sqrt(k(psi) m_e), as some seed-style models take it);
- a torque-driven drive: load torque T_g = T_p r_bg / r_bp on the gear and a
  motor torque from a PD speed loop (5 Hz, damping 0.7) on the pinion that
  follows a reference speed which wanders sinusoidally by a few tenths of a
  percent (not geartwin's polynomial drift);
- effects in their textbook forms: run-out as the kinematic error
  e sin(psi - phi + alpha_w) added to the mesh deflection (no centre-distance
  change; on the gear, -e sin(psi_g - phi - alpha_w)); unbalance as the rotating force m e Omega^2 on the pinion centre
  (`unbalance_kg_m`), or as the pinion's mass centre U/m off its axis
  (`mass_centre_unbalance_kg_m`: Newton-Euler of the rigid disc, written here
  from the rigid-body equations, m c'' = F and I_c psi'' = T - (c - p) x F); a
  support stiffness other than the sheet's; a localised tooth fault as one
  pinion tooth's pair stiffness scaled by (1 - loss) while it meshes;
- accelerations: means over each sample period (an integrating front end;
  `--point-samples`: values at the sample instants);
- noise: white Gaussian, the same standard deviation on both channels, a
  fraction of the noise-free acc_y RMS; tacho once per pinion revolution at
  pinion angle 0 (tooth 0's centre line at the pitch point; the driving flank
  of tooth k reaches the pitch point pi/(2z) before its centre line does).

    /tmp/rossvenv/bin/python tools/ross_tvms.py --pair rig_a_23_84 --csv-dir DIR
    /tmp/rossvenv/bin/python tools/foreign_rig_a.py --pair DIR/rig_a_23_84_pair.csv --out-dir OUT [--case NAME ...]

Writes OUT/NAME.csv (time_s, acc_x, acc_y, tacho) and OUT/NAME.json (the rig A
sidecar, plus "truth": what the case holds). Needs numpy and scipy.
"""

import argparse
import json
import math
import os
import sys
import time

import numpy as np
from scipy.integrate import solve_ivp

# Rig A data sheet.
MODULE, Z_P, Z_G = 2e-3, 23, 84
ALPHA = math.radians(20.0)
M_P, I_P, M_G, I_G = 0.22, 4.86e-5, 1.9, 3.51e-3
K_SUP, C_SUP_P, C_SUP_G = 1.0e8, 800.0, 2000.0
ZETA_MESH = 0.07
RATE_HZ = 25600.0

R_BP = MODULE * Z_P / 2 * math.cos(ALPHA)
R_BG = MODULE * Z_G / 2 * math.cos(ALPHA)
PITCH_ROLL = R_BP * math.tan(ALPHA)  # standard centre distance: alpha_w = alpha
M_E = 1.0 / (R_BP**2 / I_P + R_BG**2 / I_G)

CASES = {
    # name: (pinion torque N m, effects, noise fraction, drift amplitude, seed)
    "foreign_control_40nm": (40.0, {}, 0.10, 0.003, 1),
    "foreign_control_10nm": (10.0, {}, 0.10, 0.002, 2),
    "foreign_eccentricity_pinion": (40.0, {"eccentricity_um": 6.0, "phase_deg": 40.0}, 0.10, 0.003, 3),
    "foreign_eccentricity_gear": (40.0, {"gear_eccentricity_um": 6.0, "phase_deg": 200.0}, 0.10, 0.003, 7),
    "foreign_unbalance_pinion": (40.0, {"unbalance_kg_m": 0.02, "phase_deg": 120.0}, 0.02, 0.002, 4),
    "foreign_support_pinion": (40.0, {"pinion_support_n_per_m": 6e7}, 0.10, 0.003, 5),
    "foreign_tooth_pinion": (40.0, {"tooth": 7, "stiffness_loss": 0.3}, 0.10, 0.002, 6),
    "foreign_mass_centre_pinion": (40.0, {"mass_centre_unbalance_kg_m": 2e-5, "phase_deg": 250.0}, 0.10, 0.003, 8),
}


def path_of_contact():
    """Driving rolls where contact starts (the gear's tip circle meets the line of
    action) and ends (the pinion's tip circle), m."""
    r_ap, r_ag = MODULE * (Z_P / 2 + 1), MODULE * (Z_G / 2 + 1)
    a = MODULE * (Z_P + Z_G) / 2
    start = a * math.sin(ALPHA) - math.sqrt(r_ag**2 - R_BG**2)
    return start, math.sqrt(r_ap**2 - R_BP**2)


def pinion_stiffness_table(pair_csv, tooth_loss, physical_roll, points_per_mesh=512):
    """Total mesh stiffness over one pinion revolution, N/m, at psi_i = 2 pi i / n.

    ROSS's single-pair curve runs over the driving pressure angle from the
    pinion's form circle to its tip (alpha_c .. alpha_a), 10.55 mm of roll on
    rig A where the path of contact is 10.11 mm; ROSS's `Mesh` lays it over the
    contact ratio's mesh periods linearly in alpha (`get_variable_equivalent_
    stiffness`). By default the pair is read that way: the fraction u of its way
    along the data sheet's path (timing right, contact ratio 1.713) picks
    alpha_c + u (alpha_a - alpha_c). With `physical_roll`, at its own roll
    s = r_bp tan(alpha), the curve cut to the path.
    """
    data = np.loadtxt(pair_csv, delimiter=",", skiprows=1)
    alpha, k = data[:, 0], data[:, 1]
    start, end = path_of_contact()
    if physical_roll:
        s = R_BP * np.tan(alpha)
        keep = (s >= start) & (s <= end)
        k = np.concatenate([[np.interp(start, s, k)], k[keep], [np.interp(end, s, k)]])
        s = np.concatenate([[start], s[keep], [end]])
    else:
        s = start + (alpha - alpha[0]) / (alpha[-1] - alpha[0]) * (end - start)
    n = Z_P * points_per_mesh
    psi = 2 * math.pi * np.arange(n) / n
    period = 2 * math.pi / Z_P
    lead = math.pi / (2 * Z_P)  # the driving flank leads the centre line at the pitch circle
    total = np.zeros(n)
    for j in range(-Z_P, 2 * Z_P):
        roll = PITCH_ROLL + R_BP * (psi - j * period + lead)
        inside = (roll >= s[0]) & (roll <= s[-1])
        kj = np.where(inside, np.interp(roll, s, k), 0.0)
        if tooth_loss and j % Z_P == tooth_loss[0]:
            kj *= 1.0 - tooth_loss[1]
        total += kj
    return psi, total


class Rig:
    def __init__(self, pair_csv, torque_nm, effects, drift, seed, physical_roll, damping_follows_k=False):
        loss = (effects["tooth"], effects["stiffness_loss"]) if "tooth" in effects else None
        self.k_tab = pinion_stiffness_table(pair_csv, loss, physical_roll)[1]
        self.n_tab = len(self.k_tab)
        healthy = pinion_stiffness_table(pair_csv, None, physical_roll)[1]
        self.k_mean = float(healthy.mean())
        self.c_mesh = 2 * ZETA_MESH * math.sqrt(self.k_mean * M_E)
        self.damping_follows_k = damping_follows_k
        self.t_p, self.t_g = torque_nm, torque_nm * R_BG / R_BP
        self.k_sup_p = effects.get("pinion_support_n_per_m", K_SUP)
        self.ecc = effects.get("eccentricity_um", 0.0) * 1e-6
        self.ecc_gear = effects.get("gear_eccentricity_um", 0.0) * 1e-6
        self.ecc_phase = math.radians(effects.get("phase_deg", 0.0))
        self.unb = effects.get("unbalance_kg_m", 0.0)
        self.unb_centre = effects.get("mass_centre_unbalance_kg_m", 0.0)
        self.unb_phase = math.radians(effects.get("phase_deg", 0.0))
        self.omega0 = 1800 * 2 * math.pi / 60
        rng = np.random.default_rng(seed)
        self.drift_amp = drift
        self.drift_f = 0.12 + 0.1 * rng.random()  # Hz: a slow wander
        self.drift_ph = 2 * math.pi * rng.random()
        j = I_P + I_G * (R_BP / R_BG) ** 2
        wc = 2 * math.pi * 5.0
        self.kp, self.kd = j * wc**2, 2 * 0.7 * j * wc

    def nominal(self, t):
        """Reference pinion angle, speed and acceleration."""
        a, w, p, o = self.drift_amp, 2 * math.pi * self.drift_f, self.drift_ph, self.omega0
        phi = o * t - o * a / w * (math.cos(w * t + p) - math.cos(p))
        return phi, o * (1 + a * math.sin(w * t + p)), o * a * w * math.cos(w * t + p)

    def stiffness(self, psi):
        u = (psi % (2 * math.pi)) / (2 * math.pi) * self.n_tab
        i = int(u) % self.n_tab
        f = u - int(u)
        return self.k_tab[i] * (1 - f) + self.k_tab[(i + 1) % self.n_tab] * f

    def rhs(self, t, y, probes=False):
        xp, yp, tp, xg, yg, tg, vxp, vyp, vtp, vxg, vyg, vtg = y
        phi, omega, alpha = self.nominal(t)
        psi = phi + tp
        d = yp + R_BP * tp - yg + R_BG * tg
        dd = vyp + R_BP * vtp - vyg + R_BG * vtg
        if self.ecc:
            d += self.ecc * math.sin(psi - self.ecc_phase + ALPHA)
            dd += self.ecc * (omega + vtp) * math.cos(psi - self.ecc_phase + ALPHA)
        if self.ecc_gear:
            # The gear's offset pushes its flank back along the line of action:
            # -e sin(psi_g - phi - alpha), psi_g the gear's angle (its tooth 0
            # taken at the pitch point with the pinion's; phases not compared).
            psi_g = psi * Z_P / Z_G
            d -= self.ecc_gear * math.sin(psi_g - self.ecc_phase - ALPHA)
            dd -= self.ecc_gear * (omega + vtp) * Z_P / Z_G * math.cos(psi_g - self.ecc_phase - ALPHA)
        f = 0.0
        if d > 0:
            k = self.stiffness(psi)
            c = 2 * ZETA_MESH * math.sqrt(k * M_E) if self.damping_follows_k else self.c_mesh
            f = max(0.0, k * d + c * dd)
        fx = fy = 0.0
        if self.unb:
            w = omega + vtp
            fx = self.unb * w * w * math.cos(psi - self.unb_phase)
            fy = self.unb * w * w * math.sin(psi - self.unb_phase)
        motor = self.t_p - self.kp * tp - self.kd * vtp
        ax_p = (fx - self.k_sup_p * xp - C_SUP_P * vxp) / M_P
        ay_p = (fy - f - self.k_sup_p * yp - C_SUP_P * vyp) / M_P
        at_p = (motor - R_BP * f) / I_P - alpha
        if self.unb_centre:
            # The mass centre c = p + s/m, s = U (cos b, sin b), b = psi - phase:
            # m c'' = F gives p'' = F/m + (b'^2 s - b'' z x s)/m, and the moment
            # of F (applied at the axis) about c gives I_c b'' = T - (s x F)/m.
            u = self.unb_centre
            b = psi - self.unb_phase
            sx, sy = u * math.cos(b), u * math.sin(b)
            f_x, f_y = ax_p * M_P, ay_p * M_P
            torque = (at_p + alpha) * I_P
            i_c = I_P - u * u / M_P
            bdd = (torque - (sx * f_y - sy * f_x) / M_P) / i_c
            bd = omega + vtp
            ax_p = (f_x + bd * bd * sx + bdd * sy) / M_P
            ay_p = (f_y + bd * bd * sy - bdd * sx) / M_P
            at_p = bdd - alpha
        ax_g = (-K_SUP * xg - C_SUP_G * vxg) / M_G
        ay_g = (f - K_SUP * yg - C_SUP_G * vyg) / M_G
        at_g = (self.t_g - R_BG * f) / I_G + alpha * R_BP / R_BG
        if probes:
            return ax_p, ay_p, psi
        return [vxp, vyp, vtp, vxg, vyg, vtg, ax_p, ay_p, at_p, ax_g, ay_g, at_g]

    def static_state(self):
        """Mean-stiffness static deflection: F = T_p / r_bp shared by the supports."""
        f = self.t_p / R_BP
        yp, yg = -f / self.k_sup_p, f / K_SUP
        d = f / self.k_mean
        tp = 0.0
        tg = (d - yp + yg) / R_BG
        return [0.0, yp, tp, 0.0, yg, tg] + [0.0] * 6


def run_case(name, pair_csv, out_dir, duration_s, settle_s, physical_roll, noise_override, damping_follows_k,
             point_samples):
    torque, effects, noise, drift, seed = CASES[name]
    if noise_override is not None:
        noise = noise_override
    rig = Rig(pair_csv, torque, effects, drift, seed, physical_roll, damping_follows_k)
    t0 = time.perf_counter()
    opts = dict(method="RK45", rtol=1e-7, atol=1e-13, max_step=4.0 / RATE_HZ)
    half = 0.5 / RATE_HZ
    start = solve_ivp(rig.rhs, (-settle_s, -half), rig.static_state(), **opts)
    if not start.success:
        sys.exit(f"{name}: settling failed: {start.message}")
    n = int(round(duration_s * RATE_HZ))
    t_eval = np.arange(n) / RATE_HZ
    if point_samples:
        grid = t_eval
    else:
        grid = (np.arange(n + 1) - 0.5) / RATE_HZ
    run = solve_ivp(rig.rhs, (-half, grid[-1]), start.y[:, -1], t_eval=grid, **opts)
    if not run.success:
        sys.exit(f"{name}: integration failed: {run.message}")
    if point_samples:
        probes = np.array([rig.rhs(t, run.y[:, i], probes=True) for i, t in enumerate(run.t)])
        acc_x, acc_y, psi = probes[:, 0], probes[:, 1], probes[:, 2]
    else:
        # Means over each sample period, (v(t + T/2) - v(t - T/2)) / T: what an
        # accelerometer behind an integrating (anti-alias) front end reads. A
        # point sample of the mesh force's jumps where pairs enter and leave
        # contact moves by a whole sample when the switch shifts past a sample
        # time, which no sensor does (README, "Accelerations are means").
        acc_x = np.diff(run.y[6]) * RATE_HZ
        acc_y = np.diff(run.y[7]) * RATE_HZ
        phi = np.array([rig.nominal(t)[0] for t in t_eval])
        psi = phi + 0.5 * (run.y[2][1:] + run.y[2][:-1])
    rms = math.sqrt(float(np.mean((acc_y - acc_y.mean()) ** 2)))
    rng = np.random.default_rng(1000 + seed)
    sigma = noise * rms
    acc_x = acc_x + rng.normal(0.0, sigma, n)
    acc_y = acc_y + rng.normal(0.0, sigma, n)
    revs = np.floor(psi / (2 * math.pi))
    tacho = np.zeros(n, dtype=int)
    tacho[1:][np.diff(revs) > 0] = 1
    if psi[0] % (2 * math.pi) < 1e-9:
        tacho[0] = 1
    os.makedirs(out_dir, exist_ok=True)
    with open(os.path.join(out_dir, name + ".csv"), "w") as f:
        f.write("time_s,acc_x,acc_y,tacho\n")
        for row in zip(t_eval, acc_x, acc_y, tacho):
            # Seven significant digits: far below the noise, half the file.
            f.write(f"{float(row[0])!r},{float(row[1]):.7g},{float(row[2]):.7g},{int(row[3])}\n")
    sidecar = {
        "rig": "rig_a",
        "sample_rate_hz": RATE_HZ,
        "pinion_speed_rpm": 1800,
        "pinion_torque_nm": torque,
        "channels": {
            "acc_x": {"probe": "pinion_bearing", "axis": "x", "quantity": "acceleration", "unit": "m/s^2"},
            "acc_y": {"probe": "pinion_bearing", "axis": "y", "quantity": "acceleration", "unit": "m/s^2"},
            "tacho": {"quantity": "tacho", "shaft": "pinion", "pulses_per_rev": 1},
        },
        "truth": {"generator": "tools/foreign_rig_a.py", "effects": effects, "noise_fraction": noise,
                  "drift_fraction": drift, "physical_roll": physical_roll, "damping_follows_k": damping_follows_k,
                  "point_samples": point_samples},
    }
    with open(os.path.join(out_dir, name + ".json"), "w") as f:
        json.dump(sidecar, f, indent=2)
    print(json.dumps({"case": name, "seconds": round(time.perf_counter() - t0, 1), "acc_y_rms": rms,
                      "rhs_evals": int(start.nfev + run.nfev), "pulses": int(tacho.sum())}))
    sys.stdout.flush()


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--pair", required=True, help="ROSS single-pair curve (tools/ross_tvms.py --csv-dir)")
    ap.add_argument("--out-dir", required=True)
    ap.add_argument("--case", action="append", choices=sorted(CASES))
    ap.add_argument("--duration", type=float, default=4.0)
    ap.add_argument("--settle", type=float, default=0.3)
    ap.add_argument("--physical-roll", action="store_true",
                    help="read ROSS's pair curve at each contact's own roll (see pinion_stiffness_table)")
    ap.add_argument("--noise", type=float, default=None, help="noise fraction instead of the case's")
    ap.add_argument("--damping-follows-k", action="store_true",
                    help="mesh damping 2 zeta sqrt(k(t) m_e) instead of the constant 2 zeta sqrt(k_mean m_e)")
    ap.add_argument("--point-samples", action="store_true",
                    help="accelerations sampled at the sample instants instead of means over the sample period")
    args = ap.parse_args()
    for name in args.case or CASES:
        run_case(name, args.pair, args.out_dir, args.duration, args.settle, args.physical_roll, args.noise,
                 args.damping_follows_k, args.point_samples)


if __name__ == "__main__":
    main()
