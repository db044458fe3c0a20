#!/usr/bin/env python3
"""Independent solutions of the paper's two scenarios, for tests/paper_scenarios.rs: the model of
docs/MODEL.md written out again here (NumPy, no code shared with the crate) and solved with SciPy's
Dormand-Prince 8(5,3) at relative tolerance 1e-10, absolute 1e-12, steps of at most 1 ms, from rest at the
origin with theta-hat(0) = 0 and the paper's gains; sampled at 100 Hz over 0-40 s. Also `push-recovery` and
`identify-slope` (the same model with a push, a multi-sine reference and their own gains and start).

    python3 tests/data/generate_reference.py paper-slope > paper-slope.csv       # regenerate one
    python3 tests/data/generate_reference.py --check                            # compare with tests/data/
    python3 tests/data/generate_reference.py --tight push-recovery > push-recovery.tight.csv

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

PARABOLA = dict(x=([2.0, 0.0, 0.01], []), y=([2.0, 0.0, 0.01], []), phi=([], []))
SCENARIOS = {
    "paper-flat": dict(mass=20.0, inertia=3.46, cog=(0.0, 0.0), slope=0.0, mu=1.0),
    "paper-slope": dict(mass=20.0, inertia=3.46, cog=(0.1, 0.1), slope=math.pi / 18, mu=1.0),
    # assets/scenarios/push-recovery.toml: paper-slope, a push of 20 N*s along the body x axis at 20 s.
    "push-recovery": dict(mass=20.0, inertia=3.46, cog=(0.1, 0.1), slope=math.pi / 18, mu=1.0,
                          impulse=(20.0, (20.0, 0.0, 0.0))),
    # assets/scenarios/identify-slope.toml: a multi-sine path from on the reference, Gamma_1 = 10, 120 s.
    "identify-slope": dict(
        mass=20.0, inertia=3.46, cog=(0.1, 0.1), slope=math.pi / 18, mu=1.0, duration=120.0,
        gamma=(10.0, 10.0, 10.0, 10.0, 0.25, 0.5, 0.5),
        pose=(0.02659681859952056, 0.1438276615812609, 0.29451484468276373),
        velocity=(0.7444029797545018, 0.45821436910763946, 0.9193010334023128),
        reference=dict(x=([], [(0.30, 1.1, 0.0), (0.09, 2.9, 0.3)]),
                       y=([], [(0.30, 1.7, 0.5), (0.09, 2.3, 0.0)]),
                       phi=([], [(0.80, 0.7, 0.0), (0.35, 1.9, 1.0)]))),
}


def plant(p):
    m, (xg, yg), a = p["mass"], p["cog"], p["slope"]
    H = np.array([[m, 0.0, -m * yg], [0.0, m, m * xg], [-m * yg, m * xg, p["inertia"]]])
    weight = m * G * math.cos(a)
    normal = np.array([weight / 4 * (1 + sx * xg / LX + sy * yg / LY) for sx, sy in SIGNS])
    theta = np.array([m, p["inertia"], m * xg, m * yg, m * math.sin(a), m * xg * math.sin(a),
                      m * yg * math.sin(a)])
    return H, np.linalg.inv(H), p["mu"] * normal, theta


def axis(t, poly, sines):
    """One axis of the reference, sum poly[k] t^k + sum A sin(w t + p): value, rate, acceleration."""
    v = sum(c * t ** k for k, c in enumerate(poly))
    d = sum(k * c * t ** (k - 1) for k, c in enumerate(poly) if k >= 1)
    dd = sum(k * (k - 1) * c * t ** (k - 2) for k, c in enumerate(poly) if k >= 2)
    for a, w, ph in sines:
        v += a * math.sin(w * t + ph)
        d += a * w * math.cos(w * t + ph)
        dd -= a * w * w * math.sin(w * t + ph)
    return v, d, dd


def desired(t, p=None):
    """The reference's pose, rate and acceleration (the paper's x_d = y_d = 2 + 0.01 t^2, phi_d = 0 unless the
    scenario gives another)."""
    ref = (p or {}).get("reference", PARABOLA)
    x, y, phi = (axis(t, *ref[k]) for k in ("x", "y", "phi"))
    return np.array([x[0], y[0], phi[0]]), np.array([x[1], y[1], phi[1]]), np.array([x[2], y[2], phi[2]])


def gamma(p):
    return np.array(p.get("gamma", GAMMA))


def control(t, x, p):
    """The MRAC law: commanded wheel forces u, the sliding variable s, Y and the estimates' rate."""
    m, (xg, yg), a = p["mass"], p["cog"], p["slope"]
    q, vb, th = x[0:3], x[3:6], x[6:13]
    qd, qd_dot, qd_ddot = desired(t, p)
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
    th_dot = -gamma(p) * (Y.T @ s)
    return np.concatenate([R @ vb, vb_dot, th_dot])


def initial(p):
    """x(0): the scenario's pose and body velocity, theta-hat(0) = 0."""
    return np.concatenate([p.get("pose", (0.0, 0.0, 0.0)), p.get("velocity", (0.0, 0.0, 0.0)), np.zeros(7)])


def trajectory(name, method="DOP853", rtol=1e-10, atol=1e-12, max_step=1e-3):
    """(t, x) at 100 Hz: the whole run, in two solves around a push (which adds H^-1 J to v_b at its time)."""
    p = SCENARIOS[name]
    _, H_inv, limits, _ = plant(p)
    samples = int(round(p.get("duration", 40.0) * 100)) + 1
    t_eval = np.arange(samples) / 100.0
    pieces = [(0.0, t_eval[-1])]
    if "impulse" in p:
        at = p["impulse"][0]
        pieces = [(0.0, at), (at, t_eval[-1])]
    x0, ts, xs = initial(p), [], []
    for k, (a, b) in enumerate(pieces):
        if k > 0:
            x0 = x0.copy()
            x0[3:6] += H_inv @ np.array(p["impulse"][1])
        inside = t_eval[(t_eval >= a - 1e-9) & (t_eval <= b + 1e-9)]
        if k + 1 < len(pieces):
            inside = inside[:-1]  # the sample at the push is the one after it, as the simulation samples it
        sol = solve_ivp(rhs, (a, b), x0, method=method, t_eval=inside, rtol=rtol, atol=atol,
                        max_step=max_step, args=(p, H_inv, limits), dense_output=k + 1 < len(pieces))
        ts.extend(sol.t)
        xs.extend(sol.y.T)
        if k + 1 < len(pieces):
            x0 = sol.sol(b)
    return np.array(ts), np.array(xs)


def solve(name, method="DOP853", rtol=1e-10, atol=1e-12, max_step=1e-3):
    """The 100 Hz rows of scenario `name`; the reference's integrator unless told otherwise (benches/scipy_ratio.py
    times a user's RK45 at rtol 1e-6 with this)."""
    p = SCENARIOS[name]
    H, H_inv, limits, theta = plant(p)
    ts, xs = trajectory(name, method, rtol, atol, max_step)
    rows = []
    for t, x in zip(ts, xs):
        u, s, _, _ = control(t, x, p)
        us = np.clip(u, -limits, limits)
        qd, _, _ = desired(t, p)
        err = x[6:13] - theta
        V = 0.5 * s @ H @ s + 0.5 * err @ (err / gamma(p))
        rows.append([t, *x[0:3], *qd, *x[3:6], *u, *us, *x[6:13], V])
    return rows


HEADER = ("t,x,y,phi,x_d,y_d,phi_d,v_bx,v_by,omega,u1,u2,u3,u4,us1,us2,us3,us4,"
          "theta_hat1,theta_hat2,theta_hat3,theta_hat4,theta_hat5,theta_hat6,theta_hat7,V").split(",")


TIGHT_HEADER = ["t", "x", "y", "phi"] + [f"theta_hat{i}" for i in range(1, 8)]


def tight(name):
    """The tight solution (DOP853, rtol 1e-12, atol 1e-14, steps of at most 1 ms), its 17-digit CSV on standard
    output, and on standard error the largest position difference from a second one at rtol 1e-11 with steps of
    at most 0.5 ms (where 1 ms steps alone bound the error, both tolerances would take the same steps)."""
    ts, xs = trajectory(name, rtol=1e-12, atol=1e-14)
    _, xs2 = trajectory(name, rtol=1e-11, atol=1e-13, max_step=5e-4)
    out = csv.writer(sys.stdout, lineterminator="\n")
    out.writerow(TIGHT_HEADER)
    for t, x in zip(ts, xs):
        out.writerow([repr(float(t))] + [repr(float(v)) for v in (*x[0:3], *x[6:13])])
    diff = float(np.max(np.abs(xs[:, 0:2] - xs2[:, 0:2])))
    print(f"{name}: rtol 1e-12 against 1e-11 at 0.5 ms, largest position difference {diff:.2e} m", file=sys.stderr)


def main():
    if len(sys.argv) == 3 and sys.argv[1] == "--tight" and sys.argv[2] in SCENARIOS:
        tight(sys.argv[2])
        return
    if sys.argv[1:] == ["--check"]:
        here = os.path.dirname(os.path.abspath(__file__))
        for name in ["paper-flat", "paper-slope"]:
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
        sys.exit(f"usage: {sys.argv[0]} {'|'.join(SCENARIOS)}  (or --check, or --tight NAME)")
    write_csv(sys.stdout, solve(sys.argv[1]))


def write_csv(stream, rows):
    out = csv.writer(stream, lineterminator="\n")
    out.writerow(HEADER)
    for row in rows:
        out.writerow([f"{v:.10g}" for v in row])


if __name__ == "__main__":
    main()
