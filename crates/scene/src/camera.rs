//! Cameras: one rig for `render` and the viewer, orbiting a target that follows the robot smoothly (or stays
//! where the user panned it), with presets, explicit angles and the user's orbit, zoom and pan.

use glam::{Mat4, Vec3};
use mecanum_core::sim::ParamError;

/// Where the camera looks from, relative to its target.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum CameraMode {
    /// Orbit at fixed world angles around a target that follows the robot and the path ahead.
    Follow {
        /// Azimuth about world Z, rad (0 = camera on +X, π/2 = on +Y).
        azimuth_rad: f32,
        /// Elevation above the horizontal, rad.
        elevation_rad: f32,
        /// Distance from the target, m.
        distance_m: f32,
    },
    /// Behind the robot, turning with its heading.
    Chase {
        /// Elevation above the horizontal, rad.
        elevation_rad: f32,
        /// Distance from the target, m.
        distance_m: f32,
    },
}

/// A named or explicit camera choice, as on the command line.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum CameraPreset {
    /// The default: a little side-on, low, following.
    Default,
    /// Behind the robot.
    Chase,
    /// Straight down.
    Top,
    /// From the +X side, level with the robot, looking along the level direction (−X): the slope in
    /// profile, its angle as drawn in a textbook.
    Side,
    /// `azimuth_deg,elevation_deg,distance_m`.
    Explicit {
        /// Azimuth, degrees.
        azimuth_deg: f32,
        /// Elevation, degrees.
        elevation_deg: f32,
        /// Distance, m.
        distance_m: f32,
    },
}

impl CameraPreset {
    /// Parses `default`, `chase`, `top`, `side` or `AZ,EL,DIST` (degrees, degrees, metres).
    ///
    /// # Errors
    /// A [`ParamError`] naming `--camera`, the value and what is allowed.
    pub fn parse(text: &str) -> Result<Self, ParamError> {
        let allowed = "expected default, chase, top, side or azimuth_deg,elevation_deg,distance_m with \
                       -90 < elevation < 90 and distance > 0 (for example -135,30,6)";
        match text.trim() {
            "default" | "follow" => Ok(Self::Default),
            "chase" => Ok(Self::Chase),
            "top" => Ok(Self::Top),
            "side" => Ok(Self::Side),
            other => {
                let parts: Vec<&str> = other.split(',').map(str::trim).collect();
                let nums: Option<Vec<f32>> = parts.iter().map(|p| p.parse::<f32>().ok()).collect();
                match nums.as_deref() {
                    Some(&[az, el, d])
                        if az.is_finite()
                            && el.is_finite()
                            && d.is_finite()
                            && el.abs() < 90.0
                            && d > 0.0 =>
                    {
                        Ok(Self::Explicit {
                            azimuth_deg: az,
                            elevation_deg: el,
                            distance_m: d,
                        })
                    }
                    _ => Err(ParamError::new("--camera", other, allowed)),
                }
            }
        }
    }

    /// The mode this preset describes.
    pub fn mode(&self) -> CameraMode {
        let follow = |az: f32, el: f32, d: f32| CameraMode::Follow {
            azimuth_rad: az.to_radians(),
            elevation_rad: el.to_radians(),
            distance_m: d,
        };
        match *self {
            // A little side-on and low, so that the ramp rises across the view against the floor and the sky.
            Self::Default => follow(-15.0, 15.0, 6.5),
            Self::Chase => CameraMode::Chase {
                elevation_rad: 20_f32.to_radians(),
                distance_m: 3.6,
            },
            Self::Top => follow(-90.0, 89.0, 9.0),
            Self::Side => follow(0.0, 1.5, 7.0),
            Self::Explicit {
                azimuth_deg,
                elevation_deg,
                distance_m,
            } => follow(azimuth_deg, elevation_deg, distance_m),
        }
    }
}

/// A resolved camera for one frame.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Camera {
    /// Eye position, world m.
    pub eye: Vec3,
    /// Look-at point, world m.
    pub target: Vec3,
    /// Vertical field of view, rad.
    pub fov_y_rad: f32,
}

impl Camera {
    /// view: world → camera.
    pub fn view_from_world(&self) -> Mat4 {
        Mat4::look_at_rh(self.eye, self.target, Vec3::Z)
    }

    /// Projection with wgpu's depth range [0, 1].
    pub fn clip_from_view(&self, aspect: f32) -> Mat4 {
        Mat4::perspective_rh(self.fov_y_rad, aspect, 0.05, 300.0)
    }

    /// clip ← world.
    pub fn clip_from_world(&self, aspect: f32) -> Mat4 {
        self.clip_from_view(aspect) * self.view_from_world()
    }

    /// The pixel (x right, y down, origin top-left) where a world point lands on a `width`×`height` image,
    /// or `None` behind the camera.
    pub fn project_to_pixel(&self, world: Vec3, width: u32, height: u32) -> Option<(f32, f32)> {
        let clip = self.clip_from_world(width as f32 / height as f32) * world.extend(1.0);
        if clip.w <= 0.0 {
            return None;
        }
        let ndc = clip.truncate() / clip.w;
        Some((
            (ndc.x * 0.5 + 0.5) * width as f32,
            (0.5 - ndc.y * 0.5) * height as f32,
        ))
    }
}

/// What the camera looks at.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Anchor {
    /// The robot (and the path ahead), smoothed, shifted by a user offset (world m).
    Follow {
        /// Offset from the follow point, world m.
        offset_m: Vec3,
    },
    /// A fixed point the user panned to, world m.
    Free {
        /// The target, world m.
        target_m: Vec3,
    },
}

/// The camera's state across frames: how it is placed around its target, what the target is, and a smoothed
/// target and heading so the view follows without jitter.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CameraRig {
    /// Angles and distance, or chasing.
    pub mode: CameraMode,
    /// Following the robot or fixed.
    pub anchor: Anchor,
    default_distance_m: f32,
    smoothed_target: Option<Vec3>,
    smoothed_heading: Option<f32>,
}

/// Time constant of the follow smoothing, s.
const FOLLOW_TAU_S: f32 = 0.6;
/// Closest and farthest the user may zoom, m.
const DISTANCE_RANGE_M: (f32, f32) = (0.8, 80.0);
/// Lowest and highest elevation the user may orbit to, rad (just above the plane to just short of overhead).
const ELEVATION_RANGE_RAD: (f32, f32) = (0.02, 1.55);

impl CameraRig {
    /// A rig with no history (the first frame snaps to its target).
    pub fn new(preset: CameraPreset) -> Self {
        let mode = preset.mode();
        Self {
            mode,
            anchor: Anchor::Follow {
                offset_m: Vec3::ZERO,
            },
            default_distance_m: distance(mode),
            smoothed_target: None,
            smoothed_heading: None,
        }
    }

    /// Switches to `preset`, following the robot again; the smoothing carries on from the current view.
    pub fn set_preset(&mut self, preset: CameraPreset) {
        let fresh = Self::new(preset);
        self.mode = fresh.mode;
        self.anchor = fresh.anchor;
        self.default_distance_m = fresh.default_distance_m;
    }

    /// The azimuth the camera looks from now, rad (a chase camera's follows the heading).
    pub fn azimuth_rad(&self) -> f32 {
        match self.mode {
            CameraMode::Follow { azimuth_rad, .. } => azimuth_rad,
            CameraMode::Chase { .. } => self.smoothed_heading.unwrap_or(0.0) + std::f32::consts::PI,
        }
    }

    /// Turns the view by `d_azimuth_rad` and `d_elevation_rad`; a chase camera becomes an orbit at its
    /// current angles.
    pub fn orbit(&mut self, d_azimuth_rad: f32, d_elevation_rad: f32) {
        let azimuth = self.azimuth_rad();
        let (elevation, distance) = match self.mode {
            CameraMode::Follow {
                elevation_rad,
                distance_m,
                ..
            }
            | CameraMode::Chase {
                elevation_rad,
                distance_m,
            } => (elevation_rad, distance_m),
        };
        self.mode = CameraMode::Follow {
            azimuth_rad: azimuth + d_azimuth_rad,
            elevation_rad: (elevation + d_elevation_rad)
                .clamp(ELEVATION_RANGE_RAD.0, ELEVATION_RANGE_RAD.1),
            distance_m: distance,
        };
    }

    /// Moves closer (`factor` < 1) or farther, within 0.8–80 m.
    pub fn zoom(&mut self, factor: f32) {
        let clamp = |d: f32| (d * factor).clamp(DISTANCE_RANGE_M.0, DISTANCE_RANGE_M.1);
        match &mut self.mode {
            CameraMode::Follow { distance_m, .. } | CameraMode::Chase { distance_m, .. } => {
                *distance_m = clamp(*distance_m);
            }
        }
    }

    /// The current distance from the target, m.
    pub fn distance_m(&self) -> f32 {
        distance(self.mode)
    }

    /// Moves the target by `delta_m` (world m) and stops following: the view stays where the user put it.
    pub fn pan(&mut self, delta_m: Vec3) {
        let current = match self.anchor {
            Anchor::Free { target_m } => target_m,
            Anchor::Follow { offset_m } => self.smoothed_target.unwrap_or(Vec3::ZERO) + offset_m,
        };
        self.anchor = Anchor::Free {
            target_m: current + delta_m,
        };
    }

    /// Whether the target follows the robot.
    pub fn following(&self) -> bool {
        matches!(self.anchor, Anchor::Follow { .. })
    }

    /// Follows the robot again (no offset), or stays at the current target.
    pub fn set_following(&mut self, follow: bool) {
        if follow == self.following() {
            return;
        }
        self.anchor = if follow {
            Anchor::Follow {
                offset_m: Vec3::ZERO,
            }
        } else {
            Anchor::Free {
                target_m: self.smoothed_target.unwrap_or(Vec3::ZERO),
            }
        };
    }

    /// Follows the robot at the preset's distance, keeping the current angles.
    pub fn reframe(&mut self) {
        self.set_following(true);
        // Snap rather than glide: a robot that ran away may be far ahead of the smoothed target.
        self.smoothed_target = None;
        self.smoothed_heading = None;
        self.anchor = Anchor::Follow {
            offset_m: Vec3::ZERO,
        };
        let d = self.default_distance_m;
        match &mut self.mode {
            CameraMode::Follow { distance_m, .. } | CameraMode::Chase { distance_m, .. } => {
                *distance_m = d;
            }
        }
    }

    /// Advances by `dt_s` of simulated time towards `target` (robot and path ahead, world m) with the robot's
    /// world heading `heading_rad` (direction of body +y), and returns the camera. `dt_s = ∞` snaps.
    pub fn update(&mut self, target: Vec3, heading_rad: f32, dt_s: f32) -> Camera {
        let alpha = 1.0 - (-dt_s.max(0.0) / FOLLOW_TAU_S).exp();
        let smoothed = match self.smoothed_target {
            None => target,
            Some(prev) => prev + (target - prev) * alpha,
        };
        self.smoothed_target = Some(smoothed);
        let heading = match self.smoothed_heading {
            None => heading_rad,
            Some(prev) => prev + wrap_angle(heading_rad - prev) * alpha,
        };
        self.smoothed_heading = Some(heading);
        let look_at = match self.anchor {
            Anchor::Follow { offset_m } => smoothed + offset_m,
            Anchor::Free { target_m } => target_m,
        };
        let (azimuth, elevation, distance) = match self.mode {
            CameraMode::Follow {
                azimuth_rad,
                elevation_rad,
                distance_m,
            } => (azimuth_rad, elevation_rad, distance_m),
            // Behind the robot: opposite its forward direction.
            CameraMode::Chase {
                elevation_rad,
                distance_m,
            } => (heading + std::f32::consts::PI, elevation_rad, distance_m),
        };
        let offset = Vec3::new(
            elevation.cos() * azimuth.cos(),
            elevation.cos() * azimuth.sin(),
            elevation.sin(),
        ) * distance;
        Camera {
            eye: look_at + offset,
            target: look_at,
            fov_y_rad: 45_f32.to_radians(),
        }
    }
}

fn distance(mode: CameraMode) -> f32 {
    match mode {
        CameraMode::Follow { distance_m, .. } | CameraMode::Chase { distance_m, .. } => distance_m,
    }
}

fn wrap_angle(a: f32) -> f32 {
    (a + std::f32::consts::PI).rem_euclid(std::f32::consts::TAU) - std::f32::consts::PI
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn parses_presets_and_rejects_nonsense() {
        assert_eq!(CameraPreset::parse("top"), Ok(CameraPreset::Top));
        assert!(matches!(
            CameraPreset::parse("-135, 30, 6"),
            Ok(CameraPreset::Explicit { .. })
        ));
        for bad in ["", "front", "1,2", "0,95,3", "0,10,0", "a,b,c", "0,10,nan"] {
            let err = CameraPreset::parse(bad).expect_err(bad);
            assert!(err.to_string().starts_with("--camera"), "{err}");
        }
    }

    #[test]
    fn target_projects_to_the_image_centre() {
        let mut rig = CameraRig::new(CameraPreset::Default);
        let cam = rig.update(Vec3::new(1.0, 2.0, 0.3), 0.0, 0.0);
        let (x, y) = cam
            .project_to_pixel(Vec3::new(1.0, 2.0, 0.3), 320, 240)
            .expect("in front");
        assert!(
            (x - 160.0).abs() < 1e-3 && (y - 120.0).abs() < 1e-3,
            "{x} {y}"
        );
    }

    #[test]
    fn follow_is_smooth_and_converges() {
        let mut rig = CameraRig::new(CameraPreset::Default);
        rig.update(Vec3::ZERO, 0.0, 0.0);
        let first = rig.update(Vec3::new(1.0, 0.0, 0.0), 0.0, 1.0 / 30.0).target;
        assert!(
            first.x > 0.0 && first.x < 0.2,
            "moves a little per frame: {first}"
        );
        let mut last = first;
        for _ in 0..300 {
            last = rig.update(Vec3::new(1.0, 0.0, 0.0), 0.0, 1.0 / 30.0).target;
        }
        assert!((last.x - 1.0).abs() < 1e-3);
    }

    #[test]
    fn orbit_zoom_pan_and_reframe() {
        let mut rig = CameraRig::new(CameraPreset::Chase);
        let robot = Vec3::new(2.0, 1.0, 0.0);
        let chase = rig.update(robot, 0.5, f32::INFINITY);
        rig.orbit(0.1, 0.0);
        let orbited = rig.update(robot, 0.5, f32::INFINITY);
        assert!(
            matches!(rig.mode, CameraMode::Follow { .. }),
            "orbiting leaves chase"
        );
        assert!((chase.eye.distance(robot) - orbited.eye.distance(robot)).abs() < 1e-4);
        assert!(chase.eye.distance(orbited.eye) > 0.1, "the view turned");
        rig.zoom(1e6);
        assert_eq!(rig.distance_m(), 80.0, "zoom is bounded");
        rig.pan(Vec3::new(1.0, 0.0, 0.0));
        assert!(!rig.following());
        let panned = rig.update(robot + Vec3::new(5.0, 0.0, 0.0), 0.5, f32::INFINITY);
        assert!(
            (panned.target - (robot + Vec3::X)).length() < 1e-4,
            "a free target stays where it was panned: {}",
            panned.target
        );
        rig.reframe();
        assert!(rig.following());
        assert_eq!(rig.distance_m(), 3.6, "the preset's distance");
        let back = rig.update(robot, 0.5, f32::INFINITY);
        assert!((back.target - robot).length() < 1e-4);
    }
}
