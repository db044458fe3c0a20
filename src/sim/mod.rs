//! The simulation core: plant, regressor, controller, reference, integrator and the stepping API.
//!
//! Pure numerics on nalgebra: no I/O, no graphics, no allocation per step.

pub mod adaptation;
pub mod allocation;
pub mod controller;
pub mod events;
pub mod information;
pub mod integrator;
pub mod model;
pub mod param_error;
pub mod params;
pub mod reference;
pub mod regressor;
pub mod simulation;

pub use adaptation::AdaptationLaw;
pub use allocation::AllocationMethod;
pub use events::{ControllerChange, Event, PlantChange, payload_moved};
pub use param_error::ParamError;
pub use params::{ControllerConfig, CoriolisModel, Gains, PlantParams, RegressorVariant};
pub use reference::{AxisReference, Reference, SineTerm};
pub use simulation::{Checkpoint, CogEstimate, Divergence, Simulation, SimulationConfig, Snapshot};
