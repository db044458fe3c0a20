//! The world around the robot and the scene drawn of it, as plain data: the reference path, plane, trail and
//! camera ([`world`]), the triangles and labels of a frame ([`scene`], [`mesh`], [`camera`], [`picking`]), and
//! what every plot and figure shows ([`plot_spec`], [`palette`], [`axis`], [`labels`]). No GPU: the renderer
//! (`mecanum-render`) draws these.

pub mod axis;
pub mod camera;
pub mod fonts;
pub mod labels;
pub mod mesh;
pub mod palette;
pub mod picking;
pub mod plot_spec;
pub mod polyline;
pub mod scene;
pub mod world;
