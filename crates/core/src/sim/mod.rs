//! The simulation core: plant, regressor, controller, reference, integrators and the stepping API.
//!
//! Pure numerics on nalgebra: no I/O, no graphics, no allocation per step.

pub mod adaptation;
pub mod adaptive;
pub mod allocation;
pub mod controller;
pub mod events;
pub mod information;
pub mod integrator;
pub mod math;
pub mod model;
pub mod param_error;
pub mod params;
pub mod reference;
pub mod regressor;
pub mod simulation;
mod smallest_eigenvalue;

pub use adaptation::AdaptationLaw;
pub use adaptive::Integrator;
pub use allocation::AllocationMethod;
pub use events::{ControllerChange, Event, PlantChange, payload_moved};
pub use param_error::ParamError;
pub use params::{ControllerConfig, CoriolisModel, Gains, PlantParams, RegressorVariant};
pub use reference::{AxisReference, Reference, SineTerm};
pub use simulation::{Checkpoint, CogEstimate, Divergence, Simulation, SimulationConfig, Snapshot};

/// A small deterministic generator (xorshift) of numbers in [0, 1), so that randomised unit tests see the same
/// cases on every run.
#[cfg(test)]
pub(crate) fn uniform_sequence(seed: u64) -> impl FnMut() -> f64 {
    let mut state = seed;
    move || {
        state ^= state << 13;
        state ^= state >> 7;
        state ^= state << 17;
        (state >> 11) as f64 / (1_u64 << 53) as f64
    }
}
