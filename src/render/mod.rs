//! SVG pictures of worlds, runs and results. Each area draws its figures in its own file on top
//! of the small [`Svg`] builder.

pub mod sampling;
mod svg;

pub use svg::{Style, Svg};
