//! The papers' sensing algorithms. Each takes readings and returns pose or shape estimates.
//!
//! - [`inscription`]: cone views (Jia & Erdmann 1994, §2 and §4);
//! - [`sampling`]: point detectors (Jia & Erdmann 1994, §3);
//! - [`probing`]: proximity probes (Adler, Panahi, van der Stappen & Goldberg).
//!
//! [`scene`] is the small trait through which sensors observe parts, so the same code reads the
//! live Rapier world and a plain geometric scene.

pub mod inscription;
pub mod probing;
pub mod sampling;
pub mod scene;
