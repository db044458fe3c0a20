//! The simulation core: plant, regressor, controller, reference, integrator and the stepping API.
//!
//! Pure numerics on nalgebra: no I/O, no graphics, no allocation per step.

pub mod controller;
pub mod integrator;
pub mod model;
pub mod params;
pub mod reference;
pub mod regressor;
pub mod simulation;

pub use params::{
    ControllerConfig, CoriolisModel, Gains, ParamError, PlantParams, RegressorVariant,
};
pub use reference::{AxisReference, Reference, SineTerm};
pub use simulation::{Divergence, Simulation, SimulationConfig, Snapshot};
