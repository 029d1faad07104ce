//! MCAP logs, read back with the `mcap` crate's own reader (never through `tabletop::log`'s
//! writer code): channels, schemas by name, every message decoded with prost into the foxglove
//! type and compared by value with what the test asked to write; summary, statistics and
//! indexes; temp-then-rename; determinism; corrupt files.

use super::assert_exit;
use foxglove::messages as fg;
use prost::Message as _;
use serde_json::json;
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use tabletop::geometry::{pt, Polygon, Pose};
use tabletop::log::{
    decode_all, summarize, Disc, Expectation, Fill, Label, Level, LogError, LogWriter, Polyline,
    Rgba, SceneEntity,
};

/// A fresh, empty directory for one test, removed when the test ends (pass or fail).
struct Scratch(PathBuf);

impl std::ops::Deref for Scratch {
    type Target = Path;
    fn deref(&self) -> &Path {
        &self.0
    }
}

impl Drop for Scratch {
    fn drop(&mut self) {
        let _ = std::fs::remove_dir_all(&self.0);
    }
}

fn scratch(name: &str) -> Scratch {
    let dir = std::env::temp_dir().join(format!("tabletop-it-log-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    Scratch(dir)
}

const ORANGE: Rgba = Rgba::rgb(0.9, 0.5, 0.1);
const BLUE: Rgba = Rgba::new(0.1, 0.3, 0.9, 0.5);

fn part_entity() -> SceneEntity {
    SceneEntity::new("part/l", "l")
        .polyline(Polyline {
            points: vec![
                pt(0.0, 0.0),
                pt(20.0, 0.0),
                pt(20.0, 10.0),
                pt(10.0, 10.0),
                pt(10.0, 20.0),
                pt(0.0, 20.0),
            ],
            closed: true,
            colour: ORANGE,
            thickness: 0.5,
        })
        .fill(Fill {
            polygon: Polygon::new(vec![
                pt(0.0, 0.0),
                pt(20.0, 0.0),
                pt(20.0, 10.0),
                pt(10.0, 10.0),
                pt(10.0, 20.0),
                pt(0.0, 20.0),
            ])
            .unwrap(),
            colour: ORANGE.with_alpha(0.3),
        })
        .label(Label {
            at: pt(5.0, 5.0),
            text: "L".into(),
            size: 3.0,
        })
}

fn sensor_entity() -> SceneEntity {
    SceneEntity::new("sensor/ray", "world")
        .polyline(Polyline {
            points: vec![pt(-50.0, 30.0), pt(0.0, 0.0)],
            closed: false,
            colour: BLUE,
            thickness: 0.25,
        })
        .disc(Disc {
            centre: pt(-50.0, 30.0),
            radius: 2.0,
            colour: BLUE,
            filled: true,
        })
        .disc(Disc {
            centre: pt(40.0, 40.0),
            radius: 5.0,
            colour: ORANGE,
            filled: false,
        })
}

/// Writes one log with every kind of message; returns the messages' times in order of writing.
fn write_everything(path: &Path) -> PathBuf {
    let mut log = LogWriter::create(path).unwrap();
    log.register_json(
        "/sensors/cones",
        "tabletop.Cone",
        &json!({"type": "object"}),
    )
    .unwrap();
    log.scene(0.0, &[part_entity(), sensor_entity()]).unwrap();
    log.poses(
        0.0,
        "world",
        &[
            ("l".to_string(), Pose::new(30.0, 40.0, 0.0)),
            (
                "square".to_string(),
                Pose::new(-5.0, 2.5, std::f64::consts::FRAC_PI_2),
            ),
        ],
    )
    .unwrap();
    log.event(0.25, Level::Info, "push", "push toward 225°")
        .unwrap();
    log.json(
        "/sensors/cones",
        0.5,
        &json!({"apex": [1.0, 2.0], "hit": true}),
    )
    .unwrap();
    log.json("/settle", 0.75, &json!({"part": "l", "speed": 0.001}))
        .unwrap();
    log.scene_update(1.0, &["sensor/ray"], &[]).unwrap();
    log.event(1.25, Level::Error, "expect", "l is not in the corner")
        .unwrap();
    log.expectation(
        1.5,
        &Expectation {
            what: "l rests against x0 and y0".into(),
            passed: false,
            detail: "gap to y0 is 3.2 mm".into(),
        },
    )
    .unwrap();
    log.clear_scene(2.0).unwrap();
    log.finish().unwrap()
}

fn header_library(bytes: &[u8]) -> String {
    match mcap::read::LinearReader::new(bytes).unwrap().next() {
        Some(Ok(mcap::records::Record::Header(h))) => h.library,
        other => panic!("first record is not a header: {other:?}"),
    }
}

fn lp(points: &[(f64, f64)]) -> Vec<fg::Point3> {
    points
        .iter()
        .map(|&(x, y)| fg::Point3 { x, y, z: 0.0 })
        .collect()
}

fn fcolour(c: Rgba) -> Option<fg::Color> {
    Some(fg::Color {
        r: c.r,
        g: c.g,
        b: c.b,
        a: c.a,
    })
}

/// Oracle: rotate (1, 0, 0) by a unit quaternion (q v q*), expanded by hand.
fn rotate_x_axis(q: &fg::Quaternion) -> (f64, f64, f64) {
    let (x, y, z, w) = (q.x, q.y, q.z, q.w);
    (
        1.0 - 2.0 * (y * y + z * z),
        2.0 * (x * y + w * z),
        2.0 * (x * z - w * y),
    )
}

#[test]
fn every_kind_of_message_reads_back_with_the_mcap_reader() {
    let dir = scratch("every-kind");
    let path = write_everything(&dir.join("run.mcap"));
    let bytes = std::fs::read(&path).unwrap();
    assert_eq!(
        header_library(&bytes),
        format!("tabletop {}", env!("CARGO_PKG_VERSION"))
    );

    // Channels and schemas, by name, from the summary.
    let summary = mcap::Summary::read(&bytes)
        .unwrap()
        .expect("a summary section");
    let mut by_topic: BTreeMap<String, (String, String, String)> = BTreeMap::new();
    for c in summary.channels.values() {
        let s = c.schema.as_ref().expect("every channel has a schema");
        by_topic.insert(
            c.topic.clone(),
            (
                s.name.clone(),
                s.encoding.clone(),
                c.message_encoding.clone(),
            ),
        );
    }
    let want = |n: &str, e: &str, m: &str| (n.to_string(), e.to_string(), m.to_string());
    let expected: BTreeMap<String, (String, String, String)> = [
        (
            "/scene",
            want("foxglove.SceneUpdate", "protobuf", "protobuf"),
        ),
        (
            "/poses",
            want("foxglove.PosesInFrame", "protobuf", "protobuf"),
        ),
        (
            "/tf",
            want("foxglove.FrameTransforms", "protobuf", "protobuf"),
        ),
        ("/events", want("foxglove.Log", "protobuf", "protobuf")),
        (
            "/sensors/cones",
            want("tabletop.Cone", "jsonschema", "json"),
        ),
        ("/settle", want("tabletop.Any", "jsonschema", "json")),
        (
            "/expectations",
            want("tabletop.Expectation", "jsonschema", "json"),
        ),
    ]
    .into_iter()
    .map(|(k, v)| (k.to_string(), v))
    .collect();
    assert_eq!(by_topic, expected);

    // Protobuf schema data is a FileDescriptorSet that defines the named message (what Foxglove
    // needs to decode it); JSON schema data is JSON.
    for s in summary.schemas.values() {
        if s.encoding == "protobuf" {
            let fds = foxglove::prost_types::FileDescriptorSet::decode(&s.data[..]).unwrap();
            let (package, message) = s.name.split_once('.').unwrap();
            assert!(
                fds.file.iter().any(|f| f.package() == package
                    && f.message_type.iter().any(|m| m.name() == message)),
                "schema {} does not define its message",
                s.name
            );
        } else {
            serde_json::from_slice::<serde_json::Value>(&s.data).unwrap();
        }
    }

    // Each FileDescriptorSet is closed: every message type a field refers to (including the
    // google.protobuf well-known types) is defined in the set, as a decoder needs.
    for s in summary
        .schemas
        .values()
        .filter(|s| s.encoding == "protobuf")
    {
        let fds = foxglove::prost_types::FileDescriptorSet::decode(&s.data[..]).unwrap();
        fn collect(
            prefix: &str,
            msgs: &[foxglove::prost_types::DescriptorProto],
            defined: &mut Vec<String>,
            used: &mut Vec<String>,
        ) {
            for m in msgs {
                let name = format!("{prefix}.{}", m.name());
                for f in &m.field {
                    if !f.type_name().is_empty() {
                        used.push(f.type_name().to_string());
                    }
                }
                for e in &m.enum_type {
                    defined.push(format!("{name}.{}", e.name()));
                }
                collect(&name, &m.nested_type, defined, used);
                defined.push(name);
            }
        }
        let (mut defined, mut used) = (Vec::new(), Vec::new());
        for f in &fds.file {
            let prefix = format!(".{}", f.package());
            collect(&prefix, &f.message_type, &mut defined, &mut used);
            for e in &f.enum_type {
                defined.push(format!("{prefix}.{}", e.name()));
            }
        }
        for u in &used {
            assert!(
                defined.contains(u),
                "{}: `{u}` is not defined in the set",
                s.name
            );
        }
        assert!(!used.is_empty(), "{} refers to no other type?", s.name);
    }

    // Every message, in order, decoded with prost and compared by value.
    let msgs: Vec<mcap::Message> = mcap::MessageStream::new(&bytes)
        .unwrap()
        .map(|m| m.unwrap())
        .collect();
    let seen: Vec<(&str, u64)> = msgs
        .iter()
        .map(|m| (m.channel.topic.as_str(), m.log_time))
        .collect();
    assert_eq!(
        seen,
        vec![
            ("/scene", 0),
            ("/poses", 0),
            ("/tf", 0),
            ("/events", 250_000_000),
            ("/sensors/cones", 500_000_000),
            ("/settle", 750_000_000),
            ("/scene", 1_000_000_000),
            ("/events", 1_250_000_000),
            ("/expectations", 1_500_000_000),
            ("/scene", 2_000_000_000),
        ]
    );
    for m in &msgs {
        assert_eq!(m.publish_time, m.log_time);
    }

    let scene0 = fg::SceneUpdate::decode(&msgs[0].data[..]).unwrap();
    assert!(scene0.deletions.is_empty());
    assert_eq!(scene0.entities.len(), 2);
    let l = &scene0.entities[0];
    assert_eq!((l.id.as_str(), l.frame_id.as_str()), ("part/l", "l"));
    assert_eq!(l.timestamp, Some(fg::Timestamp::new(0, 0)));
    assert!(
        l.lifetime.is_none_or(|d| d == fg::Duration::new(0, 0)),
        "lives forever"
    );
    assert_eq!(l.lines.len(), 1);
    let outline = &l.lines[0];
    assert_eq!(outline.r#type, fg::line_primitive::Type::LineLoop as i32);
    assert_eq!(
        outline.points,
        lp(&[
            (0.0, 0.0),
            (20.0, 0.0),
            (20.0, 10.0),
            (10.0, 10.0),
            (10.0, 20.0),
            (0.0, 20.0)
        ])
    );
    assert_eq!((outline.thickness, outline.scale_invariant), (0.5, false));
    assert_eq!(outline.color, fcolour(ORANGE));
    // The fill's triangles tile the L (area 300): oracle is the shoelace area of the L.
    assert_eq!(l.triangles.len(), 1);
    let tri = &l.triangles[0];
    assert_eq!(tri.indices.len(), 12, "an L of 6 vertices is 4 triangles");
    let area: f64 = tri
        .indices
        .chunks(3)
        .map(|t| {
            let (a, b, c) = (
                &tri.points[t[0] as usize],
                &tri.points[t[1] as usize],
                &tri.points[t[2] as usize],
            );
            0.5 * ((b.x - a.x) * (c.y - a.y) - (b.y - a.y) * (c.x - a.x))
        })
        .sum();
    assert!((area - 300.0).abs() < 1e-9, "{area}");
    assert_eq!(tri.color, fcolour(ORANGE.with_alpha(0.3)));
    assert_eq!(l.texts.len(), 1);
    let label = &l.texts[0];
    assert_eq!((label.text.as_str(), label.font_size), ("L", 3.0));
    let pos = label.pose.as_ref().unwrap().position.as_ref().unwrap();
    assert_eq!((pos.x, pos.y, pos.z), (5.0, 5.0, 0.0));

    let s = &scene0.entities[1];
    assert_eq!(
        (s.id.as_str(), s.frame_id.as_str()),
        ("sensor/ray", "world")
    );
    // The open polyline, then the unfilled disc's outline; the filled disc is a cylinder.
    assert_eq!(s.lines.len(), 2);
    assert_eq!(
        s.lines[0].r#type,
        fg::line_primitive::Type::LineStrip as i32
    );
    assert_eq!(s.lines[0].points, lp(&[(-50.0, 30.0), (0.0, 0.0)]));
    assert_eq!(s.lines[0].color, fcolour(BLUE));
    let ring = &s.lines[1];
    assert_eq!(ring.r#type, fg::line_primitive::Type::LineLoop as i32);
    assert!(ring.points.len() >= 32);
    for p in &ring.points {
        let r = ((p.x - 40.0).powi(2) + (p.y - 40.0).powi(2)).sqrt();
        assert!((r - 5.0).abs() < 1e-12, "outline point at radius {r}");
    }
    assert_eq!(s.cylinders.len(), 1);
    let cyl = &s.cylinders[0];
    let cpos = cyl.pose.as_ref().unwrap().position.as_ref().unwrap();
    assert_eq!((cpos.x, cpos.y), (-50.0, 30.0));
    let size = cyl.size.as_ref().unwrap();
    assert_eq!((size.x, size.y), (4.0, 4.0));
    assert!(size.z > 0.0 && size.z < 0.5, "a flat disc");
    assert_eq!((cyl.bottom_scale, cyl.top_scale), (1.0, 1.0));
    assert_eq!(cyl.color, fcolour(BLUE));

    let poses = fg::PosesInFrame::decode(&msgs[1].data[..]).unwrap();
    assert_eq!(poses.frame_id, "world");
    assert_eq!(poses.poses.len(), 2);
    let tf = fg::FrameTransforms::decode(&msgs[2].data[..]).unwrap();
    assert_eq!(tf.transforms.len(), 2);
    for (k, (name, x, y, theta)) in [
        ("l", 30.0, 40.0, 0.0),
        ("square", -5.0, 2.5, std::f64::consts::FRAC_PI_2),
    ]
    .into_iter()
    .enumerate()
    {
        let p = &poses.poses[k];
        let t = &tf.transforms[k];
        assert_eq!(
            (t.parent_frame_id.as_str(), t.child_frame_id.as_str()),
            ("world", name)
        );
        let tr = t.translation.as_ref().unwrap();
        let pp = p.position.as_ref().unwrap();
        assert_eq!((tr.x, tr.y, tr.z), (x, y, 0.0));
        assert_eq!((pp.x, pp.y, pp.z), (x, y, 0.0));
        for q in [
            t.rotation.as_ref().unwrap(),
            p.orientation.as_ref().unwrap(),
        ] {
            let norm = q.x * q.x + q.y * q.y + q.z * q.z + q.w * q.w;
            assert!((norm - 1.0).abs() < 1e-15);
            let (rx, ry, rz) = rotate_x_axis(q);
            assert!(
                (rx - theta.cos()).abs() < 1e-15 && (ry - theta.sin()).abs() < 1e-15 && rz == 0.0
            );
        }
    }

    let ev = fg::Log::decode(&msgs[3].data[..]).unwrap();
    assert_eq!(ev.level, fg::log::Level::Info as i32);
    assert_eq!(
        (ev.name.as_str(), ev.message.as_str()),
        ("push", "push toward 225°")
    );
    assert_eq!(ev.timestamp, Some(fg::Timestamp::new(0, 250_000_000)));
    let ev = fg::Log::decode(&msgs[7].data[..]).unwrap();
    assert_eq!(ev.level, fg::log::Level::Error as i32);

    let cones: serde_json::Value = serde_json::from_slice(&msgs[4].data).unwrap();
    assert_eq!(cones, json!({"apex": [1.0, 2.0], "hit": true}));
    let settle: serde_json::Value = serde_json::from_slice(&msgs[5].data).unwrap();
    assert_eq!(settle, json!({"part": "l", "speed": 0.001}));

    let del = fg::SceneUpdate::decode(&msgs[6].data[..]).unwrap();
    assert!(del.entities.is_empty());
    assert_eq!(del.deletions.len(), 1);
    assert_eq!(del.deletions[0].id, "sensor/ray");
    assert_eq!(
        del.deletions[0].r#type,
        fg::scene_entity_deletion::Type::MatchingId as i32
    );

    let exp: serde_json::Value = serde_json::from_slice(&msgs[8].data).unwrap();
    assert_eq!(
        exp,
        json!({"what": "l rests against x0 and y0", "passed": false, "detail": "gap to y0 is 3.2 mm"})
    );
    let clear = fg::SceneUpdate::decode(&msgs[9].data[..]).unwrap();
    assert_eq!(clear.deletions.len(), 1);
    assert_eq!(
        clear.deletions[0].r#type,
        fg::scene_entity_deletion::Type::All as i32
    );

    // Statistics and indexes: what a seeking reader needs.
    let stats = summary.stats.as_ref().expect("statistics");
    assert_eq!(stats.message_count, 10);
    assert_eq!(stats.channel_count, 7);
    assert_eq!(stats.schema_count, 7);
    assert_eq!(
        (stats.message_start_time, stats.message_end_time),
        (0, 2_000_000_000)
    );
    assert!(!summary.chunk_indexes.is_empty());
    for ci in &summary.chunk_indexes {
        assert_eq!(ci.compression, "lz4");
        assert!(!ci.message_index_offsets.is_empty());
        let indexes = summary.read_message_indexes(&bytes, ci).unwrap();
        let indexed: usize = indexes.values().map(|v| v.len()).sum();
        let streamed = summary.stream_chunk(&bytes, ci).unwrap().count();
        assert_eq!(indexed, streamed);
    }
    let footer = mcap::read::footer(&bytes).unwrap();
    assert!(footer.summary_start > 0 && footer.summary_offset_start > 0);

    // Our reader agrees.
    let ours = summarize(&path).unwrap();
    assert_eq!(ours.messages, 10);
    assert_eq!((ours.start, ours.end), (Some(0.0), Some(2.0)));
    let counts: Vec<(&str, u64)> = ours
        .topics
        .iter()
        .map(|t| (t.name.as_str(), t.messages))
        .collect();
    assert_eq!(
        counts,
        vec![
            ("/sensors/cones", 1),
            ("/scene", 3),
            ("/poses", 1),
            ("/tf", 1),
            ("/events", 2),
            ("/settle", 1),
            ("/expectations", 1)
        ]
    );
    assert_eq!(ours.expectations.len(), 1);
    assert!(!ours.passed());
    let decoded = decode_all(&path).unwrap();
    assert_eq!(decoded.len(), 10);
    assert_eq!(decoded[4].text, r#"{"apex":[1.0,2.0],"hit":true}"#);
    let typed = tabletop::log::read_messages(&path).unwrap();
    assert_eq!(typed.len(), 10);
    match &typed[2].body {
        tabletop::log::Body::FrameTransforms(tf) => {
            assert_eq!(tf.transforms[1].child_frame_id, "square")
        }
        other => panic!("message 2 is {other:?}"),
    }
    assert_eq!(typed[8].time(), 1.5);
    for (t, d) in typed.iter().zip(&decoded) {
        assert_eq!(t.body.canonical_text(), d.text);
    }
}

#[test]
fn many_messages_span_several_chunks_and_every_chunk_is_indexed() {
    let dir = scratch("many");
    let path = dir.join("long.mcap");
    let mut log = LogWriter::create(&path).unwrap();
    let n = 4000;
    for k in 0..n {
        let t = k as f64 / 240.0;
        log.scene(t, &[part_entity()]).unwrap();
        log.poses(
            t,
            "world",
            &[("l".into(), Pose::new(k as f64, 0.0, 0.01 * k as f64))],
        )
        .unwrap();
    }
    log.finish().unwrap();
    let bytes = std::fs::read(&path).unwrap();
    let summary = mcap::Summary::read(&bytes).unwrap().unwrap();
    assert!(
        summary.chunk_indexes.len() >= 2,
        "{} chunks",
        summary.chunk_indexes.len()
    );
    let mut total = 0;
    let mut last_end = 0;
    for ci in &summary.chunk_indexes {
        assert!(ci.message_start_time >= last_end);
        last_end = ci.message_end_time;
        for m in summary.stream_chunk(&bytes, ci).unwrap() {
            m.unwrap();
            total += 1;
        }
    }
    assert_eq!(total, 3 * n);
    // Log times are k·(1/240 s) rounded to the nanosecond (exact integer oracle).
    let times: Vec<u64> = mcap::MessageStream::new(&bytes)
        .unwrap()
        .filter_map(|m| {
            let m = m.unwrap();
            (m.channel.topic == "/tf").then_some(m.log_time)
        })
        .collect();
    for (k, &t) in times.iter().enumerate() {
        assert_eq!(t, (2 * k as u64 * 1_000_000_000 + 240) / 480);
    }
}

#[test]
fn the_final_path_appears_only_when_finished() {
    let dir = scratch("rename");
    let path = dir.join("sub").join("run.mcap");
    let mut log = LogWriter::create(&path).unwrap();
    let temp = log.temp_path().to_path_buf();
    assert_eq!(temp.parent(), path.parent());
    log.event(0.0, Level::Info, "start", "").unwrap();
    assert!(temp.exists() && !path.exists());
    assert_eq!(log.finish().unwrap(), path);
    assert!(path.exists() && !temp.exists());

    // Dropped without finish: nothing at either path, and the earlier log stays intact.
    let before = std::fs::read(&path).unwrap();
    let mut log = LogWriter::create(&path).unwrap();
    log.event(0.0, Level::Info, "start", "a second run")
        .unwrap();
    drop(log);
    assert!(!temp.exists());
    assert_eq!(std::fs::read(&path).unwrap(), before);

    let other = dir.join("aborted.mcap");
    let mut log = LogWriter::create(&other).unwrap();
    log.scene(0.0, &[part_entity()]).unwrap();
    let t = log.temp_path().to_path_buf();
    log.abort();
    assert!(!t.exists() && !other.exists());

    // Two writers of the same log at once: separate temporary files, and the final file is
    // one complete log (the last to finish).
    let shared = dir.join("shared.mcap");
    let mut first = LogWriter::create(&shared).unwrap();
    let mut second = LogWriter::create(&shared).unwrap();
    assert_ne!(first.temp_path(), second.temp_path());
    first.event(0.0, Level::Info, "who", "first").unwrap();
    second.event(0.0, Level::Info, "who", "second").unwrap();
    second
        .event(1.0, Level::Info, "who", "second again")
        .unwrap();
    second.finish().unwrap();
    first.finish().unwrap();
    let d = decode_all(&shared).unwrap();
    assert_eq!(d.len(), 1);
    assert!(d[0].text.contains("\"first\""));

    // A failed write leaves the writer usable for finish; the log stays complete.
    let failing = dir.join("failing.mcap");
    let mut log = LogWriter::create(&failing).unwrap();
    assert!(matches!(
        log.event(f64::NAN, Level::Info, "x", ""),
        Err(LogError::BadTime { .. })
    ));
    log.event(1.0, Level::Warning, "x", "after a bad time")
        .unwrap();
    log.finish().unwrap();
    assert_eq!(summarize(&failing).unwrap().messages, 1);
}

#[test]
fn the_same_calls_give_the_same_decoded_stream_and_the_same_bytes() {
    let dir = scratch("determinism");
    let a = write_everything(&dir.join("a.mcap"));
    let b = write_everything(&dir.join("b.mcap"));
    let (da, db) = (decode_all(&a).unwrap(), decode_all(&b).unwrap());
    assert_eq!(da, db);
    assert_eq!(std::fs::read(&a).unwrap(), std::fs::read(&b).unwrap());

    // And a different call sequence gives a different stream (the comparison can fail).
    let c = dir.join("c.mcap");
    let mut log = LogWriter::create(&c).unwrap();
    log.scene(0.0, &[part_entity(), sensor_entity()]).unwrap();
    log.poses(0.0, "world", &[("l".into(), Pose::new(30.0, 40.0, 1e-9))])
        .unwrap();
    log.finish().unwrap();
    let dc = decode_all(&c).unwrap();
    assert_eq!(dc[0], da[0]);
    assert_ne!(dc[1], da[1]);
}

#[test]
fn truncated_or_corrupt_logs_are_errors_not_panics() {
    let dir = scratch("corrupt");
    let good = write_everything(&dir.join("good.mcap"));
    let bytes = std::fs::read(&good).unwrap();
    let bad = dir.join("bad.mcap");
    let check = |data: &[u8], what: &str| {
        std::fs::write(&bad, data).unwrap();
        let s = summarize(&bad);
        let d = decode_all(&bad);
        assert!(
            s.is_err() && d.is_err(),
            "{what}: summarize {:?}, decode {:?}",
            s.is_ok(),
            d.is_ok()
        );
        let msg = s.unwrap_err().to_string();
        assert!(msg.starts_with(&bad.display().to_string()), "{msg}");
    };
    for len in (0..bytes.len()).step_by(7).chain([bytes.len() - 1]) {
        check(&bytes[..len], &format!("truncated to {len}"));
    }
    // A flipped byte inside the compressed chunk: the chunk CRC catches it.
    let summary = mcap::Summary::read(&bytes).unwrap().unwrap();
    let ci = &summary.chunk_indexes[0];
    let mid = (ci.chunk_start_offset + ci.chunk_length / 2) as usize;
    let mut flipped = bytes.clone();
    flipped[mid] ^= 0x55;
    check(&flipped, "a flipped byte in a chunk");
    check(b"not an mcap file at all, just text", "text");
    // Any single flipped byte, anywhere (header, chunks, indexes, summary, footer), is caught
    // by one of the magic, record-structure, chunk, data-section or summary checks.
    // (Every 23rd byte keeps the test fast; 23 is prime to the record layout.)
    for at in (0..bytes.len())
        .step_by(23)
        .chain(bytes.len() - 40..bytes.len())
    {
        let mut b = bytes.clone();
        b[at] ^= 0x20;
        std::fs::write(&bad, &b).unwrap();
        assert!(
            summarize(&bad).is_err(),
            "flipped byte {at} of {} not caught",
            bytes.len()
        );
    }

    let missing = dir.join("missing.mcap");
    let e = summarize(&missing).unwrap_err();
    assert!(matches!(e, LogError::Io { .. }));
    assert!(e.to_string().contains("missing.mcap"));
}

#[test]
fn inspect_reports_topics_span_and_expectations() {
    let dir = scratch("inspect");
    let path = write_everything(&dir.join("run.mcap"));
    let out = std::process::Command::new(env!("CARGO_BIN_EXE_tabletop"))
        .args(["inspect", "--json"])
        .arg(&path)
        .output()
        .unwrap();
    assert_exit(&out, 0);
    let doc: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(doc["start"], json!(0.0));
    assert_eq!(doc["end"], json!(2.0));
    let scene = doc["topics"]
        .as_array()
        .unwrap()
        .iter()
        .find(|t| t["name"] == "/scene")
        .unwrap();
    assert_eq!(scene["schema"], "foxglove.SceneUpdate");
    assert_eq!(scene["messages"], 3);
    assert_eq!(doc["expectations"][0]["passed"], false);
    assert_eq!(doc["expectations"][0]["what"], "l rests against x0 and y0");

    let text = std::process::Command::new(env!("CARGO_BIN_EXE_tabletop"))
        .arg("inspect")
        .arg(&path)
        .output()
        .unwrap();
    let text = String::from_utf8(text.stdout).unwrap();
    assert!(
        text.contains("foxglove.PosesInFrame") && text.contains("FAIL"),
        "{text}"
    );

    let dump = std::process::Command::new(env!("CARGO_BIN_EXE_tabletop"))
        .args(["inspect", "--json", "--messages", "--topic", "/events"])
        .arg(&path)
        .output()
        .unwrap();
    assert_eq!(dump.status.code(), Some(0));
    let doc: serde_json::Value = serde_json::from_slice(&dump.stdout).unwrap();
    let decoded = doc["decoded"].as_array().unwrap();
    assert_eq!(decoded.len(), 2);
    assert_eq!(decoded[0]["log_time_ns"], 250_000_000);
    assert!(decoded[1]["text"]
        .as_str()
        .unwrap()
        .contains("l is not in the corner"));
    let nope = std::process::Command::new(env!("CARGO_BIN_EXE_tabletop"))
        .args(["inspect", "--messages", "--topic", "/nope"])
        .arg(&path)
        .output()
        .unwrap();
    assert_eq!(nope.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&nope.stderr).contains("/nope"));

    let bad = dir.join("truncated.mcap");
    std::fs::write(&bad, &std::fs::read(&path).unwrap()[..100]).unwrap();
    for p in [bad, dir.join("nothing-here.mcap")] {
        let out = std::process::Command::new(env!("CARGO_BIN_EXE_tabletop"))
            .arg("inspect")
            .arg(&p)
            .output()
            .unwrap();
        assert_eq!(out.status.code(), Some(2));
        let err = String::from_utf8_lossy(&out.stderr);
        assert!(err.contains(&p.display().to_string()), "{err}");
    }
}
