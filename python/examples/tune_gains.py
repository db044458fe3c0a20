"""Tunes K (all three axes alike) and λ for the shortest y settling time on the slope, with a plain grid of
`mm.simulate` calls, then checks the best point against `mm.sweep` on the same grid.

    python tune_gains.py [DURATION_S]
"""

import math
import sys

import numpy as np

import mecanum_mrac as mm

duration_s = float(sys.argv[1]) if len(sys.argv) > 1 else 40.0
base = mm.Scenario.load("paper-slope").set("sim.duration", duration_s)
ks = np.linspace(40.0, 160.0, 4)
lams = np.linspace(0.2, 0.8, 4)


def settle_y(run):
    """The 5 cm settling time of y, s; infinity when it never settles (or the run diverged)."""
    t = run.metrics["metrics"]["settle_time_s"]["y_5cm"]
    return math.inf if t is None or not run.completed else t


results = {}
for k in ks:
    for lam in lams:
        scenario = base.copy().set({"controller.k": [k] * 3, "controller.lambda": [lam] * 3})
        results[(k, lam)] = settle_y(mm.simulate(scenario, sample_hz=10))
best = min(results, key=results.get)
print(f"best K = {best[0]:g}, λ = {best[1]:g}: y within 5 cm after {results[best]:.3f} s")

table = mm.sweep(base, {"controller.k[*]": f"lin:{ks[0]}:{ks[-1]}:{len(ks)}",
                        "controller.lambda[*]": f"lin:{lams[0]}:{lams[-1]}:{len(lams)}"})
swept = {(k, lam): (math.inf if math.isnan(t) else t) for k, lam, t in
         zip(table["controller.k[*]"], table["controller.lambda[*]"], table["settle_time_s.y_5cm"])}
assert len(swept) == len(results), (len(swept), len(results))
for (k, lam), t in results.items():
    match = [v for (sk, sl), v in swept.items() if math.isclose(sk, k) and math.isclose(sl, lam)]
    assert match == [t], f"K = {k}, λ = {lam}: simulate says {t}, sweep says {match}"
print(f"mm.sweep agrees at all {len(results)} points")
