//! The Rapier world: built from a [`crate::scenario::World`], stepped at a fixed timestep, with
//! table (support) friction, pushers, conveyors and settle detection. Rapier and glam types stay
//! inside this module; conversion lives in `convert`.

mod convert;
mod support_friction;
mod world;

pub use support_friction::SupportFriction;
pub use world::{SimError, SimFault, SimPart, SimWorld};
