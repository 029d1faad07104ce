//! World files (being built).

use crate::geometry::Polygon;
use std::path::Path;

/// A part definition.
#[derive(Clone, Debug)]
pub struct PartDef {
    /// Name.
    pub name: String,
    /// The polygon in the part's own frame.
    pub polygon: Polygon,
}

/// A loaded world.
#[derive(Clone, Debug)]
pub struct World {
    /// Parts.
    pub parts: Vec<PartDef>,
}

impl World {
    /// The part named `name`.
    pub fn part(&self, name: &str) -> Option<&PartDef> {
        self.parts.iter().find(|p| p.name == name)
    }
}

/// A world file error.
#[derive(Debug, thiserror::Error)]
#[error("{0}")]
pub struct WorldError(pub String);

/// Loads a world file.
pub fn load_world(path: &Path) -> Result<World, WorldError> {
    Err(WorldError(format!("{}: not built yet", path.display())))
}
