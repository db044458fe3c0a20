#!/usr/bin/env python3
"""The whole `simulate` process against the scipy user path, interleaved in one sitting.

    python3 benches/scipy_ratio.py [BINARY] [ROUNDS] [--set KEY=VALUE ...]   # BINARY: target/release/mecanum-mrac

Any `--set` is passed to `simulate` (e.g. `--set 'sim.integrator="dopri5"' --set sim.dt=0.01`).

Per round: two runs of the scipy user path, twenty of `BINARY simulate -s paper-slope --out /dev/null`
(40 s at 1 ms, CSV at 100 Hz with rho and info_min; no metrics, which nothing reads there) and twenty of the
same with `--metrics` into a temporary file (metrics accumulated at every step), each a new process timed from spawn to
exit. The scipy user path is what a user's script costs, also as a whole process: Python starts, imports
NumPy and SciPy, solves the paper's model written in NumPy (tests/data/generate_reference.py, which shares
no code with the crate) with `solve_ivp(method="RK45", rtol=1e-6)` on the same 100 Hz output grid, computes
each sample's forces and V, and writes the CSV to /dev/null. The solve with its rows alone is timed inside
that process and printed too. Prints the medians and their ratios. Needs
numpy and scipy (pip install numpy scipy) in the Python that runs this script.
"""

import atexit
import os
import shutil
import statistics
import subprocess
import sys
import tempfile
import time

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


def scipy_user_path():
    """The user's script: imports, the model, the solve, the 100 Hz rows (state, forces, V) as a CSV, as
    tests/data/generate_reference.py writes them. Prints the solve's own time, s."""
    import importlib.util

    spec = importlib.util.spec_from_file_location("reference", os.path.join(ROOT, "tests/data/generate_reference.py"))
    reference = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(reference)
    start = time.perf_counter()
    rows = reference.solve("paper-slope", method="RK45", rtol=1e-6, atol=1e-6, max_step=float("inf"))
    solve_s = time.perf_counter() - start
    with open(os.devnull, "w") as out:
        reference.write_csv(out, rows)
    print(solve_s)


def scipy_process():
    """Runs the user's script as a new Python process; returns (whole process, solve alone), s."""
    start = time.perf_counter()
    out = subprocess.run([sys.executable, os.path.abspath(__file__), "--user-path"], check=True,
                         capture_output=True, text=True).stdout
    return time.perf_counter() - start, float(out)


METRICS_DIR = None  # made by main(), removed at exit


SETS = []  # `--set KEY=VALUE` for simulate, from the command line


def simulate_process(binary, metrics=False):
    extra = ["--metrics", os.path.join(METRICS_DIR, "m.json")] if metrics else []
    subprocess.run([binary, "simulate", "-s", "paper-slope", *SETS, "--out", "/dev/null", *extra], check=True,
                   stdout=subprocess.DEVNULL)


def timed(f):
    start = time.perf_counter()
    f()
    return time.perf_counter() - start


def main():
    if sys.argv[1:] == ["--user-path"]:
        scipy_user_path()
        return
    global METRICS_DIR
    METRICS_DIR = tempfile.mkdtemp(prefix="scipy-ratio-")
    atexit.register(shutil.rmtree, METRICS_DIR, True)
    args = sys.argv[1:]
    while "--set" in args:
        k = args.index("--set")
        SETS.extend(args[k:k + 2])
        del args[k:k + 2]
    binary = args[0] if args else os.path.join(ROOT, "target/release/mecanum-mrac")
    rounds = int(args[1]) if len(args) > 1 else 5
    scipy_process()  # warm the page cache
    simulate_process(binary)
    scipy_s, solve_s, ours_s, metrics_s = [], [], [], []
    for k in range(rounds):
        for _ in range(2):
            whole, solve = scipy_process()
            scipy_s.append(whole)
            solve_s.append(solve)
        ours_s.extend(timed(lambda: simulate_process(binary)) for _ in range(20))
        metrics_s.extend(timed(lambda: simulate_process(binary, metrics=True)) for _ in range(20))
        print(f"round {k + 1}: scipy process {statistics.median(scipy_s[-2:]) * 1e3:.0f} ms "
              f"(solve {statistics.median(solve_s[-2:]) * 1e3:.0f} ms), "
              f"simulate process {statistics.median(ours_s[-20:]) * 1e3:.1f} ms, "
              f"with --metrics {statistics.median(metrics_s[-20:]) * 1e3:.1f} ms", flush=True)
    scipy_med, solve_med, ours_med, metrics_med = (statistics.median(v)
                                                   for v in (scipy_s, solve_s, ours_s, metrics_s))
    print(f"scipy user path, whole process: median {scipy_med * 1e3:.0f} ms of {len(scipy_s)} "
          f"(solve and rows alone {solve_med * 1e3:.0f} ms)")
    print(f"simulate, whole process:        median {ours_med * 1e3:.1f} ms of {len(ours_s)}")
    print(f"simulate --metrics, whole:      median {metrics_med * 1e3:.1f} ms of {len(metrics_s)}")
    print(f"ratio: {scipy_med / ours_med:.1f}x (solve and rows alone against the whole simulate process: "
          f"{solve_med / ours_med:.1f}x); with --metrics {scipy_med / metrics_med:.1f}x")


if __name__ == "__main__":
    main()
