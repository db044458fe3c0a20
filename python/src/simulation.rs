//! `Simulation`: one robot stepped from Python, with the viewer's live edits (plant, gains, a push) and exact
//! checkpoints, by the library's `Simulation` and its rules.

use crate::detach::detached;
use crate::errors;
use crate::scenario::PyScenario;
use mecanum_core::sim::{Checkpoint, ControllerConfig, Divergence, Event, PlantParams, Simulation};
use mecanum_io::interrupt;
use nalgebra::{SVector, Vector3};
use numpy::PyArray1;
use pyo3::exceptions::{PyRuntimeError, PyValueError};
use pyo3::prelude::*;
use pyo3::types::PyDict;

/// Steps between two looks for Ctrl-C.
const CHECK_EVERY: u64 = 1000;

/// An exact state to go back to, with the plant and controller it had.
#[pyclass(name = "Checkpoint", module = "mecanum_mrac._native", frozen)]
pub struct PyCheckpoint {
    checkpoint: Checkpoint,
    t_s: f64,
    plant: PlantParams,
    controller: ControllerConfig,
}

#[pymethods]
impl PyCheckpoint {
    /// Simulated time of the checkpoint, s.
    #[getter]
    fn t_s(&self) -> f64 {
        self.t_s
    }
}

/// A simulation of one robot.
#[pyclass(name = "Simulation", module = "mecanum_mrac._native")]
pub struct PySimulation {
    sim: Simulation,
}

fn diverged(d: &Divergence) -> PyErr {
    PyRuntimeError::new_err(format!("the simulation diverged: {d}"))
}

/// `n` steps, or fewer when the state diverges or Ctrl-C comes.
fn steps(sim: &mut Simulation, n: u64) -> Result<(), Option<Divergence>> {
    for k in 0..n {
        if k % CHECK_EVERY == 0 && interrupt::check().is_err() {
            return Err(None);
        }
        sim.step().map_err(Some)?;
    }
    Ok(())
}

fn vector3(name: &str, values: &[f64]) -> PyResult<Vector3<f64>> {
    <[f64; 3]>::try_from(values)
        .map(Vector3::from)
        .map_err(|_| {
            PyValueError::new_err(format!("{name}: expected 3 values, got {}", values.len()))
        })
}

#[pymethods]
impl PySimulation {
    /// A simulation of `scenario` at t = 0.
    #[new]
    fn new(scenario: &PyScenario) -> PyResult<Self> {
        let sim =
            Simulation::new(scenario.scenario.config.clone()).map_err(|e| errors::param(&e))?;
        Ok(Self { sim })
    }

    /// Takes `n` integration steps with the GIL released. Raises `RuntimeError` if the state diverges (the
    /// simulation stays at the last finite step) and `KeyboardInterrupt` on Ctrl-C (at a step boundary).
    #[pyo3(signature = (n = 1))]
    fn step(&mut self, py: Python<'_>, n: u64) -> PyResult<()> {
        let sim = &mut self.sim;
        match detached(py, move || steps(sim, n))? {
            Ok(()) => Ok(()),
            Err(Some(d)) => Err(diverged(&d)),
            Err(None) => Err(errors::interrupted()),
        }
    }

    /// Steps to the step nearest `t_s` (s); raises `ValueError` for a time before now.
    fn run_until(&mut self, py: Python<'_>, t_s: f64) -> PyResult<()> {
        let now = self.sim.time_s();
        if !(t_s.is_finite() && t_s >= now - 0.5 * self.sim.dt_s()) {
            return Err(errors::ParamError::new_err(format!(
                "t_s = {t_s}: must be a finite time at or after the simulation's t = {now} s"
            )));
        }
        let target = (t_s / self.sim.dt_s()).round() as u64;
        let n = target.saturating_sub(self.sim.step_count());
        self.step(py, n)
    }

    /// The current instant as a dict of the `Snapshot` fields (arrays for vectors).
    fn snapshot<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let s = self.sim.snapshot();
        let out = PyDict::new(py);
        let array = |v: &[f64]| PyArray1::from_slice(py, v);
        out.set_item("t_s", s.t_s)?;
        out.set_item("pose", array(s.pose.as_slice()))?;
        out.set_item("velocity_b", array(s.velocity_b.as_slice()))?;
        out.set_item("desired_pose", array(s.desired.pose.as_slice()))?;
        out.set_item("pose_error", array(s.pose_error.as_slice()))?;
        out.set_item("s", array(s.s.as_slice()))?;
        out.set_item("command_n", array(s.command_n.as_slice()))?;
        out.set_item("applied_n", array(s.applied_n.as_slice()))?;
        out.set_item("limits_n", array(s.limits_n.as_slice()))?;
        out.set_item("normal_n", array(s.normal_n.as_slice()))?;
        out.set_item("wheel_speed_m_s", array(s.wheel_speed_m_s.as_slice()))?;
        out.set_item("theta_hat", array(s.theta_hat.as_slice()))?;
        out.set_item("theta", array(s.theta.as_slice()))?;
        out.set_item("lyapunov", s.lyapunov)?;
        out.set_item("rho", s.rho)?;
        out.set_item("info_min", s.info_min)?;
        out.set_item(
            "last_event",
            s.last_event.map(|i| self.sim.events()[i].name(i)),
        )?;
        Ok(out)
    }

    /// Changes the plant (the world, which the controller is not told) as the viewer's sliders do: any of
    /// `mass_kg`, `inertia_kg_m2`, `cog_m` (x, y), `slope_rad`, `friction`, `gravity_m_s2`. Raises
    /// `ParamError` naming the field, its value and range; nothing changes then.
    #[pyo3(signature = (**changes))]
    fn set_plant(&mut self, changes: Option<&Bound<'_, PyDict>>) -> PyResult<()> {
        let mut plant = self.sim.model().params().clone();
        for (key, value) in changes.into_iter().flat_map(|d| d.iter()) {
            let key: String = key.extract()?;
            match key.as_str() {
                "mass_kg" => plant.mass_kg = value.extract()?,
                "inertia_kg_m2" => plant.inertia_kg_m2 = value.extract()?,
                "cog_m" => plant.cog_m = value.extract()?,
                "slope_rad" => plant.slope_rad = value.extract()?,
                "friction" => plant.friction = value.extract()?,
                "gravity_m_s2" => plant.gravity_m_s2 = value.extract()?,
                other => {
                    return Err(PyValueError::new_err(format!(
                        "set_plant: no field `{other}` (valid: mass_kg, inertia_kg_m2, cog_m, slope_rad, friction, \
                         gravity_m_s2)"
                    )));
                }
            }
        }
        self.sim.set_plant(plant).map_err(|e| errors::param(&e))
    }

    /// Changes the controller's gains as the viewer's sliders do: `lam` (λ_x, λ_y, λ_φ), `k` (K_x, K_y, K_φ),
    /// `gamma` (Γ_1 … Γ_7). Raises `ParamError` naming the gain, its value and range; nothing changes then.
    #[pyo3(signature = (lam = None, k = None, gamma = None))]
    fn set_gains(
        &mut self,
        lam: Option<Vec<f64>>,
        k: Option<Vec<f64>>,
        gamma: Option<Vec<f64>>,
    ) -> PyResult<()> {
        let mut gains = self.sim.controller().gains.clone();
        if let Some(v) = lam {
            gains.lambda = vector3("lam", &v)?;
        }
        if let Some(v) = k {
            gains.k = vector3("k", &v)?;
        }
        if let Some(v) = gamma {
            let g = <[f64; 7]>::try_from(v.as_slice()).map_err(|_| {
                PyValueError::new_err(format!("gamma: expected 7 values, got {}", v.len()))
            })?;
            gains.gamma = SVector::<f64, 7>::from(g);
        }
        self.sim.set_gains(gains).map_err(|e| errors::param(&e))
    }

    /// A push now: `p_x`, `p_y` N·s along the body's x and y, `l_z` N·m·s about the vertical.
    #[pyo3(signature = (p_x = 0.0, p_y = 0.0, l_z = 0.0))]
    fn impulse(&mut self, p_x: f64, p_y: f64, l_z: f64) -> PyResult<()> {
        let event = Event {
            step: self.sim.step_count(),
            label: "push".to_string(),
            impulse_body: Some(Vector3::new(p_x, p_y, l_z)),
            ..Event::default()
        };
        self.sim.apply_event(&event).map_err(|e| errors::param(&e))
    }

    /// The exact state now, with the plant and controller (restoring it continues bit for bit).
    fn checkpoint(&self) -> PyCheckpoint {
        PyCheckpoint {
            checkpoint: self.sim.checkpoint(),
            t_s: self.sim.time_s(),
            plant: self.sim.model().params().clone(),
            controller: self.sim.controller().clone(),
        }
    }

    /// Goes back (or forward) to `checkpoint`, taken from this simulation.
    fn restore(&mut self, checkpoint: &PyCheckpoint) -> PyResult<()> {
        self.sim
            .restore(
                &checkpoint.checkpoint,
                checkpoint.plant.clone(),
                checkpoint.controller.clone(),
            )
            .map_err(|e| errors::param(&e))
    }

    /// The state x (13 values: pose q, body velocity, θ̂) now.
    #[getter]
    fn state<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        PyArray1::from_slice(py, self.sim.state().as_slice())
    }

    /// The closed loop's right-hand side ẋ = f(t, x) (13 values) with this simulation's plant, controller and
    /// reference: what `step` integrates by RK4, for another integrator (scipy's `solve_ivp`) to integrate.
    fn derivative<'py>(
        &self,
        py: Python<'py>,
        t_s: f64,
        x: Vec<f64>,
    ) -> PyResult<Bound<'py, PyArray1<f64>>> {
        let x = <[f64; 13]>::try_from(x.as_slice()).map_err(|_| {
            PyValueError::new_err(format!("x: expected 13 values, got {}", x.len()))
        })?;
        let dx = self.sim.derivative(t_s, &SVector::<f64, 13>::from(x));
        Ok(PyArray1::from_slice(py, dx.as_slice()))
    }

    /// Simulated time, s.
    #[getter]
    fn t_s(&self) -> f64 {
        self.sim.time_s()
    }

    /// Steps taken.
    #[getter]
    fn step_count(&self) -> u64 {
        self.sim.step_count()
    }

    /// Integration step, s.
    #[getter]
    fn dt_s(&self) -> f64 {
        self.sim.dt_s()
    }
}
