"""The paper's Fig. 5 (the slope with a shifted CoG) from Python: tracking, wheel forces and the estimates θ̂.

    python fig5.py [OUT.png]      # without OUT, opens a window
"""

import sys

import matplotlib

if len(sys.argv) > 1:
    matplotlib.use("Agg")
import matplotlib.pyplot as plt

import mecanum_mrac as mm

run = mm.simulate("paper-slope")

fig, ax = plt.subplots(2, 2, figsize=(11, 7), sharex=True)
ax[0, 0].plot(run.t, run.x, label="x")
ax[0, 0].plot(run.t, run.x_d, "--", label="x_d")
ax[0, 0].plot(run.t, run.y, label="y")
ax[0, 0].plot(run.t, run.y_d, "--", label="y_d")
ax[0, 0].set(title="position", ylabel="position (m)")
ax[0, 1].plot(run.t, run.phi, label="φ")
ax[0, 1].set(title="heading", ylabel="φ (rad)")
for i in range(1, 5):
    ax[1, 0].plot(run.t, run[f"us{i}"], label=f"u_s{i}")
ax[1, 0].set(title="applied wheel forces", ylabel="force (N)", xlabel="t (s)")
for i in range(1, 8):
    ax[1, 1].plot(run.t, run[f"theta_hat{i}"], label=f"θ̂{i}")
ax[1, 1].set(title="estimates θ̂", ylabel="θ̂ (kg, kg·m², kg·m)", xlabel="t (s)")
for a in ax.flat:
    a.grid(alpha=0.3)
    a.legend(fontsize=8, ncol=2)
fig.suptitle(f"{mm.Scenario.load('paper-slope').name}: y settles to 5 cm at "
             f"{run.metrics['metrics']['settle_time_s']['y_5cm']:.2f} s")
fig.tight_layout()
if len(sys.argv) > 1:
    fig.savefig(sys.argv[1], dpi=100)
    print(f"wrote {sys.argv[1]}")
else:
    plt.show()
