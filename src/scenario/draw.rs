//! What a run draws on `/scene`: the static world once, and each part and pusher in its own
//! frame (moved by `/tf`).

use super::World;
use crate::geometry::{pt, Point, Polygon};
use crate::log::{Disc, Fill, Label, Polyline, Rgba, SceneEntity};

/// Colours used across the scene and the SVG pictures.
pub mod colours {
    use crate::log::Rgba;
    /// Fences.
    pub const FENCE: Rgba = Rgba::rgb(0.35, 0.35, 0.40);
    /// Parts.
    pub const PART: Rgba = Rgba::rgb(0.20, 0.45, 0.85);
    /// Pushers.
    pub const PUSHER: Rgba = Rgba::rgb(0.85, 0.45, 0.15);
    /// Sensors.
    pub const SENSOR: Rgba = Rgba::rgb(0.80, 0.10, 0.40);
    /// Conveyor belts.
    pub const BELT: Rgba = Rgba::rgb(0.55, 0.55, 0.25);
    /// Disc robots.
    pub const ROBOT: Rgba = Rgba::rgb(0.30, 0.65, 0.35);
}

fn closed(points: Vec<Point>, colour: Rgba, thickness: f64) -> Polyline {
    Polyline {
        points,
        closed: true,
        colour,
        thickness,
    }
}

/// The static world in the `world` frame: fences (their working face and wall), conveyor belts,
/// table bounds, sensor sites and probe homes. A movable fence is drawn in its own frame (named
/// after it, at the identity where the world file puts it), so `/tf` moves it.
pub fn static_entities(world: &World) -> Vec<SceneEntity> {
    let mut out = Vec::new();
    for f in &world.fences {
        let frame = if f.movable { f.name.as_str() } else { "world" };
        let d = (f.to - f.from).normalize();
        let right = crate::geometry::Vector::new(d.y, -d.x) * f.thickness;
        let wall = vec![f.from, f.to, f.to + right, f.from + right];
        let mut e = SceneEntity::new(format!("fence/{}", f.name), frame).polyline(Polyline {
            points: vec![f.from, f.to],
            closed: false,
            colour: colours::FENCE,
            thickness: 2.0,
        });
        if let Ok(p) = Polygon::new(wall) {
            e = e.fill(Fill {
                polygon: p,
                colour: colours::FENCE.with_alpha(0.5),
            });
        }
        out.push(e.label(Label {
            at: f.from + (f.to - f.from) * 0.5,
            text: f.name.clone(),
            size: 12.0,
        }));
    }
    for c in &world.conveyors {
        let r = vec![c.min, pt(c.max.x, c.min.y), c.max, pt(c.min.x, c.max.y)];
        out.push(
            SceneEntity::new(format!("conveyor/{}", c.name), "world").polyline(closed(
                r,
                colours::BELT,
                1.0,
            )),
        );
    }
    if let Some((lo, hi)) = world.table.bounds {
        let r = vec![lo, pt(hi.x, lo.y), hi, pt(lo.x, hi.y)];
        out.push(SceneEntity::new("table", "world").polyline(closed(
            r,
            Rgba::rgb(0.6, 0.6, 0.6),
            1.0,
        )));
    }
    let size = world
        .parts
        .iter()
        .map(|p| p.polygon.radius_about_centroid())
        .fold(1.0, f64::max);
    for s in &world.cone_sensors {
        out.push(
            SceneEntity::new(format!("sensor/{}", s.name), "world")
                .disc(Disc {
                    centre: s.site,
                    radius: 0.08 * size,
                    colour: colours::SENSOR,
                    filled: true,
                })
                .label(Label {
                    at: s.site,
                    text: s.name.clone(),
                    size: 12.0,
                }),
        );
    }
    for p in &world.probes {
        out.push(
            SceneEntity::new(format!("probe/{}/home", p.name), "world")
                .disc(Disc {
                    centre: p.home,
                    radius: 0.06 * size,
                    colour: Rgba::rgb(0.58, 0.20, 0.72),
                    filled: false,
                })
                .label(Label {
                    at: p.home,
                    text: format!("{} (home)", p.name),
                    size: 12.0,
                }),
        );
    }
    for d in &world.detectors {
        out.push(
            SceneEntity::new(format!("detector/{}", d.name), "world").disc(Disc {
                centre: d.at,
                radius: 0.04 * size,
                colour: colours::SENSOR,
                filled: true,
            }),
        );
    }
    out
}

/// A body drawn in its own frame (`frame_id` = its name), moved by `/tf`.
pub fn body_entity(name: &str, polygon: &Polygon, colour: Rgba) -> SceneEntity {
    SceneEntity::new(format!("body/{name}"), name)
        .polyline(closed(polygon.vertices().to_vec(), colour, 2.0))
        .fill(Fill {
            polygon: polygon.clone(),
            colour: colour.with_alpha(0.35),
        })
        .disc(Disc {
            centre: polygon.centroid(),
            radius: 0.03 * polygon.radius_about_centroid(),
            colour,
            filled: true,
        })
}
