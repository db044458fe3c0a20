//! What the viewer must say about the run without being asked: that the scenario has ended, or that the
//! robot is lost (diverged, far off its path, estimates beyond any physical size).

use mecanum_core::sim::Snapshot;
use mecanum_scene::plot_spec::{THETA_UNITS, theta_hat_name};

/// How far from its desired position the robot may be before it counts as lost, m.
pub const LOST_DISTANCE_M: f64 = 10.0;
/// Estimates beyond this many times the largest true parameter (or 10³ in its unit, whichever is larger)
/// are beyond any physical size.
pub const RUNAWAY_FACTOR: f64 = 100.0;

/// A notice over the scene.
#[derive(Debug, Clone, PartialEq)]
pub enum Notice {
    /// Playing stopped at the scenario's end.
    Ended {
        /// The scenario's duration, s.
        duration_s: f64,
    },
    /// The robot is lost; the text says how.
    Lost(String),
}

/// Why the robot at `snapshot` counts as lost, if it does (`diverged` is the simulation's own divergence
/// message).
pub fn lost(snapshot: &Snapshot, diverged: Option<String>) -> Option<String> {
    if let Some(why) = diverged {
        return Some(format!("The simulation diverged: {why}."));
    }
    let off_m = snapshot.pose_error.x.hypot(snapshot.pose_error.y);
    if !off_m.is_finite() || off_m > LOST_DISTANCE_M {
        return Some(format!(
            "The robot is {} from where it should be: it has left its path (friction or gains too low to \
             hold it on the slope?).",
            mecanum_scene::axis::with_unit(off_m, "m")
        ));
    }
    let largest = snapshot.theta.iter().fold(0.0_f64, |a, t| a.max(t.abs()));
    let bound = (RUNAWAY_FACTOR * largest).max(1e3);
    let runaway = snapshot
        .theta_hat
        .iter()
        .enumerate()
        .find(|(_, v)| !v.is_finite() || v.abs() > bound);
    runaway.map(|(j, v)| {
        format!(
            "{} = {}: the estimates have run away (beyond {RUNAWAY_FACTOR}× the largest true parameter; \
             adaptation wind-up?).",
            theta_hat_name(j),
            mecanum_scene::axis::with_unit(*v, THETA_UNITS[j])
        )
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn snapshot() -> Snapshot {
        let scenario =
            mecanum_core::scenario::Scenario::load("paper-slope", &[]).expect("scenario");
        mecanum_core::sim::Simulation::new(scenario.config)
            .expect("sim")
            .snapshot()
    }

    #[test]
    fn a_robot_on_its_path_with_sane_estimates_is_not_lost() {
        assert_eq!(lost(&snapshot(), None), None);
    }

    #[test]
    fn far_off_path_runaway_estimates_and_divergence_are_said() {
        let mut s = snapshot();
        s.pose_error.x = 700.0;
        assert!(lost(&s, None).is_some_and(|w| w.contains("700 m from where it should be")));
        let mut s = snapshot();
        s.theta_hat[0] = 5e7;
        let why = lost(&s, None).expect("runaway");
        assert!(why.starts_with("θ\u{302}₁ = 50×10⁶ kg"), "{why}");
        assert!(lost(&snapshot(), Some("x is NaN".into())).is_some_and(|w| w.contains("x is NaN")));
    }
}
