//! Analytic stable poses of parts pushed against fences: the corner potential
//! (Jia & Erdmann 1994, §3.1, Fig. 7), the single-fence radius and push functions
//! (Goldberg 1993), and fence-feeder plans (Peshkin & Sanderson 1988; Berretty et al. 2001).

mod basin;
mod congruence;
mod corner;
mod error;
mod feeder;
mod fence;
mod hull;
mod matching;
mod radius;

pub use basin::Basin;
pub use congruence::congruent_poses;
pub use corner::{
    corner_potential, corner_stable_poses, CornerContacts, CornerPose, CornerPoses,
    BREAKPOINT_MERGE,
};
pub use error::FeedingError;
pub use feeder::{
    fence_push_angle, plan_fence_feeder, BeltSide, FeederConfig, FencePlan, FenceStep,
};
pub use fence::{fence_stable_poses, FencePose, FencePoses};
pub use hull::PushHull;
pub use matching::match_pose;
pub use radius::RadiusFunction;

#[cfg(test)]
mod oracle_tests;
