"""Benchmarks of the Python package, side by side in one sitting (medians of repeated runs):

1. ``mm.simulate("paper-slope")`` against the library's ``run()`` alone (the binding's overhead);
2. two threads simulating against one (the GIL is released);
3. scipy's ``solve_ivp`` (RK45, rtol 1e-6) integrating the same closed-loop right-hand side, called from
   Python as a user's model would be, against ``mm.simulate``.

Build the package optimised (``pip install ./python``), then ``python python/benches/simulate.py``.
"""

import statistics
import threading
import time

import numpy as np

import mecanum_mrac as mm
from mecanum_mrac import _native

REPEATS = 21
scenario = mm.Scenario.load("paper-slope")


def median_s(f, repeats=REPEATS):
    times = []
    for _ in range(repeats):
        start = time.perf_counter()
        f()
        times.append(time.perf_counter() - start)
    return statistics.median(times)


mm.simulate(scenario)  # warm-up
# Interleaved, so that a slow spell of the machine hits both alike.
rust, python = [], []
for _ in range(REPEATS):
    rust.append(_native.time_rust_run(scenario))
    start = time.perf_counter()
    mm.simulate(scenario)
    python.append(time.perf_counter() - start)
rust_s, python_s = statistics.median(rust), statistics.median(python)
print(f"paper-slope, 40 s at dt = 1 ms, 100 samples/s ({REPEATS} runs each, medians):")
print(f"  Rust run() alone        {rust_s * 1e3:8.1f} ms")
print(f"  mm.simulate             {python_s * 1e3:8.1f} ms   overhead {100 * (python_s / rust_s - 1):+.1f} %")


def two_threads():
    threads = [threading.Thread(target=mm.simulate, args=(scenario,)) for _ in range(2)]
    for t in threads:
        t.start()
    for t in threads:
        t.join()


ones, twos = [], []
for _ in range(9):
    ones.append(median_s(lambda: (mm.simulate(scenario), mm.simulate(scenario)), repeats=1))
    twos.append(median_s(two_threads, repeats=1))
one, two = statistics.median(ones), statistics.median(twos)
print(f"  two runs, one thread    {one * 1e3:8.1f} ms")
print(f"  two runs, two threads   {two * 1e3:8.1f} ms   speed-up {one / two:.2f}x")

try:
    from scipy.integrate import solve_ivp
except ImportError:
    raise SystemExit("scipy is not installed: pip install scipy (or ./python[test])")

sim = mm.Simulation(scenario)
run = mm.simulate(scenario)
calls = [0]


def rhs(t, x):
    calls[0] += 1
    return sim.derivative(t, x)


start = time.perf_counter()
solution = solve_ivp(rhs, (0.0, scenario.duration_s), sim.state, method="RK45", rtol=1e-6, t_eval=run.t)
scipy_s = time.perf_counter() - start
error_m = float(np.max(np.hypot(solution.y[0] - run.x, solution.y[1] - run.y)))
print(f"  scipy solve_ivp RK45    {scipy_s * 1e3:8.1f} ms   ({calls[0]} right-hand-side calls; "
      f"{scipy_s / python_s:.1f}x mm.simulate; largest position difference {error_m * 1e6:.2f} µm)")
