//! A snapshot as Foxglove's well-known messages: the frames (world → plane → body) and the 3D scene (ramp,
//! reference path, chassis and wheels, force arrows coloured by friction share, the true and estimated CoG,
//! the trail). Geometry and colours are the renderer's, so a recording looks like this viewer's picture.

use super::topics;
use foxglove::schemas::{
    ArrowPrimitive, Color, CubePrimitive, CylinderPrimitive, FrameTransform, FrameTransforms,
    LinePrimitive, Point3, Pose, Quaternion, SceneEntity, SceneUpdate, SpherePrimitive,
    TextPrimitive, Timestamp, Vector3, line_primitive,
};
use glam::Vec2;
use mecanum_core::sim::params::WHEEL_POSITION_SIGNS;
use mecanum_core::sim::{PlantParams, Snapshot};
use mecanum_scene::scene::{
    COG_YELLOW, DECK_COLOR, PlaneExtent, REFERENCE_COLOR, TRAIL_COLOR, WHEEL_FORCE_SIGNS,
    cog_marker_height_m, deck_top_m, utilisation_srgb,
};

/// The fixed frame everything hangs from: z up, the slope tilts about its x axis.
pub const WORLD_FRAME: &str = "world";

/// The frames of one robot: its slope plane and its body.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct RobotFrames {
    /// The slope plane (x across the slope, y uphill, z its normal).
    pub plane: &'static str,
    /// The body (x to the right, y forward, z up from the plane), origin at the geometric centre c.
    pub body: &'static str,
    /// Prefix of its scene entities' ids.
    pub prefix: &'static str,
}

/// The first robot's frames.
pub const ROBOT: RobotFrames = RobotFrames {
    plane: "plane",
    body: "body",
    prefix: topics::ROBOT_PREFIX,
};
/// The comparison robot's frames (it may run on another slope).
pub const COMPARE: RobotFrames = RobotFrames {
    plane: "compare_plane",
    body: "compare_body",
    prefix: topics::COMPARE_PREFIX,
};

/// A simulated time as a Foxglove timestamp.
pub fn timestamp(t_s: f64) -> Timestamp {
    let ns = time_ns(t_s);
    Timestamp::new((ns / 1_000_000_000) as u32, (ns % 1_000_000_000) as u32)
}

/// A simulated time in nanoseconds (what every message is logged at).
pub use mecanum_core::recording::time_ns;

fn vector(x: f64, y: f64, z: f64) -> Vector3 {
    Vector3 { x, y, z }
}

/// A rotation by `angle_rad` about the unit axis (x, y, z).
fn rotation(axis: [f64; 3], angle_rad: f64) -> Quaternion {
    let (s, c) = (angle_rad / 2.0).sin_cos();
    Quaternion {
        x: axis[0] * s,
        y: axis[1] * s,
        z: axis[2] * s,
        w: c,
    }
}

fn identity() -> Quaternion {
    rotation([0.0, 0.0, 1.0], 0.0)
}

fn pose(position: Vector3, orientation: Quaternion) -> Option<Pose> {
    Some(Pose {
        position: Some(position),
        orientation: Some(orientation),
    })
}

fn color((r, g, b): (u8, u8, u8), a: f64) -> Option<Color> {
    Some(Color {
        r: f64::from(r) / 255.0,
        g: f64::from(g) / 255.0,
        b: f64::from(b) / 255.0,
        a,
    })
}

fn entity(t_s: f64, frame_id: &str, id: String) -> SceneEntity {
    SceneEntity {
        timestamp: Some(timestamp(t_s)),
        frame_id: frame_id.to_string(),
        id,
        frame_locked: true,
        ..SceneEntity::default()
    }
}

/// world → plane (the slope α about world x) and plane → body (the pose (x, y, φ)).
pub fn transforms(frames: RobotFrames, s: &Snapshot, plant: &PlantParams) -> FrameTransforms {
    let stamp = Some(timestamp(s.t_s));
    FrameTransforms {
        transforms: vec![
            FrameTransform {
                timestamp: stamp,
                parent_frame_id: WORLD_FRAME.into(),
                child_frame_id: frames.plane.into(),
                translation: Some(vector(0.0, 0.0, 0.0)),
                rotation: Some(rotation([1.0, 0.0, 0.0], plant.slope_rad)),
            },
            FrameTransform {
                timestamp: stamp,
                parent_frame_id: frames.plane.into(),
                child_frame_id: frames.body.into(),
                translation: Some(vector(s.pose.x, s.pose.y, 0.0)),
                rotation: Some(rotation([0.0, 0.0, 1.0], s.pose.z)),
            },
        ],
    }
}

/// What does not move: the ramp (the drawn part of the slope plane) and the reference path, in the plane.
pub fn static_scene(plant: &PlantParams, extent: PlaneExtent, path: &[Vec2]) -> SceneUpdate {
    let mut ramp = entity(0.0, ROBOT.plane, "ramp".into());
    let (min, max) = (extent.min.as_dvec2(), extent.max.as_dvec2());
    let centre = (min + max) / 2.0;
    let thickness_m = 0.02;
    ramp.cubes.push(CubePrimitive {
        pose: pose(vector(centre.x, centre.y, -thickness_m / 2.0), identity()),
        size: Some(vector(max.x - min.x, max.y - min.y, thickness_m)),
        color: color((214, 218, 222), 1.0),
    });
    ramp.texts.push(TextPrimitive {
        pose: pose(vector(min.x + 0.3, max.y - 0.3, 0.05), identity()),
        billboard: true,
        font_size: 14.0,
        scale_invariant: true,
        color: color((30, 30, 30), 1.0),
        text: format!(
            "slope α = {:.4} rad ({:.1}°), uphill +y",
            plant.slope_rad,
            plant.slope_rad.to_degrees()
        ),
    });
    let mut reference = entity(0.0, ROBOT.plane, "reference".into());
    let points = path.iter().map(|p| [f64::from(p.x), f64::from(p.y)]);
    reference
        .lines
        .push(line_strip(points, 0.006, REFERENCE_COLOR));
    SceneUpdate {
        deletions: Vec::new(),
        entities: vec![ramp, reference],
    }
}

/// The robot at `s`: chassis and wheels, the force arrows (coloured green → amber → red by |u_s|/(μN)), the
/// true CoG (yellow) and the estimated one θ̂ (grey, absent while m̂ is too small to place it), with labels.
pub fn robot_scene(
    frames: RobotFrames,
    s: &Snapshot,
    plant: &PlantParams,
    force_scale_n_per_m: f64,
    deck: (u8, u8, u8),
) -> SceneUpdate {
    let (hw, hl, r) = (
        plant.half_width_m,
        plant.half_length_m,
        plant.wheel_radius_m,
    );
    let deck_top = f64::from(deck_top_m(plant));
    let mut chassis = entity(s.t_s, frames.body, format!("{}/chassis", frames.prefix));
    let deck_thickness = 0.06;
    chassis.cubes.push(CubePrimitive {
        pose: pose(
            vector(0.0, 0.0, deck_top - deck_thickness / 2.0),
            identity(),
        ),
        size: Some(vector(2.0 * hw - 0.1, 2.0 * hl + 0.1, deck_thickness)),
        color: color(deck, 1.0),
    });
    // A cylinder's axis is its z: turned a quarter about y, the wheels roll along body y.
    let axle = rotation([0.0, 1.0, 0.0], std::f64::consts::FRAC_PI_2);
    for (sx, sy) in WHEEL_POSITION_SIGNS {
        chassis.cylinders.push(CylinderPrimitive {
            pose: pose(vector(sx * hw, sy * hl, r), axle),
            size: Some(vector(2.0 * r, 2.0 * r, 0.08)),
            bottom_scale: 1.0,
            top_scale: 1.0,
            color: color((96, 96, 104), 1.0),
        });
    }
    let mut forces = entity(s.t_s, frames.body, format!("{}/forces", frames.prefix));
    for (i, (sx, sy)) in WHEEL_POSITION_SIGNS.iter().enumerate() {
        let force_n = s.applied_n[i];
        let length_m = force_n.abs() / force_scale_n_per_m;
        if length_m < 1e-3 {
            continue;
        }
        let [cr, cg, cb] = utilisation_srgb((force_n.abs() / s.limits_n[i]).min(1.0));
        // Along (b_i, 1)/√2, turned to the force's sign: a rotation about z from +x.
        let along_rad = 1.0_f64.atan2(f64::from(WHEEL_FORCE_SIGNS[i]));
        let direction_rad = if force_n < 0.0 {
            along_rad + std::f64::consts::PI
        } else {
            along_rad
        };
        forces.arrows.push(ArrowPrimitive {
            pose: pose(
                vector(sx * hw, sy * hl, 0.035),
                rotation([0.0, 0.0, 1.0], direction_rad),
            ),
            shaft_length: (length_m - 0.05).max(0.0),
            shaft_diameter: 0.03,
            head_length: 0.05_f64.min(length_m),
            head_diameter: 0.07,
            color: color((cr, cg, cb), 1.0),
        });
    }
    let h = f64::from(cog_marker_height_m(plant));
    let mut cog = entity(s.t_s, frames.body, format!("{}/cog", frames.prefix));
    let [xg, yg] = plant.cog_m;
    cog.spheres.push(SpherePrimitive {
        pose: pose(vector(xg, yg, h), identity()),
        size: Some(vector(0.11, 0.11, 0.11)),
        color: color(COG_YELLOW, 1.0),
    });
    cog.texts
        .push(label(vector(xg, yg, h + 0.12), "CoG (true)"));
    if let Some([ex, ey]) = s.estimated_cog_m(hw, hl) {
        cog.spheres.push(SpherePrimitive {
            pose: pose(vector(ex, ey, h), identity()),
            size: Some(vector(0.14, 0.14, 0.14)),
            color: color((90, 90, 90), 0.55),
        });
        cog.texts
            .push(label(vector(ex, ey, h - 0.12), "CoG θ̂ (estimate)"));
    }
    SceneUpdate {
        deletions: Vec::new(),
        entities: vec![chassis, forces, cog],
    }
}

/// A line through plane points, `height_m` above the plane, 3 px wide at any zoom.
fn line_strip(
    points: impl Iterator<Item = [f64; 2]>,
    height_m: f64,
    rgb: (u8, u8, u8),
) -> LinePrimitive {
    LinePrimitive {
        r#type: line_primitive::Type::LineStrip as i32,
        pose: pose(vector(0.0, 0.0, height_m), identity()),
        thickness: 3.0,
        scale_invariant: true,
        points: points.map(|[x, y]| Point3 { x, y, z: 0.0 }).collect(),
        color: color(rgb, 1.0),
        ..LinePrimitive::default()
    }
}

fn label(at: Vector3, text: &str) -> TextPrimitive {
    TextPrimitive {
        pose: pose(at, identity()),
        billboard: true,
        font_size: 12.0,
        scale_invariant: true,
        color: color((20, 20, 20), 1.0),
        text: text.into(),
    }
}

/// The trail travelled so far (plane m, oldest first) as one line.
pub fn trail_scene(frames: RobotFrames, t_s: f64, trail_m: &[[f64; 2]]) -> SceneUpdate {
    let mut trail = entity(t_s, frames.plane, format!("{}/trail", frames.prefix));
    trail
        .lines
        .push(line_strip(trail_m.iter().copied(), 0.008, TRAIL_COLOR));
    SceneUpdate {
        deletions: Vec::new(),
        entities: vec![trail],
    }
}

/// The deck colours of the two robots.
pub const DECK_COLORS: [(u8, u8, u8); 2] = [DECK_COLOR, mecanum_scene::scene::COMPARE_COLOR];
