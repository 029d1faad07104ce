//! World and scenario files: serde types, loading and validation with precise errors, the
//! timeline runner and expectations.

mod world;

pub use world::{load_world, PartDef, World, WorldError};
