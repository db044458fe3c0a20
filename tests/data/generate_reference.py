#!/usr/bin/env python3
"""Independent solutions of the paper's two scenarios, for tests/paper_scenarios.rs: the model of
docs/MODEL.md written out again here (NumPy, no code shared with the crate) and solved with SciPy's
Dormand-Prince 8(5,3) at relative tolerance 1e-10, absolute 1e-12, steps of at most 1 ms, from rest at the
origin with theta-hat(0) = 0 and the paper's gains; sampled at 100 Hz over 0-40 s.

    python3 tests/data/generate_reference.py paper-slope > paper-slope.csv       # regenerate one
    python3 tests/data/generate_reference.py --check                            # compare with tests/data/

`--check` solves both and prints the largest difference from the committed files per column group (the
committed files were solved outside this repository with the same method; see tests/data/README.md).
Needs numpy and scipy (pip install numpy scipy); about a minute per scenario.
"""

import csv
import math
import os
import sys

import numpy as np
from scipy.integrate import solve_ivp

G = 9.81
LX, LY = 0.4, 0.6
ARM = (LX + LY) / math.sqrt(2.0)  # moment arm L = (l_x + l_y)/sqrt(2)
R2 = 1.0 / math.sqrt(2.0)
B = np.array([[-R2, R2, -R2, R2], [R2, R2, R2, R2], [ARM, -ARM, -ARM, ARM]])
B_PINV = B.T @ np.linalg.inv(B @ B.T)
LAMBDA = np.array([0.4, 0.4, 0.4])
K = np.array([80.0, 80.0, 80.0])
GAMMA = np.array([2.5, 10.0, 10.0, 10.0, 0.25, 0.5, 0.5])
SIGNS = [(1, 1), (-1, 1), (-1, -1), (1, -1)]  # wheels 1 front-right .. 4 rear-right

SCENARIOS = {
    "paper-flat": dict(mass=20.0, inertia=3.46, cog=(0.0, 0.0), slope=0.0, mu=1.0),
    "paper-slope": dict(mass=20.0, inertia=3.46, cog=(0.1, 0.1), slope=math.pi / 18, mu=1.0),
}


def plant(p):
    m, (xg, yg), a = p["mass"], p["cog"], p["slope"]
    H = np.array([[m, 0.0, -m * yg], [0.0, m, m * xg], [-m * yg, m * xg, p["inertia"]]])
    weight = m * G * math.cos(a)
    normal = np.array([weight / 4 * (1 + sx * xg / LX + sy * yg / LY) for sx, sy in SIGNS])
    theta = np.array([m, p["inertia"], m * xg, m * yg, m * math.sin(a), m * xg * math.sin(a),
                      m * yg * math.sin(a)])
    return H, np.linalg.inv(H), p["mu"] * normal, theta


def desired(t):
    """x_d = y_d = 2 + 0.01 t^2, phi_d = 0: pose, rate, acceleration."""
    q = np.array([2 + 0.01 * t * t, 2 + 0.01 * t * t, 0.0])
    return q, np.array([0.02 * t, 0.02 * t, 0.0]), np.array([0.02, 0.02, 0.0])


def control(t, x, p):
    """The MRAC law: commanded wheel forces u, the sliding variable s, Y and the estimates' rate."""
    m, (xg, yg), a = p["mass"], p["cog"], p["slope"]
    q, vb, th = x[0:3], x[3:6], x[6:13]
    qd, qd_dot, qd_ddot = desired(t)
    c, s_ = math.cos(q[2]), math.sin(q[2])
    R = np.array([[c, -s_, 0], [s_, c, 0], [0, 0, 1.0]])
    dRT = np.array([[-s_, c, 0], [-c, -s_, 0], [0, 0, 0.0]])  # d(R^T)/d(phi)
    w = vb[2]
    q_dot = R @ vb
    e = q - qd
    qr_dot = qd_dot - LAMBDA * e
    qr_ddot = qd_ddot - LAMBDA * (q_dot - qd_dot)
    vr = R.T @ qr_dot
    vr_dot = dRT @ qr_dot * w + R.T @ qr_ddot
    s = vb - vr
    a_ = vr_dot[0] - w * vr[1]
    b_ = vr_dot[1] + w * vr[0]
    Y = np.array([
        [a_, 0.0, -w * vr[2], -vr_dot[2], G * s_, 0.0, 0.0],
        [b_, 0.0, vr_dot[2], -w * vr[2], G * c, 0.0, 0.0],
        [0.0, vr_dot[2], b_, -a_, 0.0, G * c, -G * s_],
    ])
    u = B_PINV @ (Y @ th - K * s)
    return u, s, Y, R


def rhs(t, x, p, H_inv, limits):
    m, (xg, yg), a = p["mass"], p["cog"], p["slope"]
    vb = x[3:6]
    u, s, Y, R = control(t, x, p)
    us = np.clip(u, -limits, limits)
    w = vb[2]
    C = m * w * np.array([[0, -1, -xg], [1, 0, -yg], [xg, yg, 0.0]])
    phi = x[2]
    Gb = m * G * math.sin(a) * np.array([math.sin(phi), math.cos(phi), xg * math.cos(phi) - yg * math.sin(phi)])
    vb_dot = H_inv @ (B @ us - C @ vb - Gb)
    th_dot = -GAMMA * (Y.T @ s)
    return np.concatenate([R @ vb, vb_dot, th_dot])


def solve(name, method="DOP853", rtol=1e-10, atol=1e-12, max_step=1e-3):
    """The 100 Hz rows of scenario `name`; the reference's integrator unless told otherwise (benches/scipy_ratio.py
    times a user's RK45 at rtol 1e-6 with this)."""
    p = SCENARIOS[name]
    H, H_inv, limits, theta = plant(p)
    t_eval = np.arange(4001) / 100.0
    sol = solve_ivp(rhs, (0.0, 40.0), np.zeros(13), method=method, t_eval=t_eval, rtol=rtol,
                    atol=atol, max_step=max_step, args=(p, H_inv, limits))
    rows = []
    for k, t in enumerate(sol.t):
        x = sol.y[:, k]
        u, s, _, _ = control(t, x, p)
        us = np.clip(u, -limits, limits)
        qd, _, _ = desired(t)
        err = x[6:13] - theta
        V = 0.5 * s @ H @ s + 0.5 * err @ (err / GAMMA)
        rows.append([t, *x[0:3], *qd, *x[3:6], *u, *us, *x[6:13], V])
    return rows


HEADER = ("t,x,y,phi,x_d,y_d,phi_d,v_bx,v_by,omega,u1,u2,u3,u4,us1,us2,us3,us4,"
          "theta_hat1,theta_hat2,theta_hat3,theta_hat4,theta_hat5,theta_hat6,theta_hat7,V").split(",")


def main():
    if sys.argv[1:] == ["--check"]:
        here = os.path.dirname(os.path.abspath(__file__))
        for name in SCENARIOS:
            with open(os.path.join(here, f"{name}.csv")) as f:
                committed = [[float(v) for v in r] for r in list(csv.reader(f))[1:]]
            solved = solve(name)
            groups = {"x, y, phi": range(1, 4), "v_b": range(7, 10), "us": range(14, 18),
                      "theta_hat": range(18, 25)}
            worst = {g: max(abs(a[i] - b[i]) for a, b in zip(committed, solved) for i in idx)
                     for g, idx in groups.items()}
            print(name, ", ".join(f"{g} within {v:.1e}" for g, v in worst.items()))
        return
    if len(sys.argv) != 2 or sys.argv[1] not in SCENARIOS:
        sys.exit(f"usage: {sys.argv[0]} paper-flat|paper-slope  (or --check)")
    write_csv(sys.stdout, solve(sys.argv[1]))


def write_csv(stream, rows):
    out = csv.writer(stream, lineterminator="\n")
    out.writerow(HEADER)
    for row in rows:
        out.writerow([f"{v:.10g}" for v in row])


if __name__ == "__main__":
    main()
