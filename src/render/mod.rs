//! SVG pictures of worlds, runs and results. Each area draws its figures in its own file on top
//! of the small [`Svg`] builder.

pub mod caging;
pub mod feeding;
pub mod inscription;
pub mod log;
pub mod probing;
pub mod sampling;
mod svg;
pub mod world;

pub use svg::{Style, Svg};
