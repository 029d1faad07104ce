//! tabletop: a Rapier 2D simulator for manipulating planar parts.
//!
//! Parts are pushed against fences until they rest in stable poses ([`feeding`]); sensors see them
//! as cones, point detectors and proximity probes, and the algorithms of [`sensing`] recover their
//! pose or shape; disc robots carry them in a deforming cage checked against the coverage diameter
//! ([`caging`]). The Rapier world lives in [`sim`], files in [`scenario`], logs in [`log`].
#![warn(missing_docs)]

pub mod caging;
pub mod cli;
pub mod experiments;
pub mod feeding;
pub mod geometry;
pub mod log;
pub mod render;
pub mod scenario;
pub mod sensing;
pub mod sim;
pub mod units;
