//! Triangle geometry built on the CPU: boxes, cylinders, cones, spheres, tori, ribbons and 7-segment digits.
//!
//! Everything is emitted already transformed to world space into one [`MeshBuilder`], so a frame uploads a
//! single vertex buffer per pass and the shaders need no per-object data.

use glam::{Mat4, Vec2, Vec3};

/// How a vertex is shaded (matches the `material` switch in `shaders/scene.wgsl`).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[repr(u32)]
pub enum Material {
    /// Diffuse + ambient with shadows.
    Lit = 0,
    /// The slope plane: lit, shadowed, with the procedural metric grid from the plane coordinates in `uv`.
    Grid = 1,
    /// Flat colour, no lighting (lines, arrows' ticks, decals).
    Unlit = 2,
}

/// One vertex: world position, world normal, linear RGBA colour, plane coordinates (grid), material.
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq, bytemuck::Pod, bytemuck::Zeroable)]
pub struct Vertex {
    /// World position, m.
    pub position: [f32; 3],
    /// Unit normal in world space.
    pub normal: [f32; 3],
    /// Linear RGBA.
    pub color: [f32; 4],
    /// Slope-plane coordinates (x, y) in m, used by the grid material.
    pub uv: [f32; 2],
    /// [`Material`] as u32.
    pub material: u32,
    /// Padding to 16-byte multiples.
    pub pad: u32,
}

/// An sRGB colour given as 0–255 bytes, converted to linear RGBA.
pub fn srgb(r: u8, g: u8, b: u8, a: f32) -> [f32; 4] {
    let lin = |c: u8| {
        let c = f32::from(c) / 255.0;
        if c <= 0.04045 {
            c / 12.92
        } else {
            ((c + 0.055) / 1.055).powf(2.4)
        }
    };
    [lin(r), lin(g), lin(b), a]
}

/// How far (m) a ribbon may stray from the points it is given.
pub const RIBBON_TOLERANCE_M: f32 = 0.001;

/// `points` less those within `tolerance_m` of the line through their neighbours (see [`crate::polyline`]).
pub fn simplify_polyline(points: &[Vec3], tolerance_m: f32) -> Vec<Vec3> {
    crate::polyline::simplify(points.len(), f64::from(tolerance_m), |a, b, k| {
        let (a, b, p) = (points[a], points[b], points[k]);
        let chord = b - a;
        let t = if chord.length_squared() > 0.0 {
            ((p - a).dot(chord) / chord.length_squared()).clamp(0.0, 1.0)
        } else {
            0.0
        };
        f64::from((a + chord * t).distance(p))
    })
    .into_iter()
    .map(|i| points[i])
    .collect()
}

/// Accumulates triangles in world space.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct MeshBuilder {
    /// The vertices, three per triangle.
    pub vertices: Vec<Vertex>,
}

impl MeshBuilder {
    /// Removes all triangles, keeping the allocation.
    pub fn clear(&mut self) {
        self.vertices.clear();
    }

    fn push(&mut self, p: Vec3, n: Vec3, color: [f32; 4], uv: Vec2, material: Material) {
        self.vertices.push(Vertex {
            position: p.to_array(),
            normal: n.to_array(),
            color,
            uv: uv.to_array(),
            material: material as u32,
            pad: 0,
        });
    }

    /// A triangle with a flat normal (from its winding), transformed by `world_from_local`.
    pub fn triangle(
        &mut self,
        world_from_local: &Mat4,
        p: [Vec3; 3],
        color: [f32; 4],
        material: Material,
    ) {
        let w = p.map(|v| world_from_local.transform_point3(v));
        let n = (w[1] - w[0]).cross(w[2] - w[0]).normalize_or_zero();
        for v in w {
            self.push(v, n, color, Vec2::ZERO, material);
        }
    }

    /// A quad a-b-c-d (counter-clockwise seen from the front) as two triangles.
    pub fn quad(
        &mut self,
        world_from_local: &Mat4,
        q: [Vec3; 4],
        color: [f32; 4],
        material: Material,
    ) {
        self.triangle(world_from_local, [q[0], q[1], q[2]], color, material);
        self.triangle(world_from_local, [q[0], q[2], q[3]], color, material);
    }

    /// A quad with per-vertex plane coordinates and a given normal (the slope plane).
    pub fn plane_quad(&mut self, world: [Vec3; 4], uv: [Vec2; 4], normal: Vec3, color: [f32; 4]) {
        for i in [0, 1, 2, 0, 2, 3] {
            self.push(world[i], normal, color, uv[i], Material::Grid);
        }
    }

    /// An axis-aligned box centred at `center` with half extents `half`, in local coordinates.
    pub fn cuboid(
        &mut self,
        world_from_local: &Mat4,
        center: Vec3,
        half: Vec3,
        color: [f32; 4],
        material: Material,
    ) {
        let c =
            |sx: f32, sy: f32, sz: f32| center + Vec3::new(sx * half.x, sy * half.y, sz * half.z);
        let faces = [
            [
                c(1., -1., -1.),
                c(1., 1., -1.),
                c(1., 1., 1.),
                c(1., -1., 1.),
            ],
            [
                c(-1., 1., -1.),
                c(-1., -1., -1.),
                c(-1., -1., 1.),
                c(-1., 1., 1.),
            ],
            [
                c(1., 1., -1.),
                c(-1., 1., -1.),
                c(-1., 1., 1.),
                c(1., 1., 1.),
            ],
            [
                c(-1., -1., -1.),
                c(1., -1., -1.),
                c(1., -1., 1.),
                c(-1., -1., 1.),
            ],
            [
                c(-1., -1., 1.),
                c(1., -1., 1.),
                c(1., 1., 1.),
                c(-1., 1., 1.),
            ],
            [
                c(-1., 1., -1.),
                c(1., 1., -1.),
                c(1., -1., -1.),
                c(-1., -1., -1.),
            ],
        ];
        for f in faces {
            self.quad(world_from_local, f, color, material);
        }
    }

    /// A cylinder from `a` to `b` with `radius` and `segments` sides, with caps, smooth-shaded sides.
    #[expect(
        clippy::too_many_arguments,
        reason = "geometry primitives take their shape parameters explicitly"
    )]
    pub fn cylinder(
        &mut self,
        world_from_local: &Mat4,
        a: Vec3,
        b: Vec3,
        radius: f32,
        segments: u32,
        color: [f32; 4],
        material: Material,
    ) {
        let axis = (b - a).normalize_or_zero();
        let (u, v) = axis.any_orthonormal_pair();
        let normal_m = world_from_local.inverse().transpose();
        let ring = |k: u32| {
            let ang = k as f32 / segments as f32 * std::f32::consts::TAU;
            u * ang.cos() + v * ang.sin()
        };
        for k in 0..segments {
            let (d0, d1) = (ring(k), ring(k + 1));
            let quad = [
                a + d0 * radius,
                a + d1 * radius,
                b + d1 * radius,
                b + d0 * radius,
            ];
            let normals = [d0, d1, d1, d0];
            for i in [0, 1, 2, 0, 2, 3] {
                let p = world_from_local.transform_point3(quad[i]);
                let n = normal_m.transform_vector3(normals[i]).normalize_or_zero();
                self.push(p, n, color, Vec2::ZERO, material);
            }
            self.triangle(
                world_from_local,
                [b, b + d0 * radius, b + d1 * radius],
                color,
                material,
            );
            self.triangle(
                world_from_local,
                [a, a + d1 * radius, a + d0 * radius],
                color,
                material,
            );
        }
    }

    /// A cone with its base centred at `base`, apex at `apex`.
    #[expect(
        clippy::too_many_arguments,
        reason = "geometry primitives take their shape parameters explicitly"
    )]
    pub fn cone(
        &mut self,
        world_from_local: &Mat4,
        base: Vec3,
        apex: Vec3,
        radius: f32,
        segments: u32,
        color: [f32; 4],
        material: Material,
    ) {
        let axis = (apex - base).normalize_or_zero();
        let (u, v) = axis.any_orthonormal_pair();
        let ring = |k: u32| {
            let ang = k as f32 / segments as f32 * std::f32::consts::TAU;
            u * ang.cos() + v * ang.sin()
        };
        for k in 0..segments {
            let (d0, d1) = (ring(k), ring(k + 1));
            self.triangle(
                world_from_local,
                [base + d0 * radius, base + d1 * radius, apex],
                color,
                material,
            );
            self.triangle(
                world_from_local,
                [base, base + d1 * radius, base + d0 * radius],
                color,
                material,
            );
        }
    }

    /// A UV sphere whose colour is chosen per triangle by `color_at(local direction)`.
    pub fn sphere(
        &mut self,
        world_from_local: &Mat4,
        center: Vec3,
        radius: f32,
        rings: u32,
        color_at: impl Fn(Vec3) -> [f32; 4],
        material: Material,
    ) {
        let point = |i: u32, j: u32| {
            let theta = i as f32 / rings as f32 * std::f32::consts::PI;
            let phi = j as f32 / (2 * rings) as f32 * std::f32::consts::TAU;
            Vec3::new(
                theta.sin() * phi.cos(),
                theta.sin() * phi.sin(),
                theta.cos(),
            )
        };
        for i in 0..rings {
            for j in 0..2 * rings {
                let d = [
                    point(i, j),
                    point(i + 1, j),
                    point(i + 1, j + 1),
                    point(i, j + 1),
                ];
                let mid = (d[0] + d[1] + d[2] + d[3]).normalize_or_zero();
                let color = color_at(mid);
                for k in [0, 1, 2, 0, 2, 3] {
                    let p = world_from_local.transform_point3(center + d[k] * radius);
                    let n = world_from_local.transform_vector3(d[k]).normalize_or_zero();
                    self.push(p, n, color, Vec2::ZERO, material);
                }
            }
        }
    }

    /// A torus around the local axis `axis` through `center`.
    #[expect(
        clippy::too_many_arguments,
        reason = "geometry primitives take their shape parameters explicitly"
    )]
    pub fn torus(
        &mut self,
        world_from_local: &Mat4,
        center: Vec3,
        axis: Vec3,
        major: f32,
        minor: f32,
        color_at: impl Fn(Vec3) -> [f32; 4],
        material: Material,
    ) {
        let (u, v) = axis.normalize_or_zero().any_orthonormal_pair();
        let w = axis.normalize_or_zero();
        let (n_major, n_minor) = (32_u32, 8_u32);
        let point = |i: u32, j: u32| {
            let a = i as f32 / n_major as f32 * std::f32::consts::TAU;
            let b = j as f32 / n_minor as f32 * std::f32::consts::TAU;
            let radial = u * a.cos() + v * a.sin();
            let n = radial * b.cos() + w * b.sin();
            (center + radial * major + n * minor, n, radial)
        };
        for i in 0..n_major {
            for j in 0..n_minor {
                let q = [
                    point(i, j),
                    point(i + 1, j),
                    point(i + 1, j + 1),
                    point(i, j + 1),
                ];
                let color = color_at(q[0].2);
                for k in [0, 2, 1, 0, 3, 2] {
                    let p = world_from_local.transform_point3(q[k].0);
                    let n = world_from_local
                        .transform_vector3(q[k].1)
                        .normalize_or_zero();
                    self.push(p, n, color, Vec2::ZERO, material);
                }
            }
        }
    }

    /// A flat ribbon through world points, lying on a surface with normal `up`, of `width` m. Points within
    /// [`RIBBON_TOLERANCE_M`] of the straight line between their neighbours are left out (a trail of thousands
    /// of points is mostly straight, and the software rasterisers pay per triangle).
    pub fn ribbon(&mut self, points: &[Vec3], up: Vec3, width: f32, color: [f32; 4]) {
        let kept = simplify_polyline(points, RIBBON_TOLERANCE_M);
        for seg in kept.windows(2) {
            let dir = (seg[1] - seg[0]).normalize_or_zero();
            if dir == Vec3::ZERO {
                continue;
            }
            let side = up.cross(dir).normalize_or_zero() * (0.5 * width);
            let q = [seg[0] - side, seg[1] - side, seg[1] + side, seg[0] + side];
            for i in [0, 1, 2, 0, 2, 3] {
                self.push(q[i], up, color, Vec2::ZERO, Material::Unlit);
            }
        }
    }

    /// A 7-segment digit `d` (0–9) lying in the local x–y plane at height `z`, `height` m tall, reading
    /// upright along +y.
    pub fn digit(
        &mut self,
        world_from_local: &Mat4,
        d: u32,
        center: Vec3,
        height: f32,
        color: [f32; 4],
    ) {
        // Segments a..g: (x0, y0, x1, y1) in a unit cell 0.5 wide, 1 tall, centred.
        const SEGMENTS: [(f32, f32, f32, f32); 7] = [
            (-0.25, 0.5, 0.25, 0.5),
            (0.25, 0.5, 0.25, 0.0),
            (0.25, 0.0, 0.25, -0.5),
            (-0.25, -0.5, 0.25, -0.5),
            (-0.25, 0.0, -0.25, -0.5),
            (-0.25, 0.5, -0.25, 0.0),
            (-0.25, 0.0, 0.25, 0.0),
        ];
        const ON: [u8; 10] = [
            0b0111111, 0b0000110, 0b1011011, 0b1001111, 0b1100110, 0b1101101, 0b1111101, 0b0000111,
            0b1111111, 0b1101111,
        ];
        let bits = ON[(d % 10) as usize];
        let t = 0.14 * height;
        for (k, (x0, y0, x1, y1)) in SEGMENTS.iter().enumerate() {
            if bits & (1 << k) == 0 {
                continue;
            }
            let (a, b) = (Vec2::new(*x0, *y0) * height, Vec2::new(*x1, *y1) * height);
            let (lo, hi) = (
                a.min(b) - Vec2::splat(t / 2.0),
                a.max(b) + Vec2::splat(t / 2.0),
            );
            let z = center.z;
            let q = [
                Vec3::new(center.x + lo.x, center.y + lo.y, z),
                Vec3::new(center.x + hi.x, center.y + lo.y, z),
                Vec3::new(center.x + hi.x, center.y + hi.y, z),
                Vec3::new(center.x + lo.x, center.y + hi.y, z),
            ];
            self.quad(world_from_local, q, color, Material::Unlit);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_straight_trail_becomes_a_few_quads_and_a_bend_stays() {
        let mut trail: Vec<Vec3> = (0..500)
            .map(|i| Vec3::new(i as f32 * 0.02, 0.0, 0.0))
            .collect();
        trail.push(Vec3::new(9.98, 1.0, 0.0));
        let mut mesh = MeshBuilder::default();
        mesh.ribbon(&trail, Vec3::Z, 0.03, [1.0; 4]);
        let quads = mesh.vertices.len() / 6;
        assert!(quads <= 500 / 63 + 2, "{quads} quads");
        // The last (bent) segment is drawn: some vertex lies near y = 1.
        assert!(
            mesh.vertices
                .iter()
                .any(|v| (v.position[1] - 1.0).abs() < 0.02)
        );
    }
}
