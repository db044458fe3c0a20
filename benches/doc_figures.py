#!/usr/bin/env python3
"""Recomputes the simulation results README.md, docs/CONTROL.md and docs/MODEL.md quote, each with the run
length it comes from, by running the tool (python3's standard library only).

    python3 benches/doc_figures.py [path/to/mecanum-mrac]     # default: target/release/mecanum-mrac

Every figure printed here is a figure of a document; when a document changes one, this script shows the new
value. Nothing is asserted: the tests assert what can fail; this prints what the documents say.
"""

import csv
import json
import math
import os
import subprocess
import sys
import tempfile

BIN = sys.argv[1] if len(sys.argv) > 1 else "target/release/mecanum-mrac"
TMP = tempfile.mkdtemp(prefix="doc-figures-")


def run(scenario, sets=(), compare_sets=None, hz=100):
    """(rows, metrics, compare_rows) of `simulate`, rows as dicts of floats."""
    out = os.path.join(TMP, "run.csv")
    metrics = os.path.join(TMP, "m.json")
    cmd = [BIN, "simulate", "-s", scenario, "--out", out, "--metrics", metrics, "--sample-hz", str(hz)]
    for s in sets:
        cmd += ["--set", s]
    second = None
    if compare_sets is not None:
        second = os.path.join(TMP, "second.csv")
        cmd += ["--compare", "--compare-out", second]
        for s in compare_sets:
            cmd += ["--compare-set", s]
    done = subprocess.run(cmd, capture_output=True, text=True)
    if done.returncode not in (0, 3):
        sys.exit(f"{' '.join(cmd)}: {done.stderr}")

    def rows(path):
        with open(path) as f:
            return [{k: float(v) for k, v in r.items()} for r in csv.DictReader(f)]

    with open(metrics) as f:
        m = json.load(f)
    return rows(out), m, rows(second) if second else None


def peak(rows, key, from_s=0.0):
    return max(abs(r[key]) for r in rows if r["t"] >= from_s)


def phi_error(r):
    return r["phi"] - r["phi_d"]


def secs(value):
    """A settling time as the metrics give it: seconds to the millisecond, or never (null)."""
    return "never" if value is None else f"{value:.3f} s"


def saturated(m):
    return " / ".join(f"{w['saturated_s']:.2f}" for w in m["metrics"]["wheels"])


def per_wheel(m, key, digits=1):
    return " / ".join(f"{w[key]:.{digits}f}" for w in m["metrics"]["wheels"])


def within_from(rows, theta, share=0.05):
    """The first time after which every θ̂_j stays within `share` of θ_j (θ constant)."""
    last_out = None
    for r in rows:
        if any(abs(r[f"theta_hat{j + 1}"] - theta[j]) > share * abs(theta[j]) for j in range(7)):
            last_out = r["t"]
    return None if last_out is None else round(last_out + 0.01, 6)


def title(text):
    print(f"\n## {text}")


title("README: built-in scenarios")
rows, m, _ = run("paper-slope")
print(f"paper-slope (40 s): wheel 2 saturated {m['metrics']['wheels'][1]['saturated_s'] * 1000:.0f} ms")
rows, m, _ = run("heavy-payload")
print(f"heavy-payload (60 s): seconds saturated per wheel {saturated(m)}")
rows, m, _ = run("icy-slope")
print(f"icy-slope (60 s): x within 5 cm from {secs(m['metrics']['settle_time_s']['x_5cm'])}")
rows, m, _ = run("paper-typos")
print(f"paper-typos (40 s): final y error {m['metrics']['final_errors']['y_m']:.3f} m")
rows, m, second = run("payload-shift", compare_sets=[])
swing = max(abs(phi_error(r)) for r in rows if r["t"] >= 15.0)
print(
    f"payload-shift (40 s): max |φ − φ_d| after 15 s {swing:.4f} rad;"
    f" θ̂6 at 40 s {rows[-1]['theta_hat6']:.3f} (θ6 = {m['metrics']['theta_true'][5]:.4f});"
    f" adaptation off at 40 s {phi_error(second[-1]):.3f} rad;"
    f" I_z {m['metrics']['theta_true'][1]:.2f} kg·m² after"
)
rows, m, second = run("push-recovery", compare_sets=[])
print(
    f"push-recovery (40 s): adaptation off ends {math.hypot(second[-1]['x'] - second[-1]['x_d'], second[-1]['y'] - second[-1]['y_d']):.3f} m"
    f" off the path, MRAC {math.hypot(rows[-1]['x'] - rows[-1]['x_d'], rows[-1]['y'] - rows[-1]['y_d']) * 1000:.1f} mm"
)
rows, m, _ = run("identify-slope")
theta = m["metrics"]["theta_true"]
print(
    f"identify-slope (120 s): every θ̂ within 5 % from {within_from(rows, theta):.2f} s; seconds saturated {saturated(m)};"
    f" peak commands {per_wheel(m, 'peak_abs_command_n')} N; limits {per_wheel(m, 'limit_n')} N"
)
infos = sorted(r["info_min"] for r in rows if r["t"] >= 10.0)
print(
    f"identify-slope (120 s): λ_min median over t ≥ 10 s {infos[len(infos) // 2]:.2f},"
    f" minimum once the window is full {m['metrics']['information']['min']:.2f}"
)
rows, m, _ = run("identify-slope", ["controller.gamma=[2.5,10,10,10,0.25,0.5,0.5]", "sim.duration=240"])
print(f"identify-slope with Γ₁ = 2.5 (240 s): every θ̂ within 5 % from {within_from(rows, theta):.2f} s")
rows, m, _ = run("circle-slope")
names = ["m", "I_z", "m·x_g", "m·y_g", "m·sin α", "m·x_g·sin α", "m·y_g·sin α"]
final = m["metrics"]["theta_hat_final"]
true = m["metrics"]["theta_true"]
print(
    "circle-slope (120 s): θ̂/θ at the end: "
    + ", ".join(f"{n} {f:.3f}/{t:.3f}" for n, f, t in zip(names, final, true))
)

title("CONTROL.md: adaptation laws on paper-slope (40 s)")
LAWS = [
    ("plain", []),
    ("projection", ['controller.adaptation="projection"']),
    ("sigma (σ = 0.01)", ['controller.adaptation="sigma"']),
    ("emod (η = 1)", ['controller.adaptation="emod"']),
    ("plain + freeze", ["controller.freeze_when_saturated=true"]),
]
for name, sets in LAWS:
    rows, m, _ = run("paper-slope", sets)
    e = m["metrics"]["final_errors"]
    cmd = max(w["peak_abs_command_n"] for w in m["metrics"]["wheels"])
    app = max(w["peak_abs_applied_n"] for w in m["metrics"]["wheels"])
    extra = ""
    if name.startswith("sigma"):
        predicted = -0.01 * rows[-1]["theta_hat5"] / (0.4 * 9.81)
        extra = f"; predicted y bias −σ·θ̂₅/(λ·g) = {predicted * 1000:.2f} mm"
    print(
        f"{name}: x {e['x_m'] * 1000:.2f} mm, y {e['y_m'] * 1000:.2f} mm, peak commanded |u| {cmd:.1f} N,"
        f" peak applied {app:.1f} N{extra}"
    )

title("CONTROL.md: icy-slope with terrain.friction = 0.3, 40 s")
for name, sets in LAWS:
    rows, m, _ = run("icy-slope", ["terrain.friction=0.3", "sim.duration=40"] + sets)
    cmd = max(w["peak_abs_command_n"] for w in m["metrics"]["wheels"])
    f = m["metrics"]["feasibility"]
    print(
        f"{name}: peak |θ̂1| {peak(rows, 'theta_hat1'):.1f} kg, peak commanded |u| {cmd:.0f} N,"
        f" peak ρ {f['peak_rho']:.0f}, ρ > 1 for {f['infeasible_s']:.3f} of 40 s"
    )

title("CONTROL.md: seconds saturated per wheel, each scenario's own length (60 s)")
for scenario in ["icy-slope", "heavy-payload"]:
    _, base, _ = run(scenario)
    limits = [w["limit_n"] for w in base["metrics"]["wheels"]]
    weights = "[" + ", ".join(f"{x:.2f}" for x in limits) + "]"
    _, mm1, _ = run(scenario, ['controller.allocation="min-max"'])
    rows, mmw, _ = run(scenario, ['controller.allocation="min-max"', f"controller.allocation_weights={weights}"])
    print(
        f"{scenario}: pseudo-inverse {saturated(base)}; min-max w = 1 {saturated(mm1)};"
        f" min-max w = μ·N_i {weights} {saturated(mmw)};"
        f" x within 5 cm from {secs(mmw['metrics']['settle_time_s']['x_5cm'])} (pseudo-inverse:"
        f" {secs(base['metrics']['settle_time_s']['x_5cm'])})"
    )

title("CONTROL.md: information λ_min")
rows, m, _ = run("paper-flat")
print(f"paper-flat (40 s): information.min {m['metrics']['information']['min']}")
rows, m, _ = run("paper-slope", ["sim.duration=60"])
at = {round(r["t"], 6): r["info_min"] for r in rows}
print("paper-slope (60 s): λ_min at " + ", ".join(f"{t} s {at[t]:.3g}" for t in [10.0, 20.0, 25.0, 30.0, 40.0, 60.0]))

title("MODEL.md: the paper's two scenarios (40 s)")
for scenario in ["paper-flat", "paper-slope"]:
    rows, m, _ = run(scenario)
    mm = m["metrics"]
    s = mm["settle_time_s"]
    u0 = ", ".join(f"{rows[0]['u' + str(i)]:.2f}" for i in range(1, 5))
    print(
        f"{scenario}: x within 5 cm from {secs(s['x_5cm'])}, y from {secs(s['y_5cm'])}; max |φ − φ_d| "
        f"{mm['max_abs_phi_error_rad']:.4f} rad at {mm['max_abs_phi_error_time_s']:.2f} s; x error at 40 s "
        f"{mm['final_errors']['x_m'] * 100:.3f} cm; θ̂1 at 40 s {mm['theta_hat_final'][0]:.3f}; t = 0: u = "
        f"{u0} N, μ·N_2 = {rows[0]['n2']:.2f} N"
    )
    print(
        f"{scenario}: θ̂/θ at 40 s: "
        + ", ".join(f"{n} {f:.3f}/{t:.3f}" for n, f, t in zip(names, mm["theta_hat_final"], mm["theta_true"]))
    )
