#!/usr/bin/env python3
"""Work-precision: the error of each integrator setting against time, ours against scipy's, in one process.

    python3 benches/work_precision.py [--rounds 30] [--out target/work-precision]

Needs the package (`pip install ./python`), numpy, scipy and matplotlib in the Python that runs it.

For `paper-slope`, `identify-slope` (120 s), `push-recovery` and `paper-flat` (the scenarios the independent
NumPy model of tests/data/generate_reference.py covers), every setting below is run once per round, the rounds
interleaved, and timed with `time.perf_counter`:

- ours: `mm.simulate(scenario, sample_hz=100)` in this process (the notebook user's view: the run, the 100 Hz
  samples with every CSV column, the arrays handed to Python), with RK4 at dt = 1, 2, 5, 10 ms and with
  Dormand-Prince 5(4) (`sim.integrator = "dopri5"`, `sim.dt = 0.01`) at rtol 1e-3 ... 1e-11, atol = rtol/100;
- scipy: `solve_ivp(rhs, (0, T), x0, method=M, t_eval=<the same 100 Hz>, rtol=r, atol=r/100)` on the NumPy
  model (in two solves either side of `push-recovery`'s push), M = RK45 and DOP853, r = 1e-3 ... 1e-9.

The error of a setting is the largest |x - x_ref| or |y - y_ref| over the 100 Hz samples against
tests/data/<name>.tight.csv (DOP853 at rtol 1e-12, 17 digits). Prints each setting's median time and error,
then, at each error level E, the fastest setting of each side whose error is at most E and their ratio;
writes `work-precision.csv` and the diagram `work-precision.png` into --out.
"""

import argparse
import csv
import importlib.util
import os
import statistics
import time

import numpy as np

import mecanum_mrac as mm

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
SCENARIOS = ["paper-slope", "identify-slope", "push-recovery", "paper-flat"]


def load_reference_model():
    spec = importlib.util.spec_from_file_location(
        "reference", os.path.join(ROOT, "tests/data/generate_reference.py"))
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def tight(name):
    with open(os.path.join(ROOT, "tests/data", f"{name}.tight.csv")) as f:
        rows = list(csv.DictReader(f))
    return np.array([float(r["x"]) for r in rows]), np.array([float(r["y"]) for r in rows])


def ours_settings(name):
    out = []
    for dt in [0.001, 0.002, 0.005, 0.01]:
        out.append((f"ours RK4 dt={dt * 1000:g} ms", mm.Scenario.load(name, [f"sim.dt={dt}"])))
    for k in range(3, 12):
        rtol = 10.0 ** -k
        s = mm.Scenario.load(name, ['sim.integrator="dopri5"', "sim.dt=0.01", f"sim.rtol={rtol:g}",
                                    f"sim.atol={rtol / 100:g}"])
        out.append((f"ours DOPRI5 rtol={rtol:g}", s))
    return out


def scipy_settings():
    return [(f"scipy {m} rtol={10.0 ** -k:g}", m, 10.0 ** -k) for m in ["RK45", "DOP853"] for k in range(3, 10)]


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("--rounds", type=int, default=30)
    parser.add_argument("--out", default=os.path.join(ROOT, "target", "work-precision"))
    args = parser.parse_args()
    os.makedirs(args.out, exist_ok=True)
    reference = load_reference_model()
    results = []  # (scenario, side, label, median_s, error_m)
    for name in SCENARIOS:
        x_ref, y_ref = tight(name)
        ours = ours_settings(name)
        theirs = scipy_settings()
        times = {label: [] for label, *_ in ours + theirs}
        errors = {}
        for _ in range(args.rounds):
            for label, scenario in ours:
                start = time.perf_counter()
                run = mm.simulate(scenario, sample_hz=100)
                times[label].append(time.perf_counter() - start)
                errors[label] = float(max(np.max(np.abs(run.x - x_ref)), np.max(np.abs(run.y - y_ref))))
            for label, method, rtol in theirs:
                start = time.perf_counter()
                _, xs = reference.trajectory(name, method=method, rtol=rtol, atol=rtol / 100,
                                             max_step=np.inf)
                times[label].append(time.perf_counter() - start)
                errors[label] = float(max(np.max(np.abs(xs[:, 0] - x_ref)), np.max(np.abs(xs[:, 1] - y_ref))))
        for label, *_ in ours + theirs:
            side = "ours" if label.startswith("ours") else "scipy"
            results.append((name, side, label, statistics.median(times[label]), errors[label]))
    with open(os.path.join(args.out, "work-precision.csv"), "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(["scenario", "side", "setting", "median_s", "error_m"])
        for r in results:
            w.writerow([r[0], r[1], r[2], f"{r[3]:.6g}", f"{r[4]:.3e}"])
    for name in SCENARIOS:
        print(f"\n{name} ({args.rounds} interleaved rounds; median time; largest position error)")
        for r in results:
            if r[0] == name:
                print(f"  {r[2]:32s} {r[3] * 1000:9.2f} ms  {r[4]:.2e} m")
        print("  at error level E: the fastest of each side with error <= E")
        for k in range(3, 12):
            level = 10.0 ** -k
            best = {}
            for side in ["ours", "scipy"]:
                fit = [r for r in results if r[0] == name and r[1] == side and r[4] <= level]
                best[side] = min(fit, key=lambda r: r[3]) if fit else None
            o, s = best["ours"], best["scipy"]
            ratio = f"{s[3] / o[3]:7.1f}x" if o and s else "      -"
            print(f"  E = 1e-{k:<2d} ours {o[2] if o else '-':30s} scipy {s[2] if s else '-':26s} {ratio}")
    plot(results, os.path.join(args.out, "work-precision.png"))


def plot(results, path):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, axes = plt.subplots(2, 2, figsize=(13, 10), constrained_layout=True)
    axes = axes.flatten()
    styles = {"ours RK4": ("tab:blue", "s"), "ours DOPRI5": ("tab:green", "o"),
              "scipy RK45": ("tab:red", "^"), "scipy DOP853": ("tab:purple", "v")}
    for ax, name in zip(axes, SCENARIOS):
        for family, (colour, marker) in styles.items():
            rows = [r for r in results if r[0] == name and r[2].startswith(family + " ")]
            if not rows:
                continue
            ax.loglog([r[4] for r in rows], [r[3] * 1000 for r in rows], marker=marker, color=colour,
                      label=family)
            for r in rows:
                ax.annotate(r[2].split(" ", 2)[2], (r[4], r[3] * 1000), fontsize=7, color=colour,
                            xytext=(3, 3), textcoords="offset points")
        ax.set_title(f"{name}, {'120' if name == 'identify-slope' else '40'} s, samples at 100 Hz")
        ax.set_xlabel("largest position error against the DOP853 rtol 1e-12 reference (m)")
        ax.set_ylabel("time in one Python process, median (ms)")
        ax.grid(True, which="both", alpha=0.3)
        ax.legend()
    fig.savefig(path, dpi=110)
    print(f"\nwrote {path}")


if __name__ == "__main__":
    main()
