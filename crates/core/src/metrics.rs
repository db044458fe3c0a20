//! Summary numbers of a run, accumulated at every integration step: settling times, peak and saturated wheel
//! forces, final errors and estimates, and the Lyapunov function's behaviour.
//!
//! Times are counted in steps of dt. With the adaptive integrator (whose grid is usually coarser, 10 ms) the
//! times that depend on the resolution are located between the grid's states instead: a settling time or an
//! event's recovery where the error crosses its threshold, and `saturated_s` and `infeasible_s` as the part
//! of each step the margin (|u_i| − μN_i, ρ − 1) is positive, each crossing found by linear interpolation of
//! the two states around it.

use crate::sim::information::WINDOW_S as INFORMATION_WINDOW_S;
use crate::sim::params::WHEEL_NAMES;
use crate::sim::{Event, Snapshot};
use serde::{Deserialize, Serialize};

/// Error thresholds for the settling times: 5 cm and 1 cm for x and y, 0.01 rad for φ.
pub const SETTLE_THRESHOLDS: [(&str, usize, f64); 5] = [
    ("x_5cm", 0, 0.05),
    ("x_1cm", 0, 0.01),
    ("y_5cm", 1, 0.05),
    ("y_1cm", 1, 0.01),
    ("phi_0.01rad", 2, 0.01),
];

/// Settling times, s: the time after which |error| stays below the threshold to the end, or `None`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SettleTimes {
    /// x within 5 cm.
    pub x_5cm: Option<f64>,
    /// x within 1 cm.
    pub x_1cm: Option<f64>,
    /// y within 5 cm.
    pub y_5cm: Option<f64>,
    /// y within 1 cm.
    pub y_1cm: Option<f64>,
    /// φ within 0.01 rad.
    #[serde(rename = "phi_0.01rad")]
    pub phi_0_01rad: Option<f64>,
}

/// Per-wheel summary.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct WheelMetrics {
    /// Wheel number 1..4.
    pub wheel: usize,
    /// Its position name (front-right, ...).
    pub name: String,
    /// Peak |u_s,i| (applied), N.
    #[serde(deserialize_with = "crate::json::f64_or_nan")]
    pub peak_abs_applied_n: f64,
    /// Time of that peak (first occurrence), s.
    #[serde(deserialize_with = "crate::json::f64_or_nan")]
    pub peak_time_s: f64,
    /// Peak |u_i| (commanded, before saturation), N.
    #[serde(deserialize_with = "crate::json::f64_or_nan")]
    pub peak_abs_command_n: f64,
    /// Seconds spent saturated: the steps that begin in a state with |u_i| > μ·N_i, times dt (the run's last
    /// state begins no step, so this is at most the run's length).
    #[serde(deserialize_with = "crate::json::f64_or_nan")]
    pub saturated_s: f64,
    /// Friction limit μ·N_i at the end of the run, N.
    #[serde(deserialize_with = "crate::json::f64_or_nan")]
    pub limit_n: f64,
}

/// Tracking errors at the end of the run.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct FinalErrors {
    /// x − x_d, m.
    #[serde(deserialize_with = "crate::json::f64_or_nan")]
    pub x_m: f64,
    /// y − y_d, m.
    #[serde(deserialize_with = "crate::json::f64_or_nan")]
    pub y_m: f64,
    /// φ − φ_d, rad.
    #[serde(deserialize_with = "crate::json::f64_or_nan")]
    pub phi_rad: f64,
}

/// How V = ½·sᵀHs + ½·θ̃ᵀΓ⁻¹θ̃ behaved.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct LyapunovMetrics {
    /// V(0).
    #[serde(deserialize_with = "crate::json::f64_or_nan")]
    pub initial: f64,
    /// V at the end.
    #[serde(deserialize_with = "crate::json::f64_or_nan")]
    pub r#final: f64,
    /// Largest rise of V over one step (≤ 0 up to integration error when no wheel saturates).
    #[serde(deserialize_with = "crate::json::f64_or_nan")]
    pub max_step_increase: f64,
    /// Time at the end of that step, s.
    #[serde(deserialize_with = "crate::json::f64_or_nan")]
    pub max_step_increase_time_s: f64,
    /// Largest rise over one step among steps where no wheel was saturated at either end.
    #[serde(deserialize_with = "crate::json::f64_or_nan")]
    pub max_step_increase_unsaturated: f64,
}

/// How the run recovered from one of its events.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct EventMetrics {
    /// When it happened, s.
    #[serde(deserialize_with = "crate::json::f64_or_nan")]
    #[serde(rename = "at")]
    pub at_s: f64,
    /// Its label (may be empty).
    pub label: String,
    /// Time from the event until the position error √(x̃² + ỹ²) stays below 5 cm to the end, s; 0 when it
    /// never reached 5 cm after the event, `None` when it is still above at the end.
    pub recovery_s: Option<f64>,
}

/// What friction allowed: ρ, the best wheel utilisation any allocation could reach for the commanded wrench.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct FeasibilityMetrics {
    /// Largest ρ.
    #[serde(deserialize_with = "crate::json::f64_or_nan")]
    pub peak_rho: f64,
    /// When it was reached (first occurrence), s.
    #[serde(deserialize_with = "crate::json::f64_or_nan")]
    pub peak_rho_time_s: f64,
    /// Seconds with ρ > 1 (the steps that begin with ρ > 1, times dt; at most the run's length): no wheel
    /// forces within friction give the commanded wrench.
    #[serde(deserialize_with = "crate::json::f64_or_nan")]
    pub infeasible_s: f64,
}

/// What the trajectory told the controller: λ_min of ∫ YᵀY dt over a sliding window.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct InformationMetrics {
    /// The window's length, s.
    #[serde(deserialize_with = "crate::json::f64_or_nan")]
    pub window_s: f64,
    /// Smallest λ_min once the window spans its whole length (`None` for a run shorter than the window).
    pub min: Option<f64>,
    /// λ_min at the end.
    #[serde(deserialize_with = "crate::json::f64_or_nan")]
    pub r#final: f64,
}

/// Position error below which a run counts as recovered from an event, m.
pub const RECOVERY_THRESHOLD_M: f64 = 0.05;

/// All metrics of a run.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Metrics {
    /// Time of the last computed state, s.
    #[serde(deserialize_with = "crate::json::f64_or_nan")]
    pub end_time_s: f64,
    /// Number of states the metrics cover (steps + 1).
    pub states: u64,
    /// Settling times.
    pub settle_time_s: SettleTimes,
    /// Largest |φ − φ_d|, rad, and when.
    #[serde(deserialize_with = "crate::json::f64_or_nan")]
    pub max_abs_phi_error_rad: f64,
    /// Time of that largest yaw error, s.
    #[serde(deserialize_with = "crate::json::f64_or_nan")]
    pub max_abs_phi_error_time_s: f64,
    /// Wheels 1..4.
    pub wheels: Vec<WheelMetrics>,
    /// Errors at the end.
    pub final_errors: FinalErrors,
    /// θ̂ at the end.
    #[serde(deserialize_with = "crate::json::f64s_or_nan")]
    pub theta_hat_final: [f64; 7],
    /// True θ at the end (the plant may have changed during a live run).
    #[serde(deserialize_with = "crate::json::f64s_or_nan")]
    pub theta_true: [f64; 7],
    /// The Lyapunov function.
    pub lyapunov: LyapunovMetrics,
    /// Recovery from each scheduled event.
    pub events: Vec<EventMetrics>,
    /// ρ: what friction allowed.
    pub feasibility: FeasibilityMetrics,
    /// λ_min of the information window.
    pub information: InformationMetrics,
}

/// The part of the latest state that [`MetricsAccumulator::finish`] reports (a quarter of a [`Snapshot`],
/// copied at every step).
#[derive(Debug, Clone, Copy)]
struct EndState {
    t_s: f64,
    limits_n: nalgebra::Vector4<f64>,
    pose_error: nalgebra::Vector3<f64>,
    theta_hat: crate::sim::model::Theta,
    theta: crate::sim::model::Theta,
    lyapunov: f64,
    info_min: f64,
}

/// Where an error last stood at or above its threshold, located between that state and the next.
#[derive(Debug, Clone, Copy, Default)]
struct LastAbove {
    /// The time of the last state at or above the threshold, s (`None` = never).
    t_s: Option<f64>,
    /// How far above the threshold it was.
    excess: f64,
    /// How far above (negative: below) the state after it was, once one came.
    after: Option<f64>,
}

impl LastAbove {
    fn add(&mut self, t_s: f64, excess: f64) {
        if excess >= 0.0 {
            *self = Self {
                t_s: Some(t_s),
                excess,
                after: None,
            };
        } else if self.t_s.is_some() && self.after.is_none() {
            self.after = Some(excess);
        }
    }

    /// When it went below for good: the step after the last state above, or (`located`) the crossing.
    fn below_from_s(&self, dt_s: f64, located: bool) -> Option<f64> {
        let t = self.t_s?;
        Some(match self.after {
            Some(after) if located => t + dt_s * self.excess / (self.excess - after),
            _ => t + dt_s,
        })
    }
}

/// The part of a step a margin (positive: saturated, infeasible) was positive, by linear interpolation
/// between its values at the step's two ends.
fn positive_part(before: f64, after: f64) -> f64 {
    match (before > 0.0, after > 0.0) {
        (true, true) => 1.0,
        (false, false) => 0.0,
        (true, false) => before / (before - after),
        (false, true) => after / (after - before),
    }
}

/// Accumulates [`Metrics`] one snapshot at a time, in constant memory.
#[derive(Debug, Clone)]
pub struct MetricsAccumulator {
    dt_s: f64,
    /// Locate times between states (the adaptive integrator), rather than count steps.
    located: bool,
    /// The settling thresholds' crossings, located (with `located`).
    settle_crossings: [LastAbove; 5],
    /// Per event, the recovery threshold's crossing, located.
    recovery_crossings: Vec<LastAbove>,
    /// The latest state's saturation margins |u_i| − μN_i and its ρ − 1.
    latest_margins: Option<([f64; 4], f64)>,
    /// Saturated and infeasible seconds, located.
    saturated_located_s: [f64; 4],
    infeasible_located_s: f64,
    states: u64,
    /// Time of the last state violating each threshold (`None` = never).
    last_violation_s: [Option<f64>; 5],
    /// What the end of the run reports, from the latest state.
    last: Option<EndState>,
    last_saturated: bool,
    peak_applied: [(f64, f64); 4],
    peak_command: [f64; 4],
    saturated_steps: [u64; 4],
    /// Which wheels the latest state saturates (it begins a step only once another state follows it).
    latest_saturated: [bool; 4],
    latest_infeasible: bool,
    max_phi_error: (f64, f64),
    lyapunov_initial: f64,
    max_increase: (f64, f64),
    max_increase_unsaturated: f64,
    /// Per event: its time, label, and the time of the last state since then at or above the threshold.
    events: Vec<(f64, String, Option<f64>)>,
    peak_rho: (f64, f64),
    infeasible_steps: u64,
    info_min: Option<f64>,
}

impl MetricsAccumulator {
    /// An empty accumulator for steps of `dt_s` and a run with `events`.
    pub fn new(dt_s: f64, events: &[Event]) -> Self {
        Self {
            dt_s,
            located: false,
            settle_crossings: [LastAbove::default(); 5],
            recovery_crossings: vec![LastAbove::default(); events.len()],
            latest_margins: None,
            saturated_located_s: [0.0; 4],
            infeasible_located_s: 0.0,
            states: 0,
            last_violation_s: [None; 5],
            last: None,
            last_saturated: false,
            peak_applied: [(0.0, 0.0); 4],
            peak_command: [0.0; 4],
            saturated_steps: [0; 4],
            latest_saturated: [false; 4],
            latest_infeasible: false,
            max_phi_error: (0.0, 0.0),
            lyapunov_initial: f64::NAN,
            max_increase: (f64::NEG_INFINITY, 0.0),
            max_increase_unsaturated: f64::NEG_INFINITY,
            events: events
                .iter()
                .map(|e| (e.step as f64 * dt_s, e.label.clone(), None))
                .collect(),
            peak_rho: (0.0, 0.0),
            infeasible_steps: 0,
            info_min: None,
        }
    }

    /// Locates the times that depend on the resolution between states, instead of counting steps (for the
    /// adaptive integrator; the module's documentation says how).
    pub fn located(mut self) -> Self {
        self.located = true;
        self
    }

    /// Adds the next state (they must come in time order, one per step).
    pub fn add(&mut self, s: &Snapshot) {
        let t = s.t_s;
        if self.located {
            self.add_located(s);
        }
        for (slot, (_, axis, threshold)) in self.last_violation_s.iter_mut().zip(SETTLE_THRESHOLDS)
        {
            if s.pose_error[axis].abs() >= threshold {
                *slot = Some(t);
            }
        }
        if !self.events.is_empty() {
            let position_error = s.pose_error.x.hypot(s.pose_error.y);
            for (at, _, last) in &mut self.events {
                if t >= *at && position_error >= RECOVERY_THRESHOLD_M {
                    *last = Some(t);
                }
            }
        }
        let phi_error = s.pose_error.z.abs();
        if phi_error > self.max_phi_error.0 {
            self.max_phi_error = (phi_error, t);
        }
        let mut saturated = false;
        for i in 0..4 {
            let applied = s.applied_n[i].abs();
            if applied > self.peak_applied[i].0 {
                self.peak_applied[i] = (applied, t);
            }
            self.peak_command[i] = self.peak_command[i].max(s.command_n[i].abs());
            // The previous state began the step that ends here.
            if self.latest_saturated[i] {
                self.saturated_steps[i] += 1;
            }
            self.latest_saturated[i] = s.is_saturated(i);
            saturated |= self.latest_saturated[i];
        }
        match &self.last {
            None => self.lyapunov_initial = s.lyapunov,
            Some(prev) => {
                let increase = s.lyapunov - prev.lyapunov;
                if increase > self.max_increase.0 {
                    self.max_increase = (increase, t);
                }
                if !saturated && !self.last_saturated {
                    self.max_increase_unsaturated = self.max_increase_unsaturated.max(increase);
                }
            }
        }
        self.last_saturated = saturated;
        if s.rho > self.peak_rho.0 {
            self.peak_rho = (s.rho, t);
        }
        if self.latest_infeasible {
            self.infeasible_steps += 1;
        }
        self.latest_infeasible = s.rho > 1.0;
        if t >= INFORMATION_WINDOW_S - 0.5 * self.dt_s {
            self.info_min = Some(self.info_min.map_or(s.info_min, |m| m.min(s.info_min)));
        }
        self.last = Some(EndState {
            t_s: t,
            limits_n: s.limits_n,
            pose_error: s.pose_error,
            theta_hat: s.theta_hat,
            theta: s.theta,
            lyapunov: s.lyapunov,
            info_min: s.info_min,
        });
        self.states += 1;
    }

    /// The crossings and positive parts [`MetricsAccumulator::located`] reads.
    fn add_located(&mut self, s: &Snapshot) {
        for (crossing, (_, axis, threshold)) in
            self.settle_crossings.iter_mut().zip(SETTLE_THRESHOLDS)
        {
            crossing.add(s.t_s, s.pose_error[axis].abs() - threshold);
        }
        let position_error = s.pose_error.x.hypot(s.pose_error.y);
        for ((at, _, _), crossing) in self.events.iter().zip(&mut self.recovery_crossings) {
            if s.t_s >= *at {
                crossing.add(s.t_s, position_error - RECOVERY_THRESHOLD_M);
            }
        }
        let margins: [f64; 4] = std::array::from_fn(|i| s.command_n[i].abs() - s.limits_n[i]);
        let infeasible = s.rho - 1.0;
        if let Some((before, infeasible_before)) = self.latest_margins {
            for i in 0..4 {
                self.saturated_located_s[i] += self.dt_s * positive_part(before[i], margins[i]);
            }
            self.infeasible_located_s += self.dt_s * positive_part(infeasible_before, infeasible);
        }
        self.latest_margins = Some((margins, infeasible));
    }

    /// The metrics so far.
    pub fn finish(&self) -> Metrics {
        let end = self.last;
        let end_time_s = end.map_or(0.0, |s| s.t_s);
        let settle = |k: usize| match self.last_violation_s[k] {
            None => Some(0.0),
            Some(t) if t >= end_time_s => None,
            Some(_) if self.located => self.settle_crossings[k].below_from_s(self.dt_s, true),
            Some(t) => Some(t + self.dt_s),
        };
        let wheels = (0..4)
            .map(|i| WheelMetrics {
                wheel: i + 1,
                name: WHEEL_NAMES[i].to_string(),
                peak_abs_applied_n: self.peak_applied[i].0,
                peak_time_s: self.peak_applied[i].1,
                peak_abs_command_n: self.peak_command[i],
                saturated_s: if self.located {
                    self.saturated_located_s[i]
                } else {
                    self.saturated_steps[i] as f64 * self.dt_s
                },
                limit_n: end.map_or(f64::NAN, |s| s.limits_n[i]),
            })
            .collect();
        let to_array = |v: Option<[f64; 7]>| v.unwrap_or([f64::NAN; 7]);
        Metrics {
            end_time_s,
            states: self.states,
            settle_time_s: SettleTimes {
                x_5cm: settle(0),
                x_1cm: settle(1),
                y_5cm: settle(2),
                y_1cm: settle(3),
                phi_0_01rad: settle(4),
            },
            max_abs_phi_error_rad: self.max_phi_error.0,
            max_abs_phi_error_time_s: self.max_phi_error.1,
            wheels,
            final_errors: FinalErrors {
                x_m: end.map_or(f64::NAN, |s| s.pose_error.x),
                y_m: end.map_or(f64::NAN, |s| s.pose_error.y),
                phi_rad: end.map_or(f64::NAN, |s| s.pose_error.z),
            },
            theta_hat_final: to_array(end.map(|s| s.theta_hat.into())),
            theta_true: to_array(end.map(|s| s.theta.into())),
            lyapunov: LyapunovMetrics {
                initial: self.lyapunov_initial,
                r#final: end.map_or(f64::NAN, |s| s.lyapunov),
                max_step_increase: self.max_increase.0,
                max_step_increase_time_s: self.max_increase.1,
                max_step_increase_unsaturated: self.max_increase_unsaturated,
            },
            events: self
                .events
                .iter()
                .zip(&self.recovery_crossings)
                .filter(|((at, _, _), _)| *at <= end_time_s)
                .map(|((at, label, last), crossing)| EventMetrics {
                    at_s: *at,
                    label: label.clone(),
                    recovery_s: match last {
                        None => Some(0.0),
                        Some(t) if *t >= end_time_s => None,
                        Some(_) if self.located => crossing
                            .below_from_s(self.dt_s, true)
                            .map(|below| below - at),
                        Some(t) => Some(t + self.dt_s - at),
                    },
                })
                .collect(),
            feasibility: FeasibilityMetrics {
                peak_rho: self.peak_rho.0,
                peak_rho_time_s: self.peak_rho.1,
                infeasible_s: if self.located {
                    self.infeasible_located_s
                } else {
                    self.infeasible_steps as f64 * self.dt_s
                },
            },
            information: InformationMetrics {
                window_s: INFORMATION_WINDOW_S,
                min: self.info_min,
                r#final: end.map_or(f64::NAN, |s| s.info_min),
            },
        }
    }
}
