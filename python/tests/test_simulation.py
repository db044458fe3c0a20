import numpy as np
import pytest

import mecanum_mrac as mm


def test_stepping_gives_the_runs_samples_exactly():
    run = mm.simulate("paper-slope", sample_hz=10, overrides={"sim.duration": 2})
    sim = mm.Simulation("paper-slope", overrides={"sim.duration": 2})
    for k in (0, 5, 20):
        sim.run_until(k / 10)
        snap = sim.snapshot()
        assert snap.t_s == run.t[k]
        assert np.array_equal(snap.pose, [run["x"][k], run["y"][k], run["phi"][k]])
        assert np.array_equal(snap.theta_hat, [run[f"theta_hat{i}"][k] for i in range(1, 8)])
        assert snap.rho == run["rho"][k] and snap.lyapunov == run["V"][k]
    assert sim.step_count == 2000


def test_checkpoint_and_restore_continue_bit_for_bit():
    sim = mm.Simulation("paper-slope")
    sim.run_until(1.0)
    mark = sim.checkpoint()
    assert mark.t_s == 1.0
    sim.run_until(2.0)
    first = sim.snapshot()
    sim.set_gains(k=[10, 10, 10])
    sim.restore(mark)
    assert sim.t_s == 1.0
    sim.run_until(2.0)
    again = sim.snapshot()
    assert np.array_equal(first.theta_hat, again.theta_hat) and np.array_equal(first.pose, again.pose)


def test_the_adaptive_integrator_from_python_continues_bit_for_bit_and_is_accurate():
    scenario = mm.Scenario.load("paper-slope", ['sim.integrator="dopri5"', "sim.dt=0.01"])
    sim = mm.Simulation(scenario)
    sim.run_until(1.27)
    mark = sim.checkpoint()
    sim.run_until(3.0)
    first = sim.snapshot()
    sim.restore(mark)
    sim.run_until(3.0)
    again = sim.snapshot()
    assert np.array_equal(first.pose, again.pose) and np.array_equal(first.theta_hat, again.theta_hat)
    # Against RK4 at 1 ms (1.2e-8 m from the independent solution): the two agree far inside a micrometre.
    adaptive = mm.simulate(scenario)
    fixed = mm.simulate("paper-slope", sample_hz=100)
    assert len(adaptive.t) == len(fixed.t) == 4001
    assert np.max(np.abs(adaptive.x - fixed.x)) < 1e-7 and np.max(np.abs(adaptive.y - fixed.y)) < 1e-7


def test_live_edits_follow_the_viewers_rules():
    sim = mm.Simulation("paper-slope")
    with pytest.raises(mm.ParamError, match="mass"):
        sim.set_plant(mass_kg=-1.0)
    with pytest.raises(ValueError, match="no field `mass`"):
        sim.set_plant(mass=20.0)
    with pytest.raises(mm.ParamError):
        sim.set_gains(k=[-1, 80, 80])
    with pytest.raises(ValueError, match="gamma: expected 7 values"):
        sim.set_gains(gamma=[1, 2])
    sim.set_plant(slope_rad=0.2, cog_m=(0.05, 0.0))
    assert sim.snapshot().theta[0] == 20.0  # θ₁ is the mass


def test_a_push_changes_the_velocity_at_once():
    sim = mm.Simulation("paper-flat")
    sim.run_until(1.0)
    before = sim.snapshot().velocity_b
    sim.impulse(p_x=4.0)
    after = sim.snapshot().velocity_b
    # 4 N·s into a 20 kg robot (the paper's): 0.2 m/s more along body x.
    assert after[0] - before[0] == pytest.approx(0.2, rel=1e-9)


def test_time_does_not_go_backwards():
    sim = mm.Simulation("paper-flat").run_until(1.0)
    with pytest.raises(mm.ParamError, match="t_s = 0.5"):
        sim.run_until(0.5)


def test_the_right_hand_side_integrated_by_scipy_follows_the_run():
    from scipy.integrate import solve_ivp

    run = mm.simulate("paper-flat", sample_hz=10, overrides={"sim.duration": 2})
    sim = mm.Simulation("paper-flat", overrides={"sim.duration": 2})
    assert sim.state.shape == (13,)
    solution = solve_ivp(sim.derivative, (0.0, 2.0), sim.state, method="RK45", rtol=1e-9, atol=1e-12,
                         t_eval=run.t)
    assert solution.success
    # RK4 at 1 ms and an adaptive RK45 agree closely on the same right-hand side.
    for i, name in enumerate(["x", "y", "phi", "v_bx", "v_by", "omega"] + [f"theta_hat{k}" for k in range(1, 8)]):
        assert np.allclose(solution.y[i], run[name], rtol=1e-6, atol=1e-7), name
    with pytest.raises(ValueError, match="x: expected 13 values"):
        sim.derivative(0.0, [0.0] * 3)
