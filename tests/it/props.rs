//! "Never panics" properties: the file loaders on mutated shipped files, and every public
//! geometry entry point on arbitrary f64 input (NaN, infinities, subnormals, ±1e300, ±1e-300).
//! Each must return `Ok` or `Err` (or, where it returns no `Result`, a value), never panic.
//!
//! Inputs proptest finds failing are kept in `tests/it/props.proptest-regressions` and replayed
//! first on every run; the bugs they found also have a regression test of their own below.

use super::root;
use proptest::prelude::*;
use proptest::test_runner::{Config, FileFailurePersistence};
use tabletop::caging::coverage_diameter;
use tabletop::feeding::{corner_stable_poses, fence_stable_poses};
use tabletop::geometry::arrangement::Arrangement;
use tabletop::geometry::inscribed_circle::largest_inscribed_circle;
use tabletop::geometry::{
    convex_decomposition, convex_hull, triangulate, ConvexPolygon, Point, Polygon, Pose, Vector,
};
use tabletop::scenario::{build_world, scenario_from_source, world_from_source, Source};
use tabletop::sensing::inscription::{poses_from_cones, Cone, Tolerance};
use tabletop::sensing::sampling::sample_points;

fn config(cases: u32) -> Config {
    Config {
        cases,
        failure_persistence: Some(Box::new(FileFailurePersistence::Direct(
            "tests/it/props.proptest-regressions",
        ))),
        // Shrinking a loader failure through thousands of text mutations takes long; a few
        // hundred steps find a small enough input.
        max_shrink_iters: 512,
        ..Config::default()
    }
}

/// The awkward floats: every special value and both ends of the range, then ordinary ones.
fn nasty_f64() -> impl Strategy<Value = f64> {
    prop_oneof![
        3 => -100.0..100.0f64,
        1 => Just(0.0),
        1 => Just(-0.0),
        1 => Just(f64::NAN),
        1 => Just(f64::INFINITY),
        1 => Just(f64::NEG_INFINITY),
        1 => Just(1e300),
        1 => Just(-1e300),
        1 => Just(1e-300),
        1 => Just(-1e-300),
        1 => Just(f64::MIN_POSITIVE),
        1 => Just(5e-324),
        1 => Just(f64::MAX),
        1 => Just(f64::MIN),
        1 => Just(1e150),
        1 => Just(1e-150),
        2 => any::<f64>(),
    ]
}

fn nasty_point() -> impl Strategy<Value = Point> {
    (nasty_f64(), nasty_f64()).prop_map(|(x, y)| Point::new(x, y))
}

fn nasty_points(max: usize) -> impl Strategy<Value = Vec<Point>> {
    prop::collection::vec(nasty_point(), 0..max)
}

/// A scale or an offset that moves a sane shape to the edge of the representable.
fn extreme_scale() -> impl Strategy<Value = f64> {
    prop_oneof![
        3 => Just(1.0),
        1 => Just(1e-300),
        1 => Just(1e-150),
        1 => Just(1e-9),
        1 => Just(1e9),
        1 => Just(1e150),
        1 => Just(1e300),
        1 => 1e-3..1e3f64,
    ]
}

fn extreme_offset() -> impl Strategy<Value = f64> {
    prop_oneof![
        3 => Just(0.0),
        1 => -1e3..1e3f64,
        1 => Just(1e12),
        1 => Just(-1e150),
        1 => Just(1e300),
    ]
}

/// Star-shaped vertex lists (sorted angles, random radii) scaled and moved to extremes, and
/// sometimes with a vertex replaced by an arbitrary nasty point: mostly valid polygons, some not.
fn star_points() -> impl Strategy<Value = Vec<Point>> {
    (
        prop::collection::vec((0.0..1.0f64, 0.05..1.0f64), 3..12),
        extreme_scale(),
        extreme_offset(),
        extreme_offset(),
        prop::option::weighted(0.15, (any::<prop::sample::Index>(), nasty_point())),
    )
        .prop_map(|(mut vs, s, ox, oy, spoil)| {
            vs.sort_by(|a, b| a.0.total_cmp(&b.0));
            let mut pts: Vec<Point> = vs
                .iter()
                .map(|(a, r)| {
                    let t = a * std::f64::consts::TAU;
                    Point::new(ox + s * r * t.cos(), oy + s * r * t.sin())
                })
                .collect();
            if let Some((i, p)) = spoil {
                let k = i.index(pts.len());
                pts[k] = p;
            }
            pts
        })
}

fn star_polygon() -> impl Strategy<Value = Polygon> {
    star_points().prop_filter_map("not a valid polygon", |p| Polygon::new(p).ok())
}

/// Exercises everything a validated polygon offers.
fn use_polygon(p: &Polygon) {
    let _ = (p.area(), p.perimeter(), p.centroid(), p.aabb());
    let _ = (p.polar_moment_about_centroid(), p.radius_about_centroid());
    let _ = (p.reflex_vertices(), p.is_convex(), p.convex_hull());
    let c = p.centroid();
    let _ = (p.containment(&c), p.boundary_distance(&c));
    let _ = p.transformed(&Pose::new(1.0, -2.0, 0.7)).intersects(p);
}

#[test]
fn polygon_constructors_never_panic() {
    proptest!(config(12_000), |(pts in prop_oneof![nasty_points(10), star_points()])| {
        if let Ok(p) = Polygon::new(pts.clone()) {
            use_polygon(&p);
        }
        if let Ok(c) = ConvexPolygon::new(pts.clone()) {
            let d = Vector::new(0.3, -0.8);
            let _ = (c.support(&d), c.support_vertex(&d), c.supporting_line(&d));
            let _ = (c.width_in(&d), c.min_width());
            let _ = c.tangents_from(&Point::new(1e3, -2e3));
            for q in &pts {
                let _ = c.tangents_from(q);
            }
        }
        let _ = ConvexPolygon::hull_of(&pts);
    });
}

#[test]
fn convex_hull_never_panics_and_keeps_its_input_points() {
    proptest!(config(10_000), |(pts in nasty_points(24))| {
        let h = convex_hull(&pts);
        // A hull never has more vertices than its input, and each is an input point (compared
        // bit for bit, so that a NaN vertex is found too).
        let same = |p: &Point, v: &Point| {
            p.x.to_bits() == v.x.to_bits() && p.y.to_bits() == v.y.to_bits()
        };
        prop_assert!(h.len() <= pts.len());
        for v in &h {
            prop_assert!(pts.iter().any(|p| same(p, v)));
        }
    });
}

/// Found by the property above: with a NaN among the points every orientation test is NaN, no
/// point was ever popped, and the "hull" listed points twice (6 vertices from 4 points); huge
/// coordinates overflowed the same test into NaN. The hull now ignores non-finite points and
/// points beyond ±1e150.
#[test]
fn convex_hull_ignores_non_finite_points() {
    let pts = [
        Point::new(-1e300, 0.0),
        Point::new(0.0, 0.0),
        Point::new(f64::NAN, 0.0),
        Point::new(0.0, f64::NAN),
    ];
    assert_eq!(convex_hull(&pts), vec![pts[1]]);
    let square = [(0.0, 0.0), (1.0, 0.0), (1.0, 1.0), (0.0, 1.0)].map(|(x, y)| Point::new(x, y));
    let mut with_inf = square.to_vec();
    with_inf.push(Point::new(f64::INFINITY, 0.5));
    assert_eq!(convex_hull(&with_inf), convex_hull(&square));
    assert_eq!(convex_hull(&with_inf).len(), 4);
    // Coordinates whose products overflow made the orientation NaN the same way.
    let far = [
        Point::new(1e-300, 0.0),
        Point::new(0.0, -1e-300),
        Point::new(-1e300, 1e300),
    ];
    assert!(convex_hull(&far).len() <= 2);
}

#[test]
fn triangulation_and_decomposition_never_panic() {
    proptest!(config(6_000), |(p in star_polygon())| {
        let t = triangulate(&p);
        prop_assert!(t.iter().all(|tri| tri.iter().all(|&i| i < p.len())));
        let pieces = convex_decomposition(&p);
        prop_assert!(!pieces.is_empty());
    });
}

/// Few cases: a NaN or zero precision runs the search to its full cell budget every time.
#[test]
fn inscribed_circle_never_panics() {
    proptest!(config(120), |(outer in prop_oneof![nasty_points(8), star_points()],
                               hole in nasty_points(5),
                               precision in nasty_f64())| {
        let holes = if hole.is_empty() { vec![] } else { vec![hole] };
        let _ = largest_inscribed_circle(&outer, &holes, precision);
    });
}

#[test]
fn arrangement_never_panics() {
    proptest!(config(1_500), |(polys in prop::collection::vec(star_polygon(), 1..4),
                               shifts in prop::collection::vec((nasty_f64(), nasty_f64(), nasty_f64()), 4))| {
        let placed: Vec<Polygon> = polys
            .iter()
            .zip(&shifts)
            .map(|(p, &(x, y, t))| {
                let pose = Pose::new(x, y, t);
                if pose.is_finite() { p.transformed(&pose) } else { p.clone() }
            })
            .collect();
        // A transformed polygon can leave the valid range; the arrangement then says so.
        let valid: Vec<Polygon> = placed
            .into_iter()
            .filter(|p| Polygon::new(p.vertices().to_vec()).is_ok())
            .collect();
        if let Ok(a) = Arrangement::new(&valid) {
            let _ = (a.faces().len(), a.regions().count(), a.euler_holds());
        }
    });
}

#[test]
fn coverage_diameter_never_panics() {
    proptest!(config(2_000), |(p in star_polygon())| {
        let _ = coverage_diameter(&p);
    });
}

#[test]
fn stable_poses_never_panic() {
    proptest!(config(4_000), |(p in star_polygon(), beta in nasty_f64())| {
        let _ = corner_stable_poses(&p, beta);
        let _ = fence_stable_poses(&p, beta);
    });
}

#[test]
fn poses_from_cones_never_panics() {
    proptest!(config(2_000), |(p in star_polygon(),
                               pose in (nasty_f64(), nasty_f64(), nasty_f64()),
                               sites in prop::collection::vec(nasty_point(), 2..4),
                               raw in prop::collection::vec((nasty_point(), nasty_point(), nasty_point()), 0..3),
                               sigma in nasty_f64())| {
        let part = p.convex_hull();
        let pose = Pose::new(pose.0, pose.1, pose.2);
        let mut cones = Vec::new();
        if pose.is_finite() {
            let placed = part.transformed(&pose);
            for s in &sites {
                if let Some(t) = placed.tangents_from(s) {
                    cones.push(Cone::from_tangents(&t));
                }
            }
        }
        for (i, (a, l, r)) in raw.iter().enumerate() {
            if let Ok(c) = Cone::new(*a, l.coords, r.coords, i) {
                cones.push(c);
            }
        }
        let _ = poses_from_cones(&part, &cones, &Tolerance::exact());
        let _ = poses_from_cones(&part, &cones, &Tolerance::angular(sigma));
    });
}

#[test]
fn sampling_plan_never_panics() {
    proptest!(config(400), |(p in star_polygon(),
                             poses in prop::collection::vec((nasty_f64(), nasty_f64(), nasty_f64()), 1..4),
                             clearance in nasty_f64())| {
        let placed: Vec<Polygon> = poses
            .iter()
            .map(|&(x, y, t)| Pose::new(x, y, t))
            .filter(|q| q.is_finite())
            .map(|q| p.transformed(&q))
            .filter(|q| Polygon::new(q.vertices().to_vec()).is_ok())
            .collect();
        let _ = sample_points(&placed, clearance);
    });
}

// ---------------------------------------------------------------------------------------------
// The loaders.

/// Numbers that break ranges, types and parsers.
const EXTREME: &[&str] = &[
    "1e300",
    "-1e300",
    "1e-300",
    "-1e-300",
    "nan",
    "-nan",
    "inf",
    "-inf",
    "0",
    "-0.0",
    "1e400",
    "99999999999999999999",
    "-1",
    "5e-324",
    "\"1\"",
    "[]",
    "1e12",
    "1e13",
    "true",
];

#[derive(Clone, Debug)]
enum Mutation {
    /// Replace the byte at a position.
    Byte(prop::sample::Index, u8),
    /// Delete a byte.
    Delete(prop::sample::Index),
    /// Cut the file at a position.
    Truncate(prop::sample::Index),
    /// Replace the k-th number with an extreme value.
    Number(prop::sample::Index, prop::sample::Index),
    /// Repeat a line (duplicate keys and tables).
    DuplicateLine(prop::sample::Index),
    /// Drop a line (missing keys, orphaned values).
    DeleteLine(prop::sample::Index),
}

fn mutation() -> impl Strategy<Value = Mutation> {
    let ix = any::<prop::sample::Index>;
    prop_oneof![
        2 => (ix(), any::<u8>()).prop_map(|(i, b)| Mutation::Byte(i, b)),
        1 => ix().prop_map(Mutation::Delete),
        1 => ix().prop_map(Mutation::Truncate),
        4 => (ix(), ix()).prop_map(|(i, k)| Mutation::Number(i, k)),
        1 => ix().prop_map(Mutation::DuplicateLine),
        1 => ix().prop_map(Mutation::DeleteLine),
    ]
}

/// Byte ranges of the numbers in a text (runs of digits, signs, dots and exponents).
fn numbers(text: &[u8]) -> Vec<(usize, usize)> {
    let mut out = Vec::new();
    let mut i = 0;
    while i < text.len() {
        if text[i].is_ascii_digit() {
            let mut s = i;
            if s > 0 && (text[s - 1] == b'-' || text[s - 1] == b'+') {
                s -= 1;
            }
            let mut e = i;
            while e < text.len() && (text[e].is_ascii_digit() || b".eE_".contains(&text[e])) {
                e += 1;
            }
            out.push((s, e));
            i = e;
        } else {
            i += 1;
        }
    }
    out
}

fn apply(text: &mut Vec<u8>, m: &Mutation) {
    let lines = |t: &[u8]| -> Vec<(usize, usize)> {
        let mut v = Vec::new();
        let mut s = 0;
        for (i, &b) in t.iter().enumerate() {
            if b == b'\n' {
                v.push((s, i + 1));
                s = i + 1;
            }
        }
        if s < t.len() {
            v.push((s, t.len()));
        }
        v
    };
    if text.is_empty() {
        return;
    }
    match m {
        Mutation::Byte(i, b) => {
            let k = i.index(text.len());
            text[k] = *b;
        }
        Mutation::Delete(i) => {
            text.remove(i.index(text.len()));
        }
        Mutation::Truncate(i) => text.truncate(i.index(text.len())),
        Mutation::Number(i, k) => {
            let nums = numbers(text);
            if !nums.is_empty() {
                let (s, e) = nums[i.index(nums.len())];
                let v = EXTREME[k.index(EXTREME.len())];
                text.splice(s..e, v.bytes());
            }
        }
        Mutation::DuplicateLine(i) => {
            let ls = lines(text);
            let (s, e) = ls[i.index(ls.len())];
            let line: Vec<u8> = text[s..e].to_vec();
            text.splice(e..e, line);
        }
        Mutation::DeleteLine(i) => {
            let ls = lines(text);
            let (s, e) = ls[i.index(ls.len())];
            text.drain(s..e);
        }
    }
}

fn shipped(folder: &str) -> Vec<(std::path::PathBuf, Vec<u8>)> {
    super::tomls(&root().join(folder))
        .into_iter()
        .map(|p| {
            let b = std::fs::read(&p).unwrap();
            (p, b)
        })
        .collect()
}

/// Mutated text of one of the files, named as that file (so relative imports still resolve).
fn mutated(files: Vec<(std::path::PathBuf, Vec<u8>)>) -> impl Strategy<Value = Source> {
    (
        any::<prop::sample::Index>(),
        prop::collection::vec(mutation(), 1..6),
    )
        .prop_map(move |(f, ms)| {
            let (path, bytes) = &files[f.index(files.len())];
            let mut text = bytes.clone();
            for m in &ms {
                apply(&mut text, m);
            }
            Source::from_text(path.clone(), String::from_utf8_lossy(&text).into_owned())
        })
}

#[test]
fn world_loader_never_panics_on_mutated_worlds() {
    let files = shipped("worlds");
    proptest!(config(36_000), |(src in mutated(files.clone()))| {
        if let Err(e) = world_from_source(&src) {
            // An error names its file.
            prop_assert_eq!(&e.path, &src.path);
            prop_assert!(!e.message.is_empty());
        }
    });
}

#[test]
fn scenario_loader_never_panics_on_mutated_scenarios() {
    let mut files = shipped("scenarios");
    files.extend(shipped("tests/fixtures"));
    proptest!(config(24_000), |(src in mutated(files.clone()))| {
        match scenario_from_source(&src) {
            // Placement checks run before any log exists, as `check` and `run` do.
            Ok(sc) => { let _ = build_world(&sc); }
            Err(e) => {
                prop_assert_eq!(&e.path, &src.path);
                prop_assert!(!e.message.is_empty());
            }
        }
    });
}

#[test]
fn loaders_never_panic_on_arbitrary_text() {
    let world = root().join("worlds/x.toml");
    let scenario = root().join("scenarios/x.toml");
    proptest!(config(6_000), |(text in prop_oneof![
        ".{0,200}",
        "(\\[\\[?(world|part|fence|scenario|place|step|expect)\\]\\]?\n|[a-z_]{1,10} = (-?[0-9.e]{1,8}|\"[a-z0-9 ]{0,8}\"|\\[[0-9, .\\[\\]-]{0,20}\\])\n){0,12}",
    ])| {
        let _ = world_from_source(&Source::from_text(world.clone(), text.clone()));
        let _ = scenario_from_source(&Source::from_text(scenario.clone(), text));
    });
}
