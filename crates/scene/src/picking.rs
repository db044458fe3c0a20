//! What the pointer can name in the 3D scene: each part's anchor point (world m) with its name and value,
//! from the same snapshot, plant and constants the scene is built from. The viewer projects these with the
//! frame's camera and names the one under the pointer.

use super::scene::{
    EventMark, SceneOptions, WHEEL_FORCE_SIGNS, cog_marker_height_m, deck_top_m, world_from_body,
    world_from_plane,
};
use glam::{Vec2, Vec3};
use mecanum_core::sim::params::WHEEL_POSITION_SIGNS;
use mecanum_core::sim::{CogEstimate, PlantParams, Snapshot};

/// A part of the scene that can be named.
#[derive(Debug, Clone, PartialEq)]
pub struct PickTarget {
    /// Where it is drawn, world m.
    pub world_m: Vec3,
    /// What it is.
    pub name: String,
    /// Its value, with units.
    pub detail: String,
}

/// The nameable parts of the robot at `s` on `plant`, with the events so far.
pub fn targets(
    s: &Snapshot,
    plant: &PlantParams,
    options: SceneOptions,
    events: &[EventMark],
) -> Vec<PickTarget> {
    let body_m = world_from_body(plant.slope_rad, [s.pose.x, s.pose.y, s.pose.z]);
    let mut list = Vec::new();
    for (i, (sx, sy)) in WHEEL_POSITION_SIGNS.iter().enumerate() {
        let force = s.applied_n[i];
        let limit = s.limits_n[i];
        let length = (force.abs() as f32 / options.force_scale_n_per_m).max(0.09);
        let dir = Vec3::new(WHEEL_FORCE_SIGNS[i], 1.0, 0.0) / std::f32::consts::SQRT_2
            * (force.signum() as f32);
        let contact = Vec3::new(
            (*sx * plant.half_width_m) as f32,
            (*sy * plant.half_length_m) as f32,
            0.035,
        );
        list.push(PickTarget {
            world_m: body_m.transform_point3(contact + dir * (0.5 * length)),
            name: format!(
                "wheel {} force u_s{}",
                i + 1,
                crate::plot_spec::subscript(i + 1)
            ),
            detail: format!(
                "{} of its friction limit μN = {}: {:.0} % used",
                crate::axis::with_unit(force, "N"),
                crate::axis::with_unit(limit, "N"),
                100.0 * (force.abs() / limit).min(9.99)
            ),
        });
    }
    let [x_g, y_g] = plant.cog_m;
    let h = cog_marker_height_m(plant);
    list.push(PickTarget {
        world_m: body_m.transform_point3(Vec3::new(x_g as f32, y_g as f32, h)),
        name: "true CoG".to_owned(),
        detail: format!("(x_g, y_g) = ({x_g:+.3}, {y_g:+.3}) m, body frame"),
    });
    let estimate = s.cog_estimate(plant.half_width_m, plant.half_length_m);
    let estimate_at = match estimate {
        CogEstimate::Shown([x, y]) => Vec3::new(x as f32, y as f32, h),
        // No rings are drawn: the explanation hangs above the deck's centre.
        CogEstimate::OffChassis(_) | CogEstimate::Undefined(_) => {
            Vec3::new(0.0, 0.0, deck_top_m(plant) + 0.1)
        }
    };
    list.push(PickTarget {
        world_m: body_m.transform_point3(estimate_at),
        name: "CoG implied by θ\u{302} (rings)".to_owned(),
        detail: estimate.describe(s.theta_hat[0]),
    });
    list.push(PickTarget {
        world_m: body_m.transform_point3(Vec3::new(0.0, 0.0, deck_top_m(plant))),
        name: "robot".to_owned(),
        detail: format!(
            "(x, y) = ({:.2}, {:.2}) m, φ = {:.3} rad; error ({:+.3}, {:+.3}) m",
            s.pose.x, s.pose.y, s.pose.z, s.pose_error.x, s.pose_error.y
        ),
    });
    let ghost_m = world_from_body(
        plant.slope_rad,
        [s.desired.pose.x, s.desired.pose.y, s.desired.pose.z],
    );
    list.push(PickTarget {
        world_m: ghost_m.transform_point3(Vec3::new(0.0, 0.0, deck_top_m(plant))),
        name: "desired pose q_d (translucent)".to_owned(),
        detail: format!(
            "(x_d, y_d) = ({:.2}, {:.2}) m, φ_d = {:.3} rad",
            s.desired.pose.x, s.desired.pose.y, s.desired.pose.z
        ),
    });
    let plane_m = world_from_plane(plant.slope_rad);
    // The pins drawn: the last few fired.
    let fired = events.partition_point(|e| e.t_s <= s.t_s);
    for e in &events[fired.saturating_sub(crate::scene::PINS_SHOWN)..fired] {
        let up = plane_m.transform_vector3(Vec3::Z);
        list.push(PickTarget {
            world_m: plane_m.transform_point3(e.at_m.extend(0.0)) + up * 0.55,
            name: format!("event: {}", e.name),
            detail: match e.impulse_ns {
                Some(p) => format!("at {:.2} s, a push of {:.1} N·s", e.t_s, p.length()),
                None => format!("at {:.2} s", e.t_s),
            },
        });
    }
    list
}

/// The target nearest `point` among those `project` places within `radius` of it.
pub fn nearest(
    targets: &[PickTarget],
    point: Vec2,
    radius: f32,
    project: impl Fn(Vec3) -> Option<Vec2>,
) -> Option<&PickTarget> {
    targets
        .iter()
        .filter_map(|t| project(t.world_m).map(|p| (t, p.distance(point))))
        .filter(|(_, d)| *d <= radius)
        .min_by(|a, b| a.1.total_cmp(&b.1))
        .map(|(t, _)| t)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn snapshot() -> (Snapshot, PlantParams) {
        let scenario =
            mecanum_core::scenario::Scenario::load("paper-slope", &[]).expect("scenario");
        let mut sim = mecanum_core::sim::Simulation::new(scenario.config).expect("sim");
        for _ in 0..500 {
            sim.step().expect("step");
        }
        (sim.snapshot(), sim.model().params().clone())
    }

    #[test]
    fn of_many_events_the_pins_drawn_are_the_ones_named() {
        let (s, plant) = snapshot();
        let marks: Vec<EventMark> = (0..1000)
            .map(|k| EventMark {
                t_s: f64::from(k) * 0.0004,
                at_m: glam::Vec2::ZERO,
                name: format!("push {k}"),
                impulse_ns: None,
            })
            .collect();
        let list = targets(&s, &plant, SceneOptions::default(), &marks);
        let events: Vec<&str> = list
            .iter()
            .filter_map(|t| t.name.strip_prefix("event: "))
            .collect();
        // 0.5 s: the 1,000 marks up to 0.3996 s fired; the last 50 of them are drawn and named.
        assert_eq!(events.len(), crate::scene::PINS_SHOWN);
        assert_eq!(events.last(), Some(&"push 999"));
        assert_eq!(events[0], "push 950");
    }

    #[test]
    fn every_wheel_the_cogs_and_both_poses_are_named_with_their_values() {
        let (s, plant) = snapshot();
        let list = targets(&s, &plant, SceneOptions::default(), &[]);
        let names: Vec<&str> = list.iter().map(|t| t.name.as_str()).collect();
        for wheel in 1..=4 {
            assert!(
                names
                    .iter()
                    .any(|n| n.starts_with(&format!("wheel {wheel} force"))),
                "{names:?}"
            );
        }
        assert!(names.contains(&"true CoG") && names.contains(&"robot"));
        let wheel = &list[0];
        assert!(
            wheel.detail.contains("μN") && wheel.detail.contains('%'),
            "{}",
            wheel.detail
        );
        let cog = list.iter().find(|t| t.name == "true CoG").expect("cog");
        assert_eq!(cog.detail, "(x_g, y_g) = (+0.100, +0.100) m, body frame");
    }

    #[test]
    fn the_nearest_target_within_the_radius_is_picked() {
        let (s, plant) = snapshot();
        let list = targets(&s, &plant, SceneOptions::default(), &[]);
        // A projection that keeps x and y: the pointer at the true CoG's point names it.
        let flat = |w: Vec3| Some(Vec2::new(w.x * 100.0, w.y * 100.0));
        let cog = list.iter().find(|t| t.name == "true CoG").expect("cog");
        let at = flat(cog.world_m).expect("projected");
        let picked = nearest(&list, at + Vec2::new(1.0, 0.0), 5.0, flat).expect("picked");
        assert!(
            picked.world_m.distance(cog.world_m) < 0.02,
            "picked {}",
            picked.name
        );
        assert!(nearest(&list, at + Vec2::new(1e4, 0.0), 5.0, flat).is_none());
    }
}
