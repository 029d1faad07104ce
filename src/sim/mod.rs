//! The Rapier world: built from a [`crate::scenario::World`], stepped at a fixed timestep, with
//! table (support) friction, pushers, conveyors and settle detection. Rapier and glam types stay
//! inside this module; conversion lives in `convert`.

mod cage_controller;
mod convert;
mod support_friction;
mod vibration;
mod world;

pub use cage_controller::{
    random_disturbance, CageController, CageStep, ControllerParams, DisturbanceScale,
    TransportError,
};
pub use support_friction::SupportFriction;
pub use vibration::Vibration;
pub use world::{SimError, SimFault, SimPart, SimWorld};
