//! Sensing by inscription: poses of a known convex part consistent with cone views
//! (Jia & Erdmann 1994, §2 and §4).
//!
//! - [`Cone`], [`HalfPlane`]: readings and the constraints they impose (§2.1);
//! - [`one_cone_locus`]: Algorithm 1, the piecewise elliptic locus in one cone (§2.2.1–2.2.2);
//! - [`poses_from_cones`]: Algorithm 2, all poses for m ≥ 2 cones (§2.2.3–2.2.4), exact or
//!   with noisy rays ([`Tolerance`], §4);
//! - [`embed_in_half_planes`]: Theorem 1, three half-planes; [`inscribe_in_polygon`]: polygon
//!   inscription (§2.2.4);
//! - [`worst_case`]: Appendix A's 6n construction;
//! - [`instances`]: the random instances of §2.3's experiments.

mod cone;
mod error;
mod half_planes;
pub mod instances;
mod locus;
mod many_cones;
mod prepared;
mod robust;
mod two_cones;
pub mod worst_case;

#[cfg(test)]
mod tests;

pub use cone::{Cone, HalfPlane};
pub use error::InscriptionError;
pub use half_planes::{embed_in_half_planes, embed_prepared, inscribe_in_polygon};
pub use locus::{locus_prepared, one_cone_locus, Locus, LocusCurve, LocusPiece};
pub use many_cones::{poses_from_cones, poses_from_cones_prepared};
pub use prepared::PreparedPart;
pub use robust::{PoseCandidate, PoseTolerance, Tolerance, EXACT_REL};
