//! The stepping API: one closed-loop ODE (plant + controller + adaptation) advanced one step of dt at a time,
//! with RK4 (one stage set per step) or Dormand–Prince 5(4) (adaptive substeps within the step, `adaptive.rs`).
//!
//! State x = [q (3), v_b (3), θ̂ (7)]. The controller is evaluated inside every stage. The evaluation at the
//! current state is cached: it is both RK4's first stage of the next step and the outputs a caller reads (the
//! forces and limits "now"), so an RK4 step costs four evaluations. Events, the projection box, λ_min's window
//! and the samples all sit on the grid of dt, whichever integrator runs between its points.

use super::adaptation::{self, AdaptationLaw};
use super::adaptive::{self, Dense, Integrator, Resume, Stalled, System, Work};
use super::allocation;
use super::controller::{ControlOutput, KnownPlant, Measured, control};
use super::events::Event;
use super::information::InformationWindow;
use super::integrator::{StageTime, rk4_step};
use super::model::{Heading, Model, Theta};
use super::param_error::ParamError;
use super::params::{
    ControllerConfig, Gains, POSE_LIMIT, PlantParams, RegressorVariant, THETA_LIMIT, VELOCITY_LIMIT,
};
use super::reference::{Reference, ReferenceSample};
use crate::text::format_list;
use nalgebra::{SVector, Vector3, Vector4};

/// The closed-loop state: pose, body velocity and θ̂.
pub type State = SVector<f64, 13>;

/// Everything needed to start a simulation.
#[derive(Debug, Clone, PartialEq)]
pub struct SimulationConfig {
    /// The plant's physical parameters.
    pub plant: PlantParams,
    /// The controller's gains and options.
    pub controller: ControllerConfig,
    /// The desired trajectory.
    pub reference: Reference,
    /// Initial pose q(0) = (x, y, φ) (m, m, rad).
    pub initial_pose: Vector3<f64>,
    /// Initial body velocity v_b(0) (m/s, m/s, rad/s).
    pub initial_velocity_b: Vector3<f64>,
    /// The step dt, s: RK4's step, or the grid Dormand–Prince's substeps land on (events, samples and the
    /// projection box sit on it either way).
    pub dt_s: f64,
    /// How the closed loop is integrated over each step.
    pub integrator: Integrator,
    /// The run's end, s, where the adaptive integrator's substeps stop exactly (`None`: no end).
    pub end_s: Option<f64>,
    /// What happens during the run, in order of step.
    pub events: Vec<Event>,
}

/// The run stopped because the state became non-finite or left the plausible range.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("the simulation diverged at t = {} s: {quantity} = {} (limit ±{limit:e})", crate::text::seconds(*t_s), crate::text::number(*value))]
pub struct Divergence {
    /// Simulated time of the first bad state, s.
    pub t_s: f64,
    /// Name of the first bad quantity, as in the CSV header (`v_by`, `theta_hat3`).
    pub quantity: &'static str,
    /// Its value.
    pub value: f64,
    /// The bound it crossed.
    pub limit: f64,
}

const STATE_NAMES: [&str; 13] = [
    "x",
    "y",
    "phi",
    "v_bx",
    "v_by",
    "omega",
    "theta_hat1",
    "theta_hat2",
    "theta_hat3",
    "theta_hat4",
    "theta_hat5",
    "theta_hat6",
    "theta_hat7",
];
/// Bounds beyond which a state component counts as diverged: 1e6 m or rad, 1e4 m/s or rad/s, 1e12 for θ̂.
const STATE_LIMITS: [f64; 13] = [
    POSE_LIMIT,
    POSE_LIMIT,
    POSE_LIMIT,
    VELOCITY_LIMIT,
    VELOCITY_LIMIT,
    VELOCITY_LIMIT,
    THETA_LIMIT,
    THETA_LIMIT,
    THETA_LIMIT,
    THETA_LIMIT,
    THETA_LIMIT,
    THETA_LIMIT,
    THETA_LIMIT,
];

/// One instant of the simulation, as the renderer, the plots and the CSV read it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Snapshot {
    /// Simulated time, s.
    pub t_s: f64,
    /// Pose q (m, m, rad).
    pub pose: Vector3<f64>,
    /// Body velocity v_b (m/s, m/s, rad/s).
    pub velocity_b: Vector3<f64>,
    /// Desired pose q_d and its derivatives.
    pub desired: ReferenceSample,
    /// Tracking error q̃ = q − q_d.
    pub pose_error: Vector3<f64>,
    /// Filtered error s = v_b − v_r.
    pub s: Vector3<f64>,
    /// Commanded wheel forces u, N.
    pub command_n: Vector4<f64>,
    /// Applied wheel forces u_s after friction saturation, N.
    pub applied_n: Vector4<f64>,
    /// Friction limits μ·N_i, N.
    pub limits_n: Vector4<f64>,
    /// Normal forces N_i, N.
    pub normal_n: Vector4<f64>,
    /// Wheel surface speeds v = Bᵀ·v_b, m/s (divide by the radius for the spin rate).
    pub wheel_speed_m_s: Vector4<f64>,
    /// Current estimate θ̂.
    pub theta_hat: Theta,
    /// True θ of the plant (known to the simulator, not to the controller).
    pub theta: Theta,
    /// Lyapunov function V = ½·sᵀHs + ½·θ̃ᵀΓ⁻¹θ̃.
    pub lyapunov: f64,
    /// The last scheduled event that has fired, by index into the simulation's events.
    pub last_event: Option<usize>,
    /// Feasibility ρ = min_c max_i |(B⁺F + c·n)_i|/(μ·N_i) of the commanded wrench F with the true limits: the
    /// best wheel utilisation any allocation could reach. ρ > 1: no wheel forces within friction produce F.
    pub rho: f64,
    /// λ_min of ∫ YᵀY dt over the last 10 s (over the run so far before that): how much the trajectory
    /// excites the least visible direction of θ (kg², ...; 0 = some combination of θ cannot be learnt).
    pub info_min: f64,
}

impl Snapshot {
    /// Whether wheel `i` (0-based) is saturated: |u_i| exceeds its friction limit.
    pub fn is_saturated(&self, i: usize) -> bool {
        self.command_n[i].abs() > self.limits_n[i]
    }

    /// What θ̂ says of the CoG: (θ̂3/θ̂1, θ̂4/θ̂1) = (m·x_g/m, m·y_g/m) in the body frame, for a robot of
    /// half-width `half_width_m` and half-length `half_length_m`.
    pub fn cog_estimate(&self, half_width_m: f64, half_length_m: f64) -> CogEstimate {
        let m_hat = self.theta_hat[0];
        if !(m_hat.is_finite() && m_hat > MIN_MASS_ESTIMATE_KG) {
            return CogEstimate::Undefined(m_hat);
        }
        let cog = [self.theta_hat[2] / m_hat, self.theta_hat[3] / m_hat];
        if cog[0].abs() <= 2.0 * half_width_m && cog[1].abs() <= 2.0 * half_length_m {
            CogEstimate::Shown(cog)
        } else {
            CogEstimate::OffChassis(cog)
        }
    }

    /// The estimated CoG when it is defined and on or near the chassis (see [`Snapshot::cog_estimate`]), m.
    pub fn estimated_cog_m(&self, half_width_m: f64, half_length_m: f64) -> Option<[f64; 2]> {
        match self.cog_estimate(half_width_m, half_length_m) {
            CogEstimate::Shown(cog) => Some(cog),
            _ => None,
        }
    }
}

/// The smallest θ̂1 (kg) the CoG estimate divides by: below it the ratio is not defined.
pub const MIN_MASS_ESTIMATE_KG: f64 = 1e-6;

/// What the controller's estimate θ̂ says of the CoG, in words a student can follow.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum CogEstimate {
    /// (θ̂3/θ̂1, θ̂4/θ̂1), m, within twice the chassis' half-sizes of c: drawn as rings.
    Shown([f64; 2]),
    /// The ratio is defined but far from the chassis (m): θ̂1 is still far from the mass.
    OffChassis([f64; 2]),
    /// θ̂1 (kg) is not positive: there is no mass to divide by yet.
    Undefined(f64),
}

impl CogEstimate {
    /// One HUD line, given θ̂1 (kg).
    pub fn describe(&self, mass_estimate_kg: f64) -> String {
        match self {
            Self::Shown([x, y]) => format!("CoG from θ\u{302}  ({x:+.3}, {y:+.3}) m"),
            Self::OffChassis([x, y]) => format!(
                "CoG from θ\u{302}  ({x:+.1}, {y:+.1}) m: off the robot, θ\u{302}₁ = {mass_estimate_kg:.2} kg \
                 is far from m"
            ),
            Self::Undefined(m) => {
                format!("CoG from θ\u{302}  none yet: mass estimate θ\u{302}₁ = {m:.2} kg ≤ 0")
            }
        }
    }
}

#[derive(Debug, Clone, Copy, PartialEq)]
struct Evaluation {
    desired: ReferenceSample,
    control: ControlOutput,
    applied_n: Vector4<f64>,
    derivative: State,
}

/// A running closed-loop simulation.
#[derive(Debug, Clone)]
pub struct Simulation {
    model: Model,
    controller: ControllerConfig,
    reference: Reference,
    initial_pose: Vector3<f64>,
    initial_velocity_b: Vector3<f64>,
    dt_s: f64,
    integrator: Integrator,
    /// Right-hand sides evaluated and substeps taken since the start, a reset or a restore.
    work: Work,
    /// The run's end, s.
    end_s: Option<f64>,
    /// The Dormand–Prince integration under way (none with RK4, or right after an edit or an event).
    dense: Option<Box<Dense<13>>>,
    /// How many times the integration started again from the state (an edit, an event, a restore).
    restarts: u64,
    step_count: u64,
    state: State,
    current: Evaluation,
    divergence: Option<Divergence>,
    events: Vec<Event>,
    /// The first event not yet fired.
    next_event: usize,
    /// The last event fired, by index.
    last_event: Option<usize>,
    /// Events whose plant or controller change was refused (a live edit made it invalid), by index.
    refused_events: Vec<usize>,
    /// Plant and controller before the first event of the run fired: what a reset returns to.
    before_events: Option<(PlantParams, ControllerConfig)>,
    /// The sliding window of YᵀY (restarts empty after a reset or a restore).
    information: InformationWindow,
}

/// The exact state of a simulation at one step: restoring it (with the plant and controller it had then)
/// continues the run bit for bit.
#[derive(Debug, Clone, PartialEq)]
pub struct Checkpoint {
    /// Steps since the start.
    pub step: u64,
    /// The closed-loop state [q, v_b, θ̂].
    pub state: State,
    /// The adaptive substep that covers this step, when one does: a restore takes it again, so that the
    /// integration goes on as it went (shared, since one substep covers many steps).
    pub resume: Option<std::sync::Arc<Resume<13>>>,
}

fn check_vector3(field: &str, v: &Vector3<f64>, limit: f64, unit: &str) -> Result<(), ParamError> {
    if v.iter().all(|x| x.is_finite() && x.abs() < limit) {
        Ok(())
    } else {
        Err(ParamError::new(
            field,
            format_list(v.as_slice()),
            format!(
                "must be three finite numbers within ±{limit:e} {unit} (beyond it a run counts as diverged)"
            ),
        ))
    }
}

impl Simulation {
    /// Starts a simulation at t = 0.
    ///
    /// # Errors
    /// Any invalid plant parameter, gain, initial condition or a non-positive `dt_s`.
    pub fn new(config: SimulationConfig) -> Result<Self, ParamError> {
        let model = Model::new(config.plant)?;
        config.controller.validate()?;
        check_vector3(
            "initial.pose",
            &config.initial_pose,
            POSE_LIMIT,
            "m, m, rad",
        )?;
        check_vector3(
            "initial.velocity",
            &config.initial_velocity_b,
            VELOCITY_LIMIT,
            "m/s, m/s, rad/s",
        )?;
        if !(config.dt_s.is_finite() && config.dt_s > 0.0) {
            return Err(ParamError::new(
                "sim.dt",
                config.dt_s,
                "must be positive (> 0 s)",
            ));
        }
        if let Integrator::Dopri5 { rtol, atol } = config.integrator {
            let (lowest, highest) = adaptive::TOLERANCE_RANGE;
            for (field, value) in [("sim.rtol", rtol), ("sim.atol", atol)] {
                if !(lowest..=highest).contains(&value) {
                    return Err(ParamError::new(
                        field,
                        value,
                        format!("must be between {lowest:e} and {highest:e}"),
                    ));
                }
            }
        }
        let state = Self::initial_state(
            &config.initial_pose,
            &config.initial_velocity_b,
            &config.controller,
        );
        let current = closed_loop(
            &model,
            &config.controller,
            &config.reference.sample(0.0),
            &state,
            Heading::new(state[2]),
        );
        let mut events = config.events;
        events.sort_by_key(|e| e.step);
        let mut sim = Self {
            model,
            controller: config.controller,
            reference: config.reference,
            initial_pose: config.initial_pose,
            initial_velocity_b: config.initial_velocity_b,
            dt_s: config.dt_s,
            integrator: config.integrator,
            work: Work::default(),
            end_s: config.end_s,
            dense: None,
            restarts: 0,
            step_count: 0,
            state,
            current,
            divergence: None,
            events,
            next_event: 0,
            last_event: None,
            refused_events: Vec::new(),
            before_events: None,
            information: InformationWindow::new(config.dt_s),
        };
        sim.fire_due_events();
        sim.refresh();
        sim.divergence = sim.check_state();
        Ok(sim)
    }

    fn initial_state(
        pose: &Vector3<f64>,
        velocity_b: &Vector3<f64>,
        controller: &ControllerConfig,
    ) -> State {
        let mut state = State::zeros();
        state.fixed_rows_mut::<3>(0).copy_from(pose);
        state.fixed_rows_mut::<3>(3).copy_from(velocity_b);
        state.fixed_rows_mut::<7>(6).copy_from(&controller.theta0);
        state
    }

    /// Simulated time, s (step count × dt, so it does not drift).
    pub fn time_s(&self) -> f64 {
        self.step_count as f64 * self.dt_s
    }

    /// Number of steps taken since the start or the last reset.
    pub fn step_count(&self) -> u64 {
        self.step_count
    }

    /// The integration step, s.
    pub fn dt_s(&self) -> f64 {
        self.dt_s
    }

    /// The plant model (true parameters).
    pub fn model(&self) -> &Model {
        &self.model
    }

    /// The controller's configuration.
    pub fn controller(&self) -> &ControllerConfig {
        &self.controller
    }

    /// The desired trajectory.
    pub fn reference(&self) -> &Reference {
        &self.reference
    }

    /// The raw closed-loop state [q, v_b, θ̂].
    pub fn state(&self) -> &State {
        &self.state
    }

    /// The divergence that stopped the run, if any.
    pub fn divergence(&self) -> Option<&Divergence> {
        self.divergence.as_ref()
    }

    /// Advances one step of dt.
    ///
    /// # Errors
    /// [`Divergence`] when the new state is non-finite or out of range; the simulation then stays stopped.
    pub fn step(&mut self) -> Result<(), Divergence> {
        if let Some(d) = &self.divergence {
            return Err(d.clone());
        }
        let t = self.time_s();
        let t_end = (self.step_count + 1) as f64 * self.dt_s;
        let end = self.reference.sample(t_end);
        match self.integrator {
            Integrator::Rk4 => self.state = self.rk4_step(t, &end),
            Integrator::Dopri5 { rtol, atol } => match self.dense_step(t, t_end, (rtol, atol)) {
                Ok(next) => self.state = next,
                Err(stalled) => {
                    let divergence = Divergence {
                        t_s: stalled.t_s,
                        quantity: "substep_s",
                        value: stalled.substep_s,
                        limit: self.dt_s * 1e-14,
                    };
                    self.divergence = Some(divergence.clone());
                    return Err(divergence);
                }
            },
        }
        if let Some(projected) = projected(&self.controller, &self.state) {
            self.state = projected;
        }
        self.step_count += 1;
        self.fire_due_events();
        self.current = self.evaluate_now(&end);
        self.information.push(&self.current.control.y);
        self.divergence = self.check_state();
        match &self.divergence {
            Some(d) => Err(d.clone()),
            None => Ok(()),
        }
    }

    /// One RK4 step from `t` (the reference at its end given).
    fn rk4_step(&mut self, t: f64, end: &ReferenceSample) -> State {
        let mid = self.reference.sample(t + 0.5 * self.dt_s);
        let (model, controller) = (&self.model, &self.controller);
        // The stages' headings turn the step's own by a little: angle sums, not a sin_cos each.
        let (start_phi, start_heading) = (self.state[2], self.current.control.heading);
        self.work += Work {
            accepted: 1,
            rejected: 0,
            evaluations: 4,
        };
        rk4_step(
            |stage, x| {
                let desired = match stage {
                    StageTime::Mid => &mid,
                    StageTime::End => end,
                };
                let heading = start_heading.turned(start_phi, x[2]);
                closed_loop(model, controller, desired, x, heading).derivative
            },
            &self.state,
            &self.current.derivative,
            self.dt_s,
        )
    }

    /// The state at `t_end` (one step of dt after `t`) from the Dormand–Prince integration, started here if
    /// none is under way; its substeps stop at the next event's time and the run's end.
    fn dense_step(&mut self, t: f64, t_end: f64, tolerances: (f64, f64)) -> Result<State, Stalled> {
        let system = Loop {
            model: &self.model,
            controller: &self.controller,
            reference: &self.reference,
        };
        let mut work = Work::default();
        let mut dense = match self.dense.take() {
            Some(dense) => dense,
            // A start (or a restart after an event or an edit) first tries a substep of one step.
            None => Box::new(Dense::start(
                &system,
                tolerances,
                t,
                &self.state,
                self.dt_s,
                &mut work,
            )),
        };
        let next_event_s = self
            .events
            .get(self.next_event)
            .map(|e| e.step as f64 * self.dt_s);
        let stop_s = [next_event_s, self.end_s]
            .into_iter()
            .flatten()
            .filter(|&s| s > t)
            .reduce(f64::min);
        let result = dense.advance_to(&system, t_end, stop_s, &mut work);
        self.work += work;
        self.dense = Some(dense);
        result
    }

    /// How many times the integration started again from the state since the simulation was made (an edit,
    /// an event, a restore, a reset): a recording of checkpoints keeps the adaptive integration's substep at
    /// least at each such point (`mecanum-viewer`'s timeline).
    pub fn restarts(&self) -> u64 {
        self.restarts
    }

    /// How the closed loop is integrated.
    pub fn integrator(&self) -> Integrator {
        self.integrator
    }

    /// Right-hand sides evaluated and substeps taken since the start, the last reset or restore (RK4: four
    /// and one a step; the evaluation of each step's outputs aside).
    pub fn work(&self) -> Work {
        self.work
    }

    /// Fires the scheduled events whose step has come.
    fn fire_due_events(&mut self) {
        while let Some(event) = self.events.get(self.next_event) {
            if event.step > self.step_count {
                break;
            }
            let event = event.clone();
            let index = self.next_event;
            // The integration under way assumed the plant, controller and state before the event.
            self.dense = None;
            self.restarts += 1;
            self.next_event += 1;
            if self.before_events.is_none() {
                self.before_events = Some((self.model.params().clone(), self.controller.clone()));
            }
            if self.change(&event).is_err() {
                self.refused_events.push(index);
            }
            self.last_event = Some(index);
        }
    }

    /// Applies `event`'s changes now (without the refresh): plant, controller, then the impulse.
    fn change(&mut self, event: &Event) -> Result<(), ParamError> {
        let mut result = Ok(());
        if !event.plant.is_empty() {
            match Model::new(event.plant.apply(self.model.params())) {
                Ok(model) => self.model = model,
                Err(e) => result = Err(e),
            }
        }
        if !event.controller.is_empty() {
            let controller = event.controller.apply(&self.controller);
            match controller.validate() {
                Ok(()) => self.controller = controller,
                Err(e) => result = result.and(Err(e)),
            }
        }
        if let Some(impulse) = event.impulse_body {
            // Δ(H·v_b) = J, so Δv_b = H⁻¹·J (H is positive definite for a valid plant).
            if let Some(inverse) = self.model.inertia().try_inverse() {
                let dv = inverse * impulse;
                let v: Vector3<f64> = self.state.fixed_rows::<3>(3).into();
                self.state.fixed_rows_mut::<3>(3).copy_from(&(v + dv));
            }
        }
        result
    }

    /// Applies `event` now (the viewer's "push", "ice", "shift payload" buttons), not as a scheduled one.
    ///
    /// # Errors
    /// A plant or controller change that would be invalid; the rest of the event is still applied.
    pub fn apply_event(&mut self, event: &Event) -> Result<(), ParamError> {
        let result = self.change(event);
        self.refresh();
        result
    }

    /// The scheduled events, in order.
    pub fn events(&self) -> &[Event] {
        &self.events
    }

    /// The last scheduled event that fired, by index.
    pub fn last_event(&self) -> Option<usize> {
        self.last_event
    }

    /// Scheduled events whose change was refused when they fired (a live edit made it invalid), by index.
    pub fn refused_events(&self) -> &[usize] {
        &self.refused_events
    }

    /// The exact state now (see [`Checkpoint`]).
    pub fn checkpoint(&self) -> Checkpoint {
        Checkpoint {
            step: self.step_count,
            state: self.state,
            resume: self
                .dense
                .as_ref()
                .and_then(|d| d.resumption())
                .map(std::sync::Arc::new),
        }
    }

    /// The plant and controller a reset returns to: those from before the run's first event, if one fired,
    /// else the current ones.
    pub fn reset_params(&self) -> (&PlantParams, &ControllerConfig) {
        match &self.before_events {
            Some((plant, controller)) => (plant, controller),
            None => (self.model.params(), &self.controller),
        }
    }

    /// Goes to `checkpoint` (recorded from this simulation) with `plant` and `controller` as they were then;
    /// the events after it will fire again when their step comes.
    ///
    /// # Errors
    /// An invalid plant or controller; the simulation is then unchanged.
    pub fn restore(
        &mut self,
        checkpoint: &Checkpoint,
        plant: PlantParams,
        controller: ControllerConfig,
    ) -> Result<(), ParamError> {
        let model = Model::new(plant)?;
        controller.validate()?;
        self.model = model;
        self.controller = controller;
        self.step_count = checkpoint.step;
        self.state = checkpoint.state;
        self.work = Work::default();
        self.next_event = self.events.partition_point(|e| e.step <= checkpoint.step);
        self.last_event = self.next_event.checked_sub(1);
        self.refused_events.retain(|&i| i < self.next_event);
        if self.next_event == 0 {
            self.before_events = None;
        }
        self.information.clear();
        self.refresh();
        // The integration under way at the checkpoint: the run goes on as it went.
        if let (Integrator::Dopri5 { .. }, Some(resume)) = (self.integrator, &checkpoint.resume) {
            let system = Loop {
                model: &self.model,
                controller: &self.controller,
                reference: &self.reference,
            };
            self.dense = Dense::resume(&system, resume, &mut self.work).map(Box::new);
        }
        Ok(())
    }

    fn refresh(&mut self) {
        // Whatever changed (a plant, a gain, the state), the integration starts again from here.
        self.dense = None;
        self.restarts += 1;
        self.current = self.evaluate_now(&self.reference.sample(self.time_s()));
        self.divergence = self.check_state();
    }

    /// The closed loop at the current state with the reference sampled at `desired`. Inlined, so that the
    /// step writes the evaluation into place rather than copying it there.
    #[inline(always)]
    fn evaluate_now(&self, desired: &ReferenceSample) -> Evaluation {
        closed_loop(
            &self.model,
            &self.controller,
            desired,
            &self.state,
            Heading::new(self.state[2]),
        )
    }

    fn check_state(&self) -> Option<Divergence> {
        // All components at once first (NaN fails the comparison too); which one is bad only when one is.
        let mut within = true;
        for (value, limit) in self.state.iter().zip(STATE_LIMITS) {
            within &= value.abs() <= limit;
        }
        if within {
            return None;
        }
        for i in 0..STATE_NAMES.len() {
            let value = self.state[i];
            if !value.is_finite() || value.abs() > STATE_LIMITS[i] {
                return Some(Divergence {
                    t_s: self.time_s(),
                    quantity: STATE_NAMES[i],
                    value,
                    limit: STATE_LIMITS[i],
                });
            }
        }
        None
    }

    /// The closed loop's right-hand side ẋ = f(t, x) with this simulation's plant, controller and reference:
    /// what [`Simulation::step`] integrates, for checking it against another integrator (the projection box
    /// and events, applied between steps, are not part of it).
    pub fn derivative(&self, t_s: f64, x: &State) -> State {
        closed_loop_derivative(
            &self.model,
            &self.controller,
            &self.reference.sample(t_s),
            x,
        )
    }

    /// The current instant: state, forces, limits, estimates and V.
    pub fn snapshot(&self) -> Snapshot {
        let e = &self.current;
        let pose: Vector3<f64> = self.state.fixed_rows::<3>(0).into();
        let velocity_b: Vector3<f64> = self.state.fixed_rows::<3>(3).into();
        let theta_hat: Theta = self.state.fixed_rows::<7>(6).into();
        let theta = *self.model.theta();
        let theta_err = theta_hat - theta;
        let s = e.control.s;
        let lyapunov = 0.5 * (s.transpose() * self.model.inertia() * s)[0]
            + 0.5
                * theta_err
                    .component_div(&self.controller.gains.gamma)
                    .dot(&theta_err);
        Snapshot {
            t_s: self.time_s(),
            pose,
            velocity_b,
            desired: e.desired,
            pose_error: e.control.pose_error,
            s,
            command_n: e.control.command_n,
            applied_n: e.applied_n,
            limits_n: *self.model.friction_limits_n(),
            normal_n: *self.model.normal_forces_n(),
            wheel_speed_m_s: self.model.body_from_wheel().transpose() * velocity_b,
            theta_hat,
            theta,
            lyapunov,
            last_event: self.last_event,
            rho: self.feasibility(),
            info_min: self.information.lambda_min(),
        }
    }

    /// ρ for the wrench commanded now (see [`Snapshot::rho`]).
    pub fn feasibility(&self) -> f64 {
        let u = &self.current.control.pseudo_inverse_n;
        allocation::min_max_peak(u, self.model.friction_limits_n())
    }

    /// Whether the information window spans its whole 10 s.
    pub fn information_is_full(&self) -> bool {
        self.information.is_full()
    }

    /// Changes the plant (slope, CoG, mass, friction, ...) between steps; the controller is not told.
    ///
    /// # Errors
    /// The first invalid parameter; the simulation is then unchanged.
    pub fn set_plant(&mut self, plant: PlantParams) -> Result<(), ParamError> {
        self.model = Model::new(plant)?;
        self.refresh();
        Ok(())
    }

    /// Changes the controller's gains between steps.
    ///
    /// # Errors
    /// A gain that is not positive and finite; the simulation is then unchanged.
    pub fn set_gains(&mut self, gains: Gains) -> Result<(), ParamError> {
        gains.validate()?;
        self.controller.gains = gains;
        self.refresh();
        Ok(())
    }

    /// Switches the regressor variant between steps.
    pub fn set_regressor(&mut self, regressor: RegressorVariant) {
        self.controller.regressor = regressor;
        self.refresh();
    }

    /// Turns adaptation on or off between steps (off freezes θ̂ where it is).
    pub fn set_adapt(&mut self, adapt: bool) {
        self.controller.adapt = adapt;
        self.refresh();
    }

    /// Replaces the whole controller configuration (θ̂(0) takes effect at the next reset).
    ///
    /// # Errors
    /// An invalid gain or θ̂(0); the simulation is then unchanged.
    pub fn set_controller(&mut self, controller: ControllerConfig) -> Result<(), ParamError> {
        controller.validate()?;
        self.controller = controller;
        self.refresh();
        Ok(())
    }

    /// Sets θ̂ back to θ̂(0) without touching time or the rest of the state.
    pub fn reset_theta_hat(&mut self) {
        let theta0 = self.controller.theta0;
        self.state.fixed_rows_mut::<7>(6).copy_from(&theta0);
        self.refresh();
    }

    /// Back to t = 0 at the initial pose and velocity with θ̂ = θ̂(0), keeping the current parameters and gains
    /// (those from before the run's first event, if one fired: the events will fire again).
    pub fn reset(&mut self) {
        if let Some((plant, controller)) = self.before_events.take()
            && let Ok(model) = Model::new(plant)
        {
            self.model = model;
            self.controller = controller;
        }
        self.state = Self::initial_state(
            &self.initial_pose,
            &self.initial_velocity_b,
            &self.controller,
        );
        self.step_count = 0;
        self.work = Work::default();
        self.next_event = 0;
        self.last_event = None;
        self.refused_events.clear();
        self.information.clear();
        self.fire_due_events();
        self.refresh();
    }
}

/// The closed loop as the adaptive integrator sees it, for one call: the plant, controller and reference of the simulation now.
#[derive(Clone, Copy)]
struct Loop<'a> {
    /// The plant.
    pub model: &'a Model,
    /// The controller (its projection box applies after each substep).
    pub controller: &'a ControllerConfig,
    /// The reference.
    pub reference: &'a Reference,
}

impl System<13> for Loop<'_> {
    fn f(&self, t_s: f64, x: &State) -> State {
        closed_loop_derivative(self.model, self.controller, &self.reference.sample(t_s), x)
    }

    fn clamped(&self, x: &State) -> Option<State> {
        projected(self.controller, x)
    }
}

/// The closed-loop right-hand side at x with the reference `desired` sampled at x's time: what the adaptive
/// integrator's stages evaluate.
/// `x` with θ̂ clamped into the projection box, when that law is on and θ̂ is outside; else `None`: what RK4
/// applies after each step and the adaptive integrator after each substep.
fn projected(controller: &ControllerConfig, x: &State) -> Option<State> {
    if controller.adaptation != AdaptationLaw::Projection || !controller.adapt {
        return None;
    }
    let theta_hat: Theta = x.fixed_rows::<7>(6).into();
    let clamped =
        adaptation::clamp_into_box(&theta_hat, &controller.theta_min, &controller.theta_max);
    (clamped != theta_hat).then(|| {
        let mut y = *x;
        y.fixed_rows_mut::<7>(6).copy_from(&clamped);
        y
    })
}

fn closed_loop_derivative(
    model: &Model,
    controller: &ControllerConfig,
    desired: &ReferenceSample,
    x: &State,
) -> State {
    closed_loop(model, controller, desired, x, Heading::new(x[2])).derivative
}

/// The closed-loop right-hand side at x with the reference sampled at the same time, with the intermediate
/// signals kept for output. Always inlined, so that the RK4 stages, which only read the derivative, do not
/// compute or store the rest. `heading` must be that of x's yaw.
#[inline(always)]
fn closed_loop(
    model: &Model,
    controller: &ControllerConfig,
    desired: &ReferenceSample,
    x: &State,
    heading: Heading,
) -> Evaluation {
    let measured = Measured {
        pose: x.fixed_rows::<3>(0).into(),
        velocity_b: x.fixed_rows::<3>(3).into(),
        theta_hat: x.fixed_rows::<7>(6).into(),
    };
    let params = model.params();
    let known = KnownPlant {
        wheel_from_body: model.wheel_from_body(),
        gravity_m_s2: params.gravity_m_s2,
        coriolis: params.coriolis,
        friction_limits_n: model.friction_limits_n(),
    };
    let control = control(controller, known, &measured, heading, desired);
    let applied_n = model.saturate(&control.command_n);
    let accel = model.body_acceleration(&measured.velocity_b, control.heading, &applied_n);
    let mut derivative = State::zeros();
    derivative
        .fixed_rows_mut::<3>(0)
        .copy_from(&control.pose_rate);
    derivative.fixed_rows_mut::<3>(3).copy_from(&accel);
    derivative
        .fixed_rows_mut::<7>(6)
        .copy_from(&control.theta_hat_rate);
    Evaluation {
        desired: *desired,
        control,
        applied_n,
        derivative,
    }
}
