//! Pictures of a run from its MCAP log alone: the `/scene` entities as they stand at the end of
//! the run (or at a chosen time), each in its frame, placed by the last `/tf` transform of that
//! frame, with every moving frame's path and its first pose dashed.
//!
//! The log is the record of what a run saw and decided, so the picture needs neither the world
//! nor the scenario file: fences, sensors and parts are the static and body entities the runner
//! drew; cone rays, locus curves and candidate poses are the entities the sensing actions drew.

use super::{Style, Svg};
use crate::geometry::{Point, Pose, Vector};
use crate::log::{Body, LogMessage, SCENE_TOPIC, TF_TOPIC};
use foxglove::messages as fg;

/// What to draw and where.
#[derive(Clone, Debug, Default)]
pub struct LogView {
    /// Draw the scene as it stood at this simulation time (seconds); `None`: the end of the log.
    pub at: Option<f64>,
    /// Only this world rectangle `(lo, hi)`; `None`: everything drawn.
    pub focus: Option<(Point, Point)>,
    /// Entities whose id starts with one of these are left out.
    pub hide: Vec<String>,
    /// Caption (default: a summary of what is drawn).
    pub title: Option<String>,
}

/// The scene of a log at one time: entities in order of first appearance, the last transform of
/// every frame and the path of each frame's origin.
#[derive(Clone, Debug, Default)]
pub struct LogScene {
    /// Live entities, in the order they first appeared.
    pub entities: Vec<fg::SceneEntity>,
    /// Frame name, its poses in time order (`/tf`, parent `world`).
    pub frames: Vec<(String, Vec<Pose>)>,
    /// Time of the last message taken (seconds).
    pub end: f64,
}

impl LogScene {
    /// Replays `/scene` and `/tf` up to time `at` (all of the log when `None`).
    pub fn replay(messages: &[LogMessage], at: Option<f64>) -> LogScene {
        let mut s = LogScene::default();
        for m in messages {
            if at.is_some_and(|t| m.time() > t + 1e-12) {
                break;
            }
            match (&m.body, m.topic.as_str()) {
                (Body::SceneUpdate(u), SCENE_TOPIC) => s.apply(u),
                (Body::FrameTransforms(tf), TF_TOPIC) => {
                    for t in &tf.transforms {
                        s.push_transform(t);
                    }
                }
                _ => {}
            }
            s.end = s.end.max(m.time());
        }
        s
    }

    fn apply(&mut self, u: &fg::SceneUpdate) {
        use fg::scene_entity_deletion::Type;
        for d in &u.deletions {
            if d.r#type == Type::All as i32 {
                self.entities.clear();
            } else {
                self.entities.retain(|e| e.id != d.id);
            }
        }
        for e in &u.entities {
            match self.entities.iter_mut().find(|o| o.id == e.id) {
                Some(o) => *o = e.clone(),
                None => self.entities.push(e.clone()),
            }
        }
    }

    fn push_transform(&mut self, t: &fg::FrameTransform) {
        let p = pose_of(t.translation.as_ref(), t.rotation.as_ref());
        match self.frames.iter_mut().find(|(n, _)| *n == t.child_frame_id) {
            Some((_, v)) => v.push(p),
            None => self.frames.push((t.child_frame_id.clone(), vec![p])),
        }
    }

    /// The last pose of `frame` (`world` is the identity); `None` for a frame never placed.
    pub fn frame_pose(&self, frame: &str) -> Option<Pose> {
        if frame == "world" || frame.is_empty() {
            return Some(Pose::identity());
        }
        self.frames
            .iter()
            .find(|(n, _)| n == frame)
            .and_then(|(_, v)| v.last().copied())
    }
}

/// The planar pose of a Foxglove translation and rotation (rotation about z).
fn pose_of(t: Option<&fg::Vector3>, q: Option<&fg::Quaternion>) -> Pose {
    let (x, y) = t.map_or((0.0, 0.0), |t| (t.x, t.y));
    let theta = q.map_or(0.0, |q| 2.0 * q.z.atan2(q.w));
    Pose::new(x, y, theta)
}

fn compose(outer: &Pose, inner: &Pose) -> Pose {
    let p = outer.apply(&Point::new(inner.x, inner.y));
    Pose::new(p.x, p.y, outer.theta + inner.theta)
}

fn hex(c: Option<&fg::Color>) -> (String, f64) {
    let c = c.cloned().unwrap_or(fg::Color {
        r: 0.3,
        g: 0.3,
        b: 0.3,
        a: 1.0,
    });
    let b = |v: f64| (v.clamp(0.0, 1.0) * 255.0).round() as u8;
    (
        format!("#{:02x}{:02x}{:02x}", b(c.r), b(c.g), b(c.b)),
        c.a.clamp(0.0, 1.0),
    )
}

/// One primitive's points in world coordinates.
fn placed(frame: &Pose, local: Option<&fg::Pose>, pts: &[fg::Point3]) -> Vec<Point> {
    let lp = local.map_or(Pose::identity(), |p| {
        pose_of(p.position.as_ref(), p.orientation.as_ref())
    });
    let full = compose(frame, &lp);
    pts.iter()
        .map(|p| full.apply(&Point::new(p.x, p.y)))
        .collect()
}

/// Everything an entity puts in the plane (for the picture's extent).
fn entity_points(e: &fg::SceneEntity, frame: &Pose) -> Vec<Point> {
    let mut v = Vec::new();
    for l in &e.lines {
        v.extend(placed(frame, l.pose.as_ref(), &l.points));
    }
    for t in &e.triangles {
        v.extend(placed(frame, t.pose.as_ref(), &t.points));
    }
    for c in &e.cylinders {
        let r = c.size.as_ref().map_or(0.0, |s| 0.5 * s.x);
        let o = placed(frame, c.pose.as_ref(), &[fg::Point3::default()])[0];
        v.push(o + Vector::new(r, r));
        v.push(o - Vector::new(r, r));
    }
    v
}

/// Draws a log's scene. Entities are drawn in order of first appearance: filled areas first, then
/// lines, discs and labels on top, then for every moving frame its path (grey, dashed) and, if
/// it moved, the outline of its entities at the first pose (dashed).
pub fn draw_log_scene(scene: &LogScene, view: &LogView) -> String {
    let shown: Vec<(&fg::SceneEntity, Pose)> = scene
        .entities
        .iter()
        .filter(|e| !view.hide.iter().any(|h| e.id.starts_with(h.as_str())))
        .filter_map(|e| scene.frame_pose(&e.frame_id).map(|p| (e, p)))
        .collect();
    let pts: Vec<Point> = match view.focus {
        Some((lo, hi)) => vec![lo, hi],
        None => shown
            .iter()
            .flat_map(|(e, p)| entity_points(e, p))
            .collect(),
    };
    let mut svg = Svg::fitting(pts.iter(), 900.0);
    let px = svg.scale();
    let width = |l: &fg::LinePrimitive| {
        if l.scale_invariant {
            l.thickness
        } else {
            (l.thickness * px).clamp(0.6, 4.0)
        }
    };
    // Paths of the moving frames, under everything.
    for (name, poses) in &scene.frames {
        let c = frame_centre(scene, name);
        let path: Vec<Point> = poses.iter().map(|p| p.apply(&c)).collect();
        if path.len() > 1 {
            svg.polyline(&path, &Style::stroke("#888888", 1.0).dashed());
        }
    }
    for (e, frame) in &shown {
        for t in &e.triangles {
            let (fill, a) = hex(t.color.as_ref());
            let p = placed(frame, t.pose.as_ref(), &t.points);
            let style = Style {
                stroke: "none".into(),
                ..Style::filled(&fill, a, "none")
            };
            if t.indices.is_empty() {
                for tri in p.chunks_exact(3) {
                    svg.polygon_points(tri, &style);
                }
            } else {
                // Our writer lists the polygon's vertices and indexes its triangles.
                svg.polygon_points(&p, &style);
            }
        }
    }
    // Where each moving entity started, dashed.
    for (e, _) in &shown {
        if let Some(first) = first_pose_if_moved(scene, &e.frame_id) {
            for l in &e.lines {
                let (stroke, _) = hex(l.color.as_ref());
                let p = placed(&first, l.pose.as_ref(), &l.points);
                svg.polygon_points(&p, &Style::stroke(&stroke, 1.0).dashed());
            }
        }
    }
    for (e, frame) in &shown {
        for l in &e.lines {
            let (stroke, _) = hex(l.color.as_ref());
            let style = Style::stroke(&stroke, width(l));
            let p = placed(frame, l.pose.as_ref(), &l.points);
            use fg::line_primitive::Type;
            match Type::try_from(l.r#type).unwrap_or(Type::LineStrip) {
                Type::LineLoop => {
                    svg.polygon_points(&p, &style);
                }
                Type::LineList => {
                    for s in p.chunks_exact(2) {
                        svg.line(&s[0], &s[1], &style);
                    }
                }
                Type::LineStrip => {
                    svg.polyline(&p, &style);
                }
            }
        }
        for c in &e.cylinders {
            let (fill, a) = hex(c.color.as_ref());
            let o = placed(frame, c.pose.as_ref(), &[fg::Point3::default()])[0];
            let r = c.size.as_ref().map_or(0.0, |s| 0.5 * s.x);
            svg.circle(&o, r, &Style::filled(&fill, a, &fill));
        }
        for t in &e.texts {
            let o = placed(frame, t.pose.as_ref(), &[fg::Point3::default()])[0];
            svg.text(&o, &format!(" {}", t.text), 11.0, "#222233");
        }
    }
    let title = view.title.clone().unwrap_or_else(|| {
        format!(
            "log at t = {:.3} s: {} entities, {} moving frames",
            scene.end,
            shown.len(),
            scene.frames.len()
        )
    });
    svg.title(&title);
    svg.finish()
}

/// The first pose of `frame` when it differs from its last (the frame moved).
fn first_pose_if_moved(scene: &LogScene, frame: &str) -> Option<Pose> {
    let (_, v) = scene.frames.iter().find(|(n, _)| n == frame)?;
    let (a, b) = (v.first()?, v.last()?);
    let moved = (a.x - b.x).hypot(a.y - b.y) > 1e-9 || (a.theta - b.theta).abs() > 1e-9;
    moved.then_some(*a)
}

/// The point of `frame` whose path is drawn: the centre of the first disc an entity in that
/// frame draws (the runner marks each body's centroid), else the frame's origin.
fn frame_centre(scene: &LogScene, frame: &str) -> Point {
    scene
        .entities
        .iter()
        .filter(|e| e.frame_id == frame)
        .flat_map(|e| e.cylinders.iter())
        .find_map(|c| {
            c.pose
                .as_ref()?
                .position
                .as_ref()
                .map(|p| Point::new(p.x, p.y))
        })
        .unwrap_or(Point::new(0.0, 0.0))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geometry::pt;
    use crate::log::{Polyline, Rgba, SceneEntity};

    fn entity_msg(t: f64, entities: &[SceneEntity], deletions: &[&str]) -> LogMessage {
        let ts = fg::Timestamp::new(0, 0);
        LogMessage {
            topic: SCENE_TOPIC.into(),
            log_time_ns: crate::log::seconds_to_nanos(t).unwrap(),
            publish_time_ns: 0,
            schema: "foxglove.SceneUpdate".into(),
            body: Body::SceneUpdate(fg::SceneUpdate {
                deletions: deletions
                    .iter()
                    .map(|id| fg::SceneEntityDeletion {
                        timestamp: Some(ts),
                        r#type: fg::scene_entity_deletion::Type::MatchingId as i32,
                        id: id.to_string(),
                    })
                    .collect(),
                entities: entities.iter().map(|e| e.to_foxglove(ts)).collect(),
            }),
        }
    }

    fn tf_msg(t: f64, frame: &str, p: Pose) -> LogMessage {
        LogMessage {
            topic: TF_TOPIC.into(),
            log_time_ns: crate::log::seconds_to_nanos(t).unwrap(),
            publish_time_ns: 0,
            schema: "foxglove.FrameTransforms".into(),
            body: Body::FrameTransforms(fg::FrameTransforms {
                transforms: vec![fg::FrameTransform {
                    timestamp: None,
                    parent_frame_id: "world".into(),
                    child_frame_id: frame.into(),
                    translation: Some(fg::Vector3 {
                        x: p.x,
                        y: p.y,
                        z: 0.0,
                    }),
                    rotation: Some(fg::Quaternion {
                        x: 0.0,
                        y: 0.0,
                        z: (0.5 * p.theta).sin(),
                        w: (0.5 * p.theta).cos(),
                    }),
                }],
            }),
        }
    }

    fn square(id: &str, frame: &str) -> SceneEntity {
        SceneEntity::new(id, frame).polyline(Polyline {
            points: vec![pt(0.0, 0.0), pt(1.0, 0.0), pt(1.0, 1.0), pt(0.0, 1.0)],
            closed: true,
            colour: Rgba::rgb(1.0, 0.0, 0.0),
            thickness: 0.1,
        })
    }

    /// Replacement, deletion and the time cut, against a hand-written sequence.
    #[test]
    fn replay_keeps_the_live_entities_and_last_transforms() {
        let msgs = vec![
            entity_msg(0.0, &[square("a", "world"), square("b", "part")], &[]),
            tf_msg(0.0, "part", Pose::new(5.0, 0.0, 0.0)),
            tf_msg(
                1.0,
                "part",
                Pose::new(5.0, 3.0, std::f64::consts::FRAC_PI_2),
            ),
            entity_msg(2.0, &[square("c", "world")], &["a"]),
        ];
        let s = LogScene::replay(&msgs, None);
        let ids: Vec<&str> = s.entities.iter().map(|e| e.id.as_str()).collect();
        assert_eq!(ids, ["b", "c"]);
        let p = s.frame_pose("part").unwrap();
        assert!((p.x - 5.0).abs() < 1e-12 && (p.y - 3.0).abs() < 1e-12);
        assert!((p.theta - std::f64::consts::FRAC_PI_2).abs() < 1e-12);
        let early = LogScene::replay(&msgs, Some(0.5));
        let ids: Vec<&str> = early.entities.iter().map(|e| e.id.as_str()).collect();
        assert_eq!(ids, ["a", "b"]);
        assert_eq!(early.frame_pose("part").unwrap().y, 0.0);
        assert!(early.frame_pose("never").is_none());
    }

    /// The part's outline is drawn at its last pose: the square's far corner (1, 1) in the part
    /// frame lands at (5 − 1, 3 + 1) after a quarter turn and the shift (5, 3).
    #[test]
    fn entities_are_drawn_at_their_frames_pose() {
        let msgs = vec![
            entity_msg(0.0, &[square("a", "world"), square("b", "part")], &[]),
            tf_msg(0.0, "part", Pose::new(5.0, 0.0, 0.0)),
            tf_msg(
                1.0,
                "part",
                Pose::new(5.0, 3.0, std::f64::consts::FRAC_PI_2),
            ),
        ];
        let s = LogScene::replay(&msgs, None);
        let (e, p) = (&s.entities[1], s.frame_pose("part").unwrap());
        let pts = entity_points(e, &p);
        assert!(
            pts.iter().any(|q| (q - pt(4.0, 4.0)).norm() < 1e-12),
            "{pts:?}"
        );
        let svg = draw_log_scene(&s, &LogView::default());
        // Two solid squares and the moved one's dashed start.
        assert_eq!(svg.matches("<polygon").count(), 3, "{svg}");
        assert_eq!(svg.matches("stroke-dasharray").count(), 2, "path and start");
        let hidden = draw_log_scene(
            &s,
            &LogView {
                hide: vec!["b".into()],
                ..Default::default()
            },
        );
        assert_eq!(hidden.matches("<polygon").count(), 1);
    }
}
