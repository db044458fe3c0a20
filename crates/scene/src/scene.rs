//! Turns a simulation [`Snapshot`] into what the renderer draws: world-space triangles, a camera, a light.
//!
//! This module knows the robot's geometry (from [`PlantParams`]) and how to show forces and estimates; it knows
//! nothing of control or of wgpu.

use super::camera::Camera;
use super::mesh::{Material, MeshBuilder, srgb};
use glam::{Mat4, Vec2, Vec3};
use mecanum_core::sim::params::WHEEL_POSITION_SIGNS;
use mecanum_core::sim::{CogEstimate, PlantParams, Snapshot};
use std::collections::VecDeque;

/// Size of the square shadow map, texels: the scene's shadow region is drawn at this resolution.
pub const SHADOW_MAP_SIZE: u32 = 1024;

/// Wheel force directions in the body frame: wheel i pushes along (b_i, 1)/√2 (docs/MODEL.md).
pub const WHEEL_FORCE_SIGNS: [f32; 4] = [-1.0, 1.0, -1.0, 1.0];

/// Drawing options.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SceneOptions {
    /// Force arrow scale, N per metre of arrow (shared by all four wheels). The default, 27 N/m, draws the
    /// largest steady-state wheel force of `paper-slope` (13.5 N) half a metre long.
    pub force_scale_n_per_m: f32,
    /// Draw the downhill gravity component m·g·sin α as an arrow at the CoG.
    pub show_gravity: bool,
    /// Draw the second robot's force arrows too.
    pub compare_arrows: bool,
    /// Most trail points kept (one per 2 cm travelled).
    pub trail_max_points: usize,
}

/// The default force arrow scale, N per metre.
pub const DEFAULT_FORCE_SCALE_N_PER_M: f32 = 27.0;

impl Default for SceneOptions {
    fn default() -> Self {
        Self {
            force_scale_n_per_m: DEFAULT_FORCE_SCALE_N_PER_M,
            show_gravity: false,
            compare_arrows: true,
            trail_max_points: 4000,
        }
    }
}

/// Fraction of a surface's colour lit by ambient light alone (in shadow, or facing away from the light).
pub const AMBIENT: f32 = 0.38;

/// What the scene remembers between frames: the travelled trail and the wheels' spin angles.
#[derive(Debug, Clone, Default)]
pub struct SceneHistory {
    /// Trail points with the time each was recorded, s.
    trail: VecDeque<(f64, Vec2)>,
    wheel_angle_rad: [f64; 4],
    last_t_s: Option<f64>,
}

impl SceneHistory {
    /// Records one simulation state (call it at every step, or at least every frame): integrates the wheel
    /// spin v_i / r and extends the trail.
    pub fn record(&mut self, snapshot: &Snapshot, wheel_radius_m: f64, max_points: usize) {
        if let Some(last) = self.last_t_s {
            let dt = snapshot.t_s - last;
            for (angle, speed) in self
                .wheel_angle_rad
                .iter_mut()
                .zip(snapshot.wheel_speed_m_s.iter())
            {
                *angle = (*angle + speed / wheel_radius_m * dt) % std::f64::consts::TAU;
            }
        }
        self.last_t_s = Some(snapshot.t_s);
        let p = Vec2::new(snapshot.pose.x as f32, snapshot.pose.y as f32);
        if self
            .trail
            .back()
            .is_none_or(|(_, last)| last.distance(p) > 0.02)
        {
            self.trail.push_back((snapshot.t_s, p));
            while self.trail.len() > max_points.max(2) {
                self.trail.pop_front();
            }
        }
    }

    /// Spin angle of each wheel, rad.
    pub fn wheel_angles_rad(&self) -> [f64; 4] {
        self.wheel_angle_rad
    }

    /// Trail points in plane coordinates, oldest first, up to time `until_s` (a scrubbed timeline shows the
    /// trail as it was then).
    pub fn trail(&self, until_s: f64) -> impl Iterator<Item = &Vec2> {
        self.trail
            .iter()
            .take_while(move |(t, _)| *t <= until_s)
            .map(|(_, p)| p)
    }

    /// The trail from the last point at or before `t_s` on (plane m).
    pub fn trail_from(&self, t_s: f64) -> impl Iterator<Item = Vec2> + '_ {
        let first = self
            .trail
            .partition_point(|(t, _)| *t <= t_s)
            .saturating_sub(1);
        self.trail.iter().skip(first).map(|(_, p)| *p)
    }

    /// Forgets everything after `t_s` (the timeline continues from an earlier moment).
    pub fn truncate_after(&mut self, t_s: f64) {
        while self.trail.back().is_some_and(|(t, _)| *t > t_s) {
            self.trail.pop_back();
        }
        self.last_t_s = self.last_t_s.map(|t| t.min(t_s));
    }
}

/// The rectangle of the slope plane that is drawn, in plane coordinates (m).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PlaneExtent {
    /// Lower corner (x, y).
    pub min: Vec2,
    /// Upper corner.
    pub max: Vec2,
}

impl PlaneExtent {
    /// Covers `points` with `margin_m` on every side, rounded out to whole metres.
    pub fn covering(points: impl IntoIterator<Item = Vec2>, margin_m: f32) -> Self {
        let (mut min, mut max) = (Vec2::splat(f32::INFINITY), Vec2::splat(f32::NEG_INFINITY));
        for p in points {
            if p.is_finite() {
                min = min.min(p);
                max = max.max(p);
            }
        }
        if !min.is_finite() {
            (min, max) = (Vec2::ZERO, Vec2::ZERO);
        }
        Self {
            min: (min - Vec2::splat(margin_m)).floor(),
            max: (max + Vec2::splat(margin_m)).ceil(),
        }
    }
}

/// Information for the HUD overlay.
#[derive(Debug, Clone, PartialEq)]
pub struct HudInfo {
    /// Simulated time, s.
    pub t_s: f64,
    /// Slope α, rad.
    pub slope_rad: f64,
    /// True CoG (x_g, y_g), m.
    pub cog_m: [f64; 2],
    /// What θ̂ says of the CoG.
    pub estimated_cog: CogEstimate,
    /// θ̂1, the controller's estimate of the mass, kg.
    pub mass_estimate_kg: f64,
    /// Tracking errors (x, y, φ) in m, m, rad.
    pub errors: [f64; 3],
    /// Arrow scale, N per metre.
    pub force_scale_n_per_m: f32,
    /// Wheel utilisation |u_s,i|/(μN_i).
    pub utilisation: [f64; 4],
    /// Feasibility ρ of the commanded wrench (> 1: no wheel forces within friction give it).
    pub rho: f64,
    /// The second robot: its label and tracking errors.
    pub compare: Option<(String, [f64; 3])>,
    /// The last event that fired: its name and time, s.
    pub last_event: Option<(String, f64)>,
}

/// Text drawn over the scene at a point of the world (by the HUD, or the viewer).
#[derive(Debug, Clone, PartialEq)]
pub struct SceneLabel {
    /// Where, world m.
    pub world_m: Vec3,
    /// What it says.
    pub text: String,
    /// Its colour, sRGB bytes.
    pub color: [u8; 3],
}

/// Everything one frame draws.
#[derive(Debug, Clone, PartialEq)]
pub struct FrameScene {
    /// The camera.
    pub camera: Camera,
    /// Direction the light travels (towards the scene), world, unit.
    pub light_direction: Vec3,
    /// Centre of the region the shadow map covers, world m.
    pub shadow_center: Vec3,
    /// Half size of that region, m.
    pub shadow_half_extent_m: f32,
    /// The part of the slope plane, with its grid, that the robot's shadow can reach (shadow-mapped).
    pub plane: MeshBuilder,
    /// The rest of the slope plane, which no shadow reaches: drawn without shadow-map lookups, which the
    /// software rasterisers pay for per pixel.
    pub plane_unshadowed: MeshBuilder,
    /// Flat marks on the plane: path, trail, uphill arrow, force arrows' ticks.
    pub overlay: MeshBuilder,
    /// The robot, its markers and arrows (cast shadows).
    pub robot: MeshBuilder,
    /// The translucent ghost at the desired pose.
    pub ghost: MeshBuilder,
    /// Background colour (linear RGBA).
    pub clear_color: [f64; 4],
    /// Text for the HUD.
    pub hud: HudInfo,
    /// Text at points of the world: α, uphill, the second robot's name.
    pub labels: Vec<SceneLabel>,
}

/// The inputs of one frame.
#[derive(Debug, Clone, Copy)]
pub struct FrameInput<'a> {
    /// The simulation state.
    pub snapshot: &'a Snapshot,
    /// The plant's geometry, CoG, slope, friction.
    pub plant: &'a PlantParams,
    /// Trail and wheel angles.
    pub history: &'a SceneHistory,
    /// The reference path over the whole run, plane coordinates.
    pub reference_path: &'a [Vec2],
    /// The drawn part of the plane.
    pub extent: PlaneExtent,
    /// Options.
    pub options: SceneOptions,
    /// The camera for this frame.
    pub camera: Camera,
    /// A second robot drawn beside the first, translucent.
    pub second: Option<SecondRobot<'a>>,
    /// The trail of a run abandoned by "continue from here" (plane m; empty when none), drawn faint.
    pub branch: &'a [Vec2],
    /// The events so far, oldest first (those after the snapshot's time are not drawn).
    pub events: &'a [EventMark],
    /// The last event that fired: its name and time, s.
    pub last_event: Option<(&'a str, f64)>,
}

/// Where an event fired: drawn as a pin on the path, and a push as an arrow at the robot for a second.
#[derive(Debug, Clone, PartialEq)]
pub struct EventMark {
    /// When it fired, simulated s.
    pub t_s: f64,
    /// Where the robot was, plane m.
    pub at_m: Vec2,
    /// Its name.
    pub name: String,
    /// A push's linear impulse in plane coordinates, N·s (none for other events).
    pub impulse_ns: Option<Vec2>,
}

/// How long a push's arrow shows after it, simulated s.
pub const PUSH_SHOWN_S: f64 = 1.0;
/// A push arrow's length per N·s of impulse, m (clamped to 0.4–2.5 m).
pub const PUSH_M_PER_NS: f32 = 0.06;

/// The second robot of a comparison.
#[derive(Debug, Clone, Copy)]
pub struct SecondRobot<'a> {
    /// Its state.
    pub snapshot: &'a Snapshot,
    /// Its plant.
    pub plant: &'a PlantParams,
    /// Its trail and wheel angles.
    pub history: &'a SceneHistory,
    /// Its name.
    pub label: &'a str,
}

/// world ← plane: the slope plane tilted by α about world X (+Y climbs, plane normal (0, −sin α, cos α)).
pub fn world_from_plane(slope_rad: f64) -> Mat4 {
    Mat4::from_rotation_x(slope_rad as f32)
}

/// world ← body for a pose (x, y, φ) on the plane.
pub fn world_from_body(slope_rad: f64, pose: [f64; 3]) -> Mat4 {
    world_from_plane(slope_rad)
        * Mat4::from_translation(Vec3::new(pose[0] as f32, pose[1] as f32, 0.0))
        * Mat4::from_rotation_z(pose[2] as f32)
}

/// Height of the deck's top surface above the plane, m.
pub fn deck_top_m(plant: &PlantParams) -> f32 {
    2.0 * plant.wheel_radius_m as f32 + 0.06
}

/// Height of the CoG marker's centre above the plane, m.
pub fn cog_marker_height_m(plant: &PlantParams) -> f32 {
    deck_top_m(plant) + 0.14
}

/// Arrow colour for a utilisation |u_s|/(μN): green at 0, amber near 0.6, red at saturation (linear RGBA).
pub fn utilisation_color(utilisation: f64) -> [f32; 4] {
    let [r, g, b] = utilisation_srgb(utilisation);
    srgb(r, g, b, 1.0)
}

/// [`utilisation_color`] as 8-bit sRGB (what recordings and plots use).
pub fn utilisation_srgb(utilisation: f64) -> [u8; 3] {
    let u = utilisation.clamp(0.0, 1.0) as f32;
    let (g, a, r) = (
        [40.0, 175.0, 60.0],
        [240.0, 165.0, 20.0],
        [225.0, 30.0, 30.0],
    );
    let mix = |p: [f32; 3], q: [f32; 3], s: f32| [0, 1, 2].map(|i| p[i] + (q[i] - p[i]) * s);
    let c = if u < 0.6 {
        mix(g, a, u / 0.6)
    } else {
        mix(a, r, ((u - 0.6) / 0.4).min(1.0))
    };
    c.map(|v| v as u8)
}

const PLANE_COLOR: (u8, u8, u8) = (214, 218, 222);
pub const DECK_COLOR: (u8, u8, u8) = (58, 68, 84);
const HUB_COLOR: (u8, u8, u8) = (45, 45, 50);
const ROLLER_COLORS: [(u8, u8, u8); 2] = [(150, 150, 158), (96, 96, 104)];
pub const REFERENCE_COLOR: (u8, u8, u8) = (60, 105, 205);
pub const TRAIL_COLOR: (u8, u8, u8) = (235, 120, 25);
/// The abandoned branch's trail: the trail's orange, faded toward the plane.
pub const BRANCH_COLOR: (u8, u8, u8) = (232, 190, 150);
pub const UPHILL_COLOR: (u8, u8, u8) = (40, 120, 60);
pub const GHOST_COLOR: (u8, u8, u8) = (80, 175, 235);
pub const GRAVITY_COLOR: (u8, u8, u8) = (145, 60, 200);
pub const COG_YELLOW: (u8, u8, u8) = (250, 200, 0);
/// Most event pins drawn (the latest): a scenario's hundreds of events cost no more per frame than these.
pub const PINS_SHOWN: usize = 50;

/// The pins where events fired.
pub const EVENT_COLOR: (u8, u8, u8) = (150, 30, 40);
/// A push's arrow.
pub const PUSH_COLOR: (u8, u8, u8) = (220, 40, 90);
/// The second robot of a comparison: a colour no other part of the scene uses.
pub const COMPARE_COLOR: (u8, u8, u8) = (200, 70, 170);
const FLOOR_COLOR: (u8, u8, u8) = (176, 186, 170);
const RAMP_SIDE_COLOR: (u8, u8, u8) = (168, 150, 128);
pub const MARK_COLOR: (u8, u8, u8) = (40, 40, 48);
/// How thick the ramp is at its low edge, m.
const RAMP_THICKNESS_M: f32 = 0.12;
/// How far the floor reaches beyond the ramp, m.
const FLOOR_MARGIN_M: f32 = 12.0;

fn rgb(c: (u8, u8, u8)) -> [f32; 4] {
    srgb(c.0, c.1, c.2, 1.0)
}

/// The quartered black-and-yellow centre-of-mass pattern, by octant of a local direction.
fn quartered(d: Vec3) -> [f32; 4] {
    if (d.x >= 0.0) ^ (d.y >= 0.0) ^ (d.z >= 0.0) {
        rgb((15, 15, 15))
    } else {
        rgb(COG_YELLOW)
    }
}

impl FrameScene {
    /// Builds the frame.
    pub fn build(input: &FrameInput<'_>) -> Self {
        let s = input.snapshot;
        let plant = input.plant;
        let alpha = plant.slope_rad;
        let plane_m = world_from_plane(alpha);
        let up = plane_m.transform_vector3(Vec3::Z);
        let on_plane = |p: Vec2, h: f32| plane_m.transform_point3(p.extend(h));
        let mut scene = FrameScene {
            camera: input.camera,
            light_direction: Vec3::new(0.55, -0.45, -0.75).normalize(),
            shadow_center: on_plane(Vec2::new(s.pose.x as f32, s.pose.y as f32), 0.0),
            shadow_half_extent_m: 3.0 + plant.half_length_m.max(plant.half_width_m) as f32,
            plane: MeshBuilder::default(),
            plane_unshadowed: MeshBuilder::default(),
            overlay: MeshBuilder::default(),
            robot: MeshBuilder::default(),
            ghost: MeshBuilder::default(),
            clear_color: [0.60, 0.70, 0.82, 1.0],
            hud: HudInfo {
                t_s: s.t_s,
                slope_rad: alpha,
                cog_m: plant.cog_m,
                estimated_cog: s.cog_estimate(plant.half_width_m, plant.half_length_m),
                mass_estimate_kg: s.theta_hat[0],
                errors: [s.pose_error.x, s.pose_error.y, s.pose_error.z],
                force_scale_n_per_m: input.options.force_scale_n_per_m,
                utilisation: [0, 1, 2, 3].map(|i| (s.applied_n[i].abs() / s.limits_n[i]).min(1.0)),
                rho: s.rho,
                compare: input.second.map(|r| {
                    let e = r.snapshot.pose_error;
                    (r.label.to_string(), [e.x, e.y, e.z])
                }),
                last_event: input.last_event.map(|(name, t)| (name.to_string(), t)),
            },
            labels: Vec::new(),
        };
        scene.build_plane_marks(input, &plane_m, up);
        let body_m = world_from_body(alpha, [s.pose.x, s.pose.y, s.pose.z]);
        let spin = input.history.wheel_angles_rad();
        robot_geometry(&mut scene.robot, &body_m, plant, Some(spin), Look::Solid);
        scene.build_markers(input, &body_m);
        scene.build_arrows(s, plant, input.options, &body_m, Layer::Robot);
        if let Some(second) = input.second {
            scene.build_second(input, &second);
        }
        // The ghost floats 1 cm higher and 2 % larger, so that when tracking is tight it tints the robot
        // instead of z-fighting with it.
        let ghost_m = world_from_body(
            alpha,
            [s.desired.pose.x, s.desired.pose.y, s.desired.pose.z],
        ) * Mat4::from_translation(Vec3::new(0.0, 0.0, 0.01))
            * Mat4::from_scale(Vec3::splat(1.02));
        robot_geometry(
            &mut scene.ghost,
            &ghost_m,
            plant,
            None,
            Look::Translucent(GHOST_COLOR, 0.28),
        );
        scene.build_plane_quads(input.extent, &plane_m, up);
        scene.build_terrain(input.extent, alpha);
        scene.build_slope_angle(Vec2::new(s.pose.x as f32, s.pose.y as f32), alpha);
        scene.build_events(input, &plane_m, up);
        scene
    }

    /// A pin on the path where each of the last [`PINS_SHOWN`] events fired (the last four named), and a
    /// push's arrow at the robot, sized by its impulse and labelled in N·s, for [`PUSH_SHOWN_S`] after it.
    fn build_events(&mut self, input: &FrameInput<'_>, plane_m: &Mat4, up: Vec3) {
        let now = input.snapshot.t_s;
        let fired = input.events.partition_point(|e| e.t_s <= now);
        let shown: Vec<&EventMark> = input.events[fired.saturating_sub(PINS_SHOWN)..fired]
            .iter()
            .collect();
        let push = shown
            .iter()
            .rev()
            .find_map(|e| e.impulse_ns.map(|p| (*e, p)))
            .filter(|(e, p)| now - e.t_s < PUSH_SHOWN_S && p.length() > 0.0);
        let color = rgb(EVENT_COLOR);
        for (k, mark) in shown.iter().enumerate() {
            let foot = plane_m.transform_point3(mark.at_m.extend(0.0));
            let top = foot + up * 0.55;
            self.robot
                .cylinder(&Mat4::IDENTITY, foot, top, 0.012, 6, color, Material::Lit);
            self.robot
                .sphere(&Mat4::IDENTITY, top, 0.05, 8, |_| color, Material::Lit);
            // The last four are named; a push whose arrow shows is named by the arrow instead.
            let arrow_shown = push.is_some_and(|(e, _)| std::ptr::eq(e, *mark));
            if k + 4 >= shown.len() && !arrow_shown {
                self.labels.push(SceneLabel {
                    world_m: top + up * 0.2,
                    text: format!("{} @ {:.2} s", mark.name, mark.t_s),
                    color: [EVENT_COLOR.0, EVENT_COLOR.1, EVENT_COLOR.2],
                });
            }
        }
        if let Some((_, p)) = push {
            let s = input.snapshot;
            let robot = Vec2::new(s.pose.x as f32, s.pose.y as f32);
            let dir_plane = p.normalize();
            let length = (p.length() * PUSH_M_PER_NS).clamp(0.4, 2.5);
            let height = deck_top_m(input.plant) + 0.15;
            // The arrow ends at the robot's centre, coming from where the push came from.
            let tip = plane_m.transform_point3(robot.extend(height));
            let dir = plane_m.transform_vector3(dir_plane.extend(0.0));
            let start = tip - dir * length;
            arrow(
                &mut self.robot,
                &Mat4::IDENTITY,
                start,
                dir,
                length,
                ARROW_RADIUS_M * 1.6,
                rgb(PUSH_COLOR),
            );
            self.labels.push(SceneLabel {
                world_m: start - dir * 0.25 + up * 0.15,
                text: format!("push {:.1} N·s", p.length()),
                color: [PUSH_COLOR.0, PUSH_COLOR.1, PUSH_COLOR.2],
            });
        }
    }

    /// The second robot: translucent in its own colour, with its trail, its arrows (optional) and its name.
    fn build_second(&mut self, input: &FrameInput<'_>, second: &SecondRobot<'_>) {
        let s = second.snapshot;
        let alpha = second.plant.slope_rad;
        let plane_m = world_from_plane(alpha);
        let up = plane_m.transform_vector3(Vec3::Z);
        // 5 mm higher and 1 % larger than the first, so that where the two coincide it tints, not flickers.
        let body_m = world_from_body(alpha, [s.pose.x, s.pose.y, s.pose.z])
            * Mat4::from_translation(Vec3::new(0.0, 0.0, 0.005))
            * Mat4::from_scale(Vec3::splat(1.01));
        robot_geometry(
            &mut self.ghost,
            &body_m,
            second.plant,
            Some(second.history.wheel_angles_rad()),
            Look::Translucent(COMPARE_COLOR, 0.5),
        );
        let trail: Vec<Vec3> = second
            .history
            .trail(s.t_s)
            .map(|p| plane_m.transform_point3(p.extend(0.007)))
            .collect();
        self.overlay.ribbon(&trail, up, 0.03, rgb(COMPARE_COLOR));
        if input.options.compare_arrows {
            self.build_arrows(s, second.plant, input.options, &body_m, Layer::Ghost);
        }
        let above = body_m.transform_point3(Vec3::new(0.0, 0.0, deck_top_m(second.plant) + 0.45));
        self.labels.push(SceneLabel {
            world_m: above,
            text: second.label.to_string(),
            color: [COMPARE_COLOR.0, COMPARE_COLOR.1, COMPARE_COLOR.2],
        });
    }

    /// The angle α beside the robot, as a textbook draws it: from a point of the ramp a little uphill of the
    /// robot and towards +X, a horizontal line and the ramp's own line downhill, with an arc between them.
    fn build_slope_angle(&mut self, robot: Vec2, slope_rad: f64) {
        if slope_rad == 0.0 {
            return;
        }
        let plane_m = world_from_plane(slope_rad);
        // Far enough to the side that neither its lines nor its arc cross the robot (half-width 0.4 m).
        let apex_plane = robot + Vec2::new(2.2, 1.0 * slope_rad.signum() as f32);
        let apex = plane_m.transform_point3(apex_plane.extend(0.01));
        let downhill = -(slope_rad.signum() as f32);
        let length = 2.2_f32;
        let along_ramp = plane_m.transform_vector3(Vec3::new(0.0, downhill, 0.0));
        let level = Vec3::new(0.0, downhill, 0.0);
        let color = rgb(MARK_COLOR);
        self.overlay
            .ribbon(&[apex, apex + level * length], Vec3::X, 0.03, color);
        self.overlay
            .ribbon(&[apex, apex + along_ramp * length], Vec3::X, 0.03, color);
        let radius = 1.6_f32;
        let arc: Vec<Vec3> = (0..=16)
            .map(|i| {
                let t = i as f32 / 16.0;
                (level * (1.0 - t) + along_ramp * t).normalize() * radius + apex
            })
            .collect();
        self.overlay.ribbon(&arc, Vec3::X, 0.03, color);
        let mid = (level + along_ramp).normalize();
        self.labels.push(SceneLabel {
            world_m: apex + mid * (radius + 0.3),
            text: format!("α = {:.1}°", slope_rad.to_degrees()),
            color: [MARK_COLOR.0, MARK_COLOR.1, MARK_COLOR.2],
        });
    }

    /// What makes the tilt read as a tilt: a horizontal floor with its own grid around the ramp, and the
    /// ramp's side walls down to the floor.
    fn build_terrain(&mut self, e: PlaneExtent, slope_rad: f64) {
        let plane_m = world_from_plane(slope_rad);
        let corners = [
            Vec2::new(e.min.x, e.min.y),
            Vec2::new(e.max.x, e.min.y),
            Vec2::new(e.max.x, e.max.y),
            Vec2::new(e.min.x, e.max.y),
        ]
        .map(|c| plane_m.transform_point3(c.extend(0.0)));
        let floor_z = corners.iter().map(|c| c.z).fold(f32::INFINITY, f32::min) - RAMP_THICKNESS_M;
        let eye = self.camera.eye;
        let light = self.light_direction;
        // Flat faces have one light factor each: lit on the CPU, drawn unlit (no shadow lookup per pixel).
        let lit = |normal: Vec3, centre: Vec3, color: (u8, u8, u8)| {
            let n = if normal.dot(eye - centre) < 0.0 {
                -normal
            } else {
                normal
            };
            let f = AMBIENT + (1.0 - AMBIENT) * n.dot(-light).max(0.0);
            let c = rgb(color);
            [c[0] * f, c[1] * f, c[2] * f, 1.0]
        };
        // The walls: each edge of the ramp's top down to the floor.
        for k in 0..4 {
            let (a, b) = (corners[k], corners[(k + 1) % 4]);
            let (a0, b0) = (Vec3::new(a.x, a.y, floor_z), Vec3::new(b.x, b.y, floor_z));
            let normal = (b - a).cross(Vec3::Z).normalize_or_zero();
            let color = lit(normal, (a + b) * 0.5, RAMP_SIDE_COLOR);
            self.overlay
                .quad(&Mat4::IDENTITY, [a0, b0, b, a], color, Material::Unlit);
        }
        // The floor: horizontal, its own 1 m grid offset by half a metre so that it never lines up with the
        // ramp's. The unshadowed-plane shader multiplies by the ramp's light factor, so the floor's colour is
        // given divided by it and times its own.
        let m = FLOOR_MARGIN_M;
        let (lo, hi) = (
            corners
                .iter()
                .fold(Vec2::splat(f32::INFINITY), |l, c| l.min(c.truncate()))
                - m,
            corners
                .iter()
                .fold(Vec2::splat(f32::NEG_INFINITY), |h, c| h.max(c.truncate()))
                + m,
        );
        let plane_up = plane_m.transform_vector3(Vec3::Z);
        let ramp_light = {
            let n = if plane_up.dot(eye) < 0.0 {
                -plane_up
            } else {
                plane_up
            };
            AMBIENT + (1.0 - AMBIENT) * n.dot(-light).max(0.0)
        };
        let floor_light = AMBIENT + (1.0 - AMBIENT) * Vec3::Z.dot(-light).max(0.0);
        let base = rgb(FLOOR_COLOR);
        let k = floor_light / ramp_light.max(1e-3);
        let floor_color = [base[0] * k, base[1] * k, base[2] * k, 1.0];
        let quad = [
            Vec3::new(lo.x, lo.y, floor_z),
            Vec3::new(hi.x, lo.y, floor_z),
            Vec3::new(hi.x, hi.y, floor_z),
            Vec3::new(lo.x, hi.y, floor_z),
        ];
        let uv = quad.map(|p| p.truncate() + Vec2::splat(1000.5));
        self.plane_unshadowed
            .plane_quad(quad, uv, Vec3::Z, floor_color);
    }

    /// The plane in pieces: the rectangle (plane coordinates) that the robot's shadow can fall on, and the
    /// pieces around it that no shadow reaches. Drawn as one quad, the shadow lookup would run for every visible
    /// pixel of the plane; here it runs for the pixels near the robot.
    fn build_plane_quads(&mut self, e: PlaneExtent, plane_m: &Mat4, up: Vec3) {
        let plane_from_world = plane_m.inverse();
        let light = self.light_direction;
        let (mut lo, mut hi) = (Vec2::splat(f32::INFINITY), Vec2::splat(f32::NEG_INFINITY));
        let mut cover = |p: Vec3| {
            let q = plane_from_world.transform_point3(p).truncate();
            lo = lo.min(q);
            hi = hi.max(q);
        };
        for v in &self.robot.vertices {
            let p = Vec3::from(v.position);
            cover(p);
            // Where the light through p meets the plane (the plane passes through the world origin).
            let along = up.dot(light);
            if along.abs() > 1e-3 {
                cover(p - light * (p.dot(up) / along));
            }
        }
        // A margin for the shadow map's texels, its 2×2 filter and depth bias.
        let margin = 4.0 * (2.0 * self.shadow_half_extent_m) / SHADOW_MAP_SIZE as f32;
        let lo = (lo - Vec2::splat(margin)).max(e.min);
        let hi = (hi + Vec2::splat(margin)).min(e.max);
        let quad = |mesh: &mut MeshBuilder, a: Vec2, b: Vec2| {
            if b.x > a.x && b.y > a.y {
                let corners = [
                    Vec2::new(a.x, a.y),
                    Vec2::new(b.x, a.y),
                    Vec2::new(b.x, b.y),
                    Vec2::new(a.x, b.y),
                ];
                let world = corners.map(|c| plane_m.transform_point3(c.extend(0.0)));
                mesh.plane_quad(world, corners, up, rgb(PLANE_COLOR));
            }
        };
        if !(lo.x < hi.x && lo.y < hi.y) {
            // The robot is off the drawn plane: no shadow on it.
            quad(&mut self.plane_unshadowed, e.min, e.max);
            return;
        }
        // A 3×3 grid whose centre cell is the shadow rectangle: neighbours share whole edges (no T-junctions,
        // so no cracks between the pieces).
        let xs = [e.min.x, lo.x, hi.x, e.max.x];
        let ys = [e.min.y, lo.y, hi.y, e.max.y];
        for i in 0..3 {
            for j in 0..3 {
                let (a, b) = (Vec2::new(xs[i], ys[j]), Vec2::new(xs[i + 1], ys[j + 1]));
                if (i, j) == (1, 1) {
                    quad(&mut self.plane, a, b);
                } else {
                    quad(&mut self.plane_unshadowed, a, b);
                }
            }
        }
    }

    /// Marks on the plane: the dashed reference path, the trail, the uphill marker.
    fn build_plane_marks(&mut self, input: &FrameInput<'_>, plane_m: &Mat4, up: Vec3) {
        let e = input.extent;
        let lift = |p: &Vec2, h: f32| plane_m.transform_point3(p.extend(h));
        // Reference path: dashes of 0.15 m with 0.1 m gaps.
        let mut dash: Vec<Vec3> = Vec::new();
        let mut along = 0.0_f32;
        for w in input.reference_path.windows(2) {
            let seg = w[0].distance(w[1]);
            let on = (along % 0.25) < 0.15;
            if on {
                if dash.is_empty() {
                    dash.push(lift(&w[0], 0.004));
                }
                dash.push(lift(&w[1], 0.004));
            } else if dash.len() >= 2 {
                self.overlay.ribbon(&dash, up, 0.03, rgb(REFERENCE_COLOR));
                dash.clear();
            } else {
                dash.clear();
            }
            along += seg;
        }
        if dash.len() >= 2 {
            self.overlay.ribbon(&dash, up, 0.03, rgb(REFERENCE_COLOR));
        }
        let trail: Vec<Vec3> = input
            .history
            .trail(input.snapshot.t_s)
            .map(|p| lift(p, 0.006))
            .collect();
        self.overlay.ribbon(&trail, up, 0.035, rgb(TRAIL_COLOR));
        let branch: Vec<Vec3> = input.branch.iter().map(|p| lift(p, 0.005)).collect();
        self.overlay.ribbon(&branch, up, 0.03, rgb(BRANCH_COLOR));
        // Uphill: a column of large chevrons pointing +Y along the plane's left edge, labelled.
        if input.plant.slope_rad != 0.0 {
            let x = e.min.x + 1.2;
            let uphill = input.plant.slope_rad.signum() as f32;
            let span = (e.max.y - e.min.y).max(1.0);
            let count = ((span / 3.0) as usize).clamp(2, 12);
            for k in 0..count {
                let y = e.min.y + span * (k as f32 + 0.5) / count as f32;
                let tip = Vec2::new(x, y + 0.35 * uphill);
                let left = Vec2::new(x - 0.45, y - 0.1 * uphill);
                let right = Vec2::new(x + 0.45, y - 0.1 * uphill);
                self.overlay.ribbon(
                    &[lift(&left, 0.004), lift(&tip, 0.004), lift(&right, 0.004)],
                    up,
                    0.11,
                    rgb(UPHILL_COLOR),
                );
            }
            self.labels.push(SceneLabel {
                world_m: lift(&Vec2::new(x, e.min.y + span / (2.0 * count as f32)), 0.35),
                text: "uphill".to_string(),
                color: [UPHILL_COLOR.0, UPHILL_COLOR.1, UPHILL_COLOR.2],
            });
        }
    }

    fn build_markers(&mut self, input: &FrameInput<'_>, body_m: &Mat4) {
        let plant = input.plant;
        let deck_top = deck_top_m(plant);
        let h = cog_marker_height_m(plant);
        let [x_g, y_g] = plant.cog_m.map(|v| v as f32);
        let cog = Vec3::new(x_g, y_g, h);
        self.robot
            .sphere(body_m, cog, 0.055, 12, quartered, Material::Lit);
        self.robot.cylinder(
            body_m,
            Vec3::new(x_g, y_g, deck_top),
            Vec3::new(x_g, y_g, h - 0.05),
            0.006,
            6,
            rgb((20, 20, 20)),
            Material::Lit,
        );
        if let Some([ex, ey]) = input
            .snapshot
            .estimated_cog_m(plant.half_width_m, plant.half_length_m)
        {
            let c = Vec3::new(ex as f32, ey as f32, h);
            for axis in [Vec3::Z, Vec3::X, Vec3::Y] {
                self.robot
                    .torus(body_m, c, axis, 0.07, 0.008, quartered, Material::Lit);
            }
            self.robot.cylinder(
                body_m,
                Vec3::new(c.x, c.y, deck_top),
                Vec3::new(c.x, c.y, h - 0.07),
                0.004,
                6,
                rgb((90, 90, 90)),
                Material::Lit,
            );
        }
        if input.options.show_gravity {
            let s = plant.slope_rad;
            let force_n = plant.mass_kg * plant.gravity_m_s2 * s.sin();
            let length = (force_n.abs() as f32 / input.options.force_scale_n_per_m).max(0.0);
            if length > 0.01 {
                let start = body_m.transform_point3(cog);
                let downhill = world_from_plane(s).transform_vector3(Vec3::new(
                    0.0,
                    -(s.signum() as f32),
                    0.0,
                ));
                arrow(
                    &mut self.robot,
                    &Mat4::IDENTITY,
                    start,
                    downhill,
                    length,
                    0.02,
                    rgb(GRAVITY_COLOR),
                );
            }
        }
    }

    /// The wheel force arrows of `s` (coloured by friction use) with a dark strip under each on the plane, so
    /// that they stand out against it, and a tick at each wheel's friction limit.
    fn build_arrows(
        &mut self,
        s: &Snapshot,
        plant: &PlantParams,
        options: SceneOptions,
        body_m: &Mat4,
        layer: Layer,
    ) {
        let scale = options.force_scale_n_per_m;
        let alpha = match layer {
            Layer::Robot => 1.0,
            Layer::Ghost => 0.6,
        };
        for (i, (sx, sy)) in WHEEL_POSITION_SIGNS.iter().enumerate() {
            let contact = Vec3::new(
                (*sx * plant.half_width_m) as f32,
                (*sy * plant.half_length_m) as f32,
                0.035,
            );
            let e = Vec3::new(WHEEL_FORCE_SIGNS[i], 1.0, 0.0) / std::f32::consts::SQRT_2;
            let force = s.applied_n[i] as f32;
            let limit = s.limits_n[i] as f32;
            let utilisation = (f64::from(force.abs()) / f64::from(limit)).min(1.0);
            let mut color = utilisation_color(utilisation);
            color[3] = alpha;
            let length = force.abs() / scale;
            if length > ARROW_MIN_SHOWN_M {
                let dir = e * force.signum();
                let mesh = match layer {
                    Layer::Robot => &mut self.robot,
                    Layer::Ghost => &mut self.ghost,
                };
                arrow(mesh, body_m, contact, dir, length, ARROW_RADIUS_M, color);
                if layer == Layer::Robot {
                    // The outline: a dark strip on the plane under the arrow, a little wider than it.
                    let end = contact + dir * length.max(ARROW_HEAD_M);
                    let side = Vec3::new(-dir.y, dir.x, 0.0) * (ARROW_RADIUS_M * 2.6);
                    let (a, b) = (
                        Vec3::new(contact.x, contact.y, 0.004),
                        Vec3::new(end.x, end.y, 0.004),
                    );
                    self.overlay.quad(
                        body_m,
                        [a - side, b - side, b + side, a + side],
                        srgb(35, 35, 42, 1.0),
                        Material::Unlit,
                    );
                }
            }
            if layer == Layer::Ghost {
                continue;
            }
            // A faint tick across the arrow's line at the friction limit μN_i, on the side the force acts.
            let side = Vec3::new(-e.y, e.x, 0.0);
            let sign = if force < 0.0 { -1.0 } else { 1.0 };
            let c = contact + e * (sign * limit / scale);
            let (p0, p1, w) = (c - side * 0.07, c + side * 0.07, e * 0.01);
            let quad = [p0 - w, p1 - w, p1 + w, p0 + w].map(|p| Vec3::new(p.x, p.y, 0.008));
            self.overlay
                .quad(body_m, quad, srgb(95, 95, 105, 1.0), Material::Unlit);
        }
    }
}

/// Which mesh a part goes into: the opaque robot, or the translucent layer (ghost, second robot).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Layer {
    Robot,
    Ghost,
}

/// Shaft radius of a force arrow, m: about 6 px wide at 1280×720 from the default camera.
const ARROW_RADIUS_M: f32 = 0.024;
/// Length of an arrow's head, m: a force too small for a shaft still shows its head.
const ARROW_HEAD_M: f32 = 0.09;
/// Forces drawn shorter than this are not drawn at all, m.
const ARROW_MIN_SHOWN_M: f32 = 0.004;

/// An arrow from `start` along unit `dir`, `length` m long (at least its head), shaft radius `radius`.
fn arrow(
    mesh: &mut MeshBuilder,
    m: &Mat4,
    start: Vec3,
    dir: Vec3,
    length: f32,
    radius: f32,
    color: [f32; 4],
) {
    let length = length.max(ARROW_HEAD_M);
    let shaft_end = start + dir * (length - ARROW_HEAD_M);
    if length - ARROW_HEAD_M > 1e-3 {
        mesh.cylinder(m, start, shaft_end, radius, 10, color, Material::Lit);
    }
    mesh.cone(
        m,
        shaft_end,
        start + dir * length,
        radius * 2.4,
        12,
        color,
        Material::Lit,
    );
}

/// How a robot is drawn.
#[derive(Debug, Clone, Copy, PartialEq)]
enum Look {
    /// The real robot: wheels with rollers, numbers, the forward stripe.
    Solid,
    /// A translucent body in one colour and opacity (the ghost at q_d, the second robot).
    Translucent((u8, u8, u8), f32),
}

/// The chassis: deck, four mecanum wheels with 45° rollers (handedness from B's columns), wheel numbers.
/// `spin` gives each wheel's angle; a translucent look draws plain wheels.
fn robot_geometry(
    mesh: &mut MeshBuilder,
    body_m: &Mat4,
    plant: &PlantParams,
    spin: Option<[f64; 4]>,
    look: Look,
) {
    let ghost = matches!(look, Look::Translucent(..));
    let r = plant.wheel_radius_m as f32;
    let (lx, ly) = (plant.half_width_m as f32, plant.half_length_m as f32);
    let deck_top = deck_top_m(plant);
    let deck_color = match look {
        Look::Translucent((r, g, b), alpha) => srgb(r, g, b, alpha),
        Look::Solid => rgb(DECK_COLOR),
    };
    mesh.cuboid(
        body_m,
        Vec3::new(0.0, 0.0, deck_top - 0.025),
        Vec3::new(lx, ly, 0.025),
        deck_color,
        Material::Lit,
    );
    let width = 0.09_f32.min(0.8 * lx);
    for (i, (sx, sy)) in WHEEL_POSITION_SIGNS.iter().enumerate() {
        let center = Vec3::new(*sx as f32 * lx, *sy as f32 * ly, r);
        let axle = Vec3::X * (width / 2.0);
        if ghost {
            mesh.cylinder(
                body_m,
                center - axle,
                center + axle,
                r,
                16,
                deck_color,
                Material::Lit,
            );
            continue;
        }
        mesh.cylinder(
            body_m,
            center - axle,
            center + axle,
            0.55 * r,
            14,
            rgb(HUB_COLOR),
            Material::Lit,
        );
        // Strut from the hub to the deck.
        mesh.cuboid(
            body_m,
            Vec3::new(center.x, center.y, (r + deck_top - 0.05) / 2.0 + 0.01),
            Vec3::new(0.012, 0.02, ((deck_top - 0.05 - r) / 2.0).max(0.005)),
            rgb(HUB_COLOR),
            Material::Lit,
        );
        let handedness = WHEEL_FORCE_SIGNS[i];
        let angle0 = spin.map_or(0.0, |a| a[i]) as f32;
        let rollers = 9;
        let roller_radius = 0.24 * r;
        for k in 0..rollers {
            // β measured from the wheel's downward direction, about +x (the axle).
            let beta = angle0 + k as f32 / rollers as f32 * std::f32::consts::TAU;
            let radial = Vec3::new(0.0, beta.sin(), -beta.cos());
            // Tangent of the rim at β (direction of rolling for positive spin).
            let tangent = Vec3::new(0.0, beta.cos(), beta.sin());
            // Contact roller (β = 0) axis ∝ (1, −b_i): perpendicular to the force direction (b_i, 1).
            let axis = (Vec3::X - tangent * handedness).normalize()
                * (0.5 * width * std::f32::consts::SQRT_2);
            let c = center + radial * (r - roller_radius);
            let color = rgb(ROLLER_COLORS[k % 2]);
            mesh.cylinder(
                body_m,
                c - axis * 0.5,
                c + axis * 0.5,
                roller_radius,
                8,
                color,
                Material::Lit,
            );
        }
        // Wheel number on the deck above the wheel, reading forward (+y).
        let label = Vec3::new(
            *sx as f32 * (lx - 0.11),
            *sy as f32 * (ly - 0.11),
            deck_top + 0.002,
        );
        mesh.digit(body_m, i as u32 + 1, label, 0.12, srgb(245, 245, 245, 1.0));
    }
    if !ghost {
        // A forward marker: a light stripe at the front edge of the deck.
        let y = ly - 0.02;
        let q = [
            Vec3::new(-0.2 * lx, y - 0.03, deck_top + 0.002),
            Vec3::new(0.2 * lx, y - 0.03, deck_top + 0.002),
            Vec3::new(0.2 * lx, y, deck_top + 0.002),
            Vec3::new(-0.2 * lx, y, deck_top + 0.002),
        ];
        mesh.quad(body_m, q, srgb(235, 200, 60, 1.0), Material::Unlit);
    }
}
