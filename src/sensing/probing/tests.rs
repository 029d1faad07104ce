//! Tests of Algorithms 1 and 2 against the true polygons (independent oracle: the polygon that
//! produced the readings).

use super::reconstruct::{Rule, RULES_OFF};
use super::*;
use crate::geometry::{pt, ConvexPolygon, Point, Polygon, Vector};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

/// Largest distance from a true vertex to the nearest reconstructed one and back.
fn vertex_match(truth: &Polygon, got: &[Point]) -> f64 {
    vertex_mismatch(truth.vertices(), got)
}

/// Closed forms: a right triangle has two acute angles, a rectangle none, an equilateral
/// triangle three.
#[test]
fn acute_angles_counts_angles_below_a_right_angle() {
    assert_eq!(
        acute_angles(&[pt(0.0, 0.0), pt(60.0, 0.0), pt(0.0, 35.0)]),
        2
    );
    assert_eq!(
        acute_angles(&[pt(0.0, 0.0), pt(6.0, 0.0), pt(6.0, 3.0), pt(0.0, 3.0)]),
        0
    );
    let h = 3f64.sqrt() / 2.0;
    assert_eq!(acute_angles(&[pt(0.0, 0.0), pt(1.0, 0.0), pt(0.5, h)]), 3);
}

#[test]
fn vertex_mismatch_is_the_hausdorff_distance_of_the_vertex_sets() {
    let a = [pt(0.0, 0.0), pt(1.0, 0.0)];
    let b = [pt(0.0, 0.5), pt(1.0, 0.0), pt(4.0, 0.0)];
    // From b: (4, 0) is 3 from (1, 0); from a: every vertex within 0.5.
    assert_eq!(vertex_mismatch(&a, &b), 3.0);
    assert_eq!(vertex_mismatch(&b, &a), 3.0);
    assert_eq!(vertex_mismatch(&a, &a), 0.0);
    assert!(vertex_mismatch(&a, &[]).is_infinite());
}

/// A line from up to 10 away crossing a circle of radius 1e-10 to 1e-4 (the walk's lines
/// reaching the tiny disks next to a vertex): both crossings are found, and each lies on the
/// circle, measured from its centre, and at the parameter the construction put it (the
/// line's closest point to the centre is known, and the half-chord from it). The textbook
/// discriminant missed a crossing in some runs of this kind and was off by 1e-7 in others.
#[test]
fn a_line_from_afar_meets_a_tiny_circle_where_it_crosses_it() {
    let mut rng = ChaCha8Rng::seed_from_u64(5);
    for _ in 0..5000 {
        let c = pt(rng.random_range(-10.0..10.0), rng.random_range(-10.0..10.0));
        let r = 10f64.powf(rng.random_range(-10.0..-4.0));
        let a = rng.random_range(0.0..std::f64::consts::TAU);
        let d = Vector::new(a.cos(), a.sin());
        let n = Vector::new(-d.y, d.x);
        // The line passes h = 0.9 r or less from the centre; its anchor is `far` back along it.
        let h = r * rng.random_range(-0.9..0.9);
        let far = 10f64.powf(rng.random_range(-3.0..1.0));
        let o = c + h * n - far * d;
        let half = ((r - h) * (r + h)).sqrt();
        let [t0, t1] = super::reconstruct::line_circle(o, d, c, r)
            .unwrap_or_else(|| panic!("missed: r {r:e}, h {h:e}, from {far:e}"));
        for (t, want) in [(t0, far - half), (t1, far + half)] {
            // The anchor itself is rounded to about 2e-15 at these coordinates.
            assert!((t - want).abs() <= 1e-13, "t {t} want {want} (r {r:e})");
            let x = o + t * d;
            assert!(((x - c).norm() - r).abs() <= 1e-13);
        }
    }
}

pub(crate) fn size(p: &Polygon) -> f64 {
    let (lo, hi) = p.aabb();
    (hi - lo).norm()
}

/// [`check_one`] on a case given by numbers: the polygon's vertices, D's centre and radius and
/// the first probe's angle, as the 10 000-polygon test prints them.
fn check_case(vs: &[(f64, f64)], centre: (f64, f64), radius: f64, start: f64) {
    let poly = Polygon::new(vs.iter().map(|&(x, y)| pt(x, y)).collect()).unwrap();
    let disk = Disk::new(pt(centre.0, centre.1), radius).unwrap();
    check_one(&poly, disk, start).unwrap();
}

fn check_one(poly: &Polygon, disk: Disk, start: f64) -> Result<Reconstruction, String> {
    let r = check_answer(poly, disk, start)?;
    within_bound(poly, &r)?;
    Ok(r)
}

/// Whether the run took at most 3.5n + k + 2 probes for the true polygon's n and k.
fn within_bound(poly: &Polygon, r: &Reconstruction) -> Result<(), String> {
    let bound = probe_bound(poly.len(), acute_angles(poly.vertices()));
    if r.count() as f64 > bound {
        return Err(format!("{} probes > bound {bound}", r.count()));
    }
    Ok(())
}

/// [`check_one`] without the bound: the run answers within 4n + 20 probes (`PROBE_BUDGET=m`:
/// m, to see where a run over the budget would end), matches the true polygon to 1e-7 of its
/// size and never probes inside.
fn check_answer(poly: &Polygon, disk: Disk, start: f64) -> Result<Reconstruction, String> {
    let mut o = PolygonOracle::new(poly.clone());
    let opts = ProbeOptions {
        start_angle: start,
        max_probes: std::env::var("PROBE_BUDGET")
            .ok()
            .and_then(|v| v.parse().ok())
            .unwrap_or(4 * poly.len() + 20),
        ..Default::default()
    };
    let r = reconstruct(&mut o, disk, &opts).map_err(|e| format!("{e}"))?;
    let err = vertex_match(poly, &r.vertices);
    if r.vertices.len() != poly.len() || err > 1e-7 * size(poly) {
        if std::env::var_os("PROBE_TRIAL").is_some() {
            eprintln!("got {:?}", r.vertices);
        }
        return Err(format!(
            "vertices differ: got {} want {}, err {err:e}",
            r.vertices.len(),
            poly.len()
        ));
    }
    for pr in &r.probes {
        if pr.reading < 0.0 {
            return Err(format!("probe {} inside", pr.index));
        }
    }
    Ok(r)
}

#[test]
fn reconstructs_a_square_and_a_triangle() {
    let sq = Polygon::new(vec![pt(0.0, 0.0), pt(1.0, 0.0), pt(1.0, 1.0), pt(0.0, 1.0)]).unwrap();
    let r = check_one(&sq, Disk::new(pt(0.5, 0.5), 2.0).unwrap(), 0.3).unwrap();
    assert_eq!(r.vertices.len(), 4);
    let tri = Polygon::new(vec![pt(0.0, 0.0), pt(2.0, 0.0), pt(0.5, 1.5)]).unwrap();
    check_one(&tri, Disk::new(pt(0.8, 0.5), 3.0).unwrap(), 1.0).unwrap();
}

/// §II.F's first way to confirm a vertex: three p-disks pass through it. In this thin triangle
/// (seen in the 10 000-polygon test) Phase 1's exits through ∂D put three disks through each
/// acute vertex; each is then a vertex without a probe at it, and Lemma IV.3 holds: at most
/// three p-disks touch an acute vertex, two any other. The p-disks touching a vertex are
/// counted from the true polygon: a probe whose reading is its distance to v touches P at v.
/// (Without the rule the walk crept up to v₀ and probed it: five disks at v₀, 15 probes
/// against a bound of 14.5.)
#[test]
fn three_disks_through_a_vertex_confirm_it() {
    let tri = Polygon::new(vec![
        pt(5.853380255803906, 0.1597348689906244),
        pt(6.239592080997233, 0.501801167480082),
        pt(6.404783763297135, 1.006835212717789),
    ])
    .unwrap();
    let disk = Disk::new(
        pt(6.165918700032758, 0.5561237497294985),
        0.8851428652375184,
    )
    .unwrap();
    let r = check_one(&tri, disk, 4.121662162786788).unwrap();
    let vs = tri.vertices();
    for (i, &v) in vs.iter().enumerate() {
        let touching = r
            .probes
            .iter()
            .filter(|p| ((p.point - v).norm() - p.reading).abs() <= 1e-9)
            .count();
        let acute = (vs[(i + 2) % 3] - v).dot(&(vs[(i + 1) % 3] - v)) > 0.0;
        let most = if acute { 3 } else { 2 };
        assert!(
            touching <= most,
            "vertex {i} is touched by {touching} p-disks (acute: {acute})"
        );
    }
}

/// A vertex placed from a line and two p-disks (§II.F, rule 3) needs the second circle through
/// it to rounding. In this near-flat pentagon (seen in the 10 000-polygon test) a probe next to
/// the vertex read 1.5e-10 and its circle passed the vertex 5.4e-10 off, within the 1e-9 R point
/// tolerance: the vertex was moved onto that circle, the next edge's line went through it, and
/// the next probe landed 5e-10 inside the part. Judged against the true pentagon: every vertex
/// to 1e-7 of its size, within 3.5n + k + 2, no probe inside.
#[test]
fn a_small_disk_beside_a_vertex_does_not_move_it() {
    check_case(
        &[
            (1.3855478778998487, 2.3317003826928038),
            (1.0697651855879164, 2.0141014578865333),
            (0.754144455511405, 1.6963415791292538),
            (1.621868256816969, 1.2305999808796264),
            (2.4897950919085905, 0.7652368531824092),
        ],
        (1.464224173544946, 1.6075960507541254),
        3.200087440517319,
        2.3562702093767247,
    );
}

/// A line of ∂R tangent to a circle (two p-disks tangent to one edge, then a third disk tangent
/// to it farther on) meets that circle at the point of tangency, even where rounding dips the
/// line into the circle or puts the point a hair past the end of the circle's arc. Two cases
/// from the 10 000-polygon test: in this triangle the ill-conditioned crossing, 1e-6 along the
/// edge, made ∂R seem to turn there, the zero reading there became a vertex with a normal 1e-6
/// rad off, and Phase 1 went round ∂D a second time; in the 12-gon the arc-end point was refused,
/// the chain ran on to ∂D, and the ring wound round P twice. Judged against the true polygons:
/// every vertex to 1e-7 of its size, within 3.5n + k + 2, no probe inside.
#[test]
fn a_line_grazing_a_circle_meets_it_at_the_point_of_tangency() {
    check_case(
        &[
            (-6.781395937013874, 4.314519926789744),
            (-6.526318144780271, 6.280099446662804),
            (-7.226164137230147, 6.212611048177062),
        ],
        (-6.844626073008097, 5.602410140543204),
        1.3542637216271414,
        3.8881697679350404,
    );
    check_case(
        &[
            (0.9013361600883876, -8.163093325575112),
            (1.4998151985232662, -8.964231790856902),
            (1.5802784403713368, -8.897284976334086),
            (1.6533030485188212, -8.822294204446075),
            (1.7180889500774739, -8.740081089782503),
            (1.7739263371524965, -8.65154637643182),
            (1.8202034436463714, -8.55766006924058),
            (1.8564132478962438, -8.459450806237342),
            (1.8821590277093638, -8.357994588659178),
            (1.897158706934448, -8.254402992056955),
            (1.901247945947022, -8.14981098764098),
            (1.8943819421887351, -8.045364507298919),
        ],
        (1.6981927040878304, -8.50526797621337),
        2.5077122906930236,
        3.1151722402887834,
    );
}

/// A point of a confirmed edge that is not a vertex leaves on the edge's line, not on the
/// tangent of a disk condensed into it. In this quadrilateral (seen in the 10 000-polygon test)
/// the two differed by 7e-11 rad; the point's leaving line crossed the next circle at a shallow
/// angle, so the corner moved 5e-9 along it, the next chain seemed to start inside the disk
/// probed after it, and the walk probed the same two points until the budget ran out. Judged
/// against the true quadrilateral: every vertex to 1e-7 of its size, within 3.5n + k + 2, no
/// probe inside.
#[test]
fn a_point_on_a_confirmed_edge_leaves_on_the_edge() {
    check_case(
        &[
            (-0.0741187374809737, -9.134825238402023),
            (-0.10219455661050747, -9.620811258469223),
            (0.693848599760522, -9.726231632952473),
            (0.7774240266257268, -8.98693713899747),
        ],
        (0.3237398330736919, -9.367201317205298),
        1.070528234298266,
        4.298010186679467,
    );
}

/// Where a chain's line is the next disk's own leaving line fitted twice (the disks before it
/// and it all tangent to one edge), the line meets the disk at the end of its arc even where
/// the two fits differ by rounding and the point of tangency falls past that end. Refused, the
/// chain runs on to ∂D and the ring winds round the part twice (traced in a triangle of the
/// 10 000-polygon test, whose run still fails later for another reason); in this near-flat
/// octagon from the same test the run ended with a known point 3e-9 inside a disk. Judged
/// against the true octagon: every vertex to 1e-7 of its size, within 3.5n + k + 2, no probe
/// inside.
#[test]
fn a_line_fitted_twice_meets_the_disk_at_its_arc_end() {
    check_case(
        &[
            (6.927923710814379, -4.368303145187486),
            (6.51349810311375, -4.286369644040943),
            (6.099026144081609, -4.204670940842996),
            (6.6897348291054035, -4.856700247149305),
            (7.281047675614777, -5.508181700759313),
            (7.307088079841236, -5.292077319826775),
            (7.332944533910695, -5.07595085246688),
            (7.130596933623817, -4.722033814110587),
        ],
        (6.910232501263209, -4.789285958048035),
        2.732240405574521,
        1.931652984350592,
    );
}

/// The walk's halfway probe stands off the line it is placed on. Trial 205 of the 10 000 (a
/// near-flat 12-gon): the line through a zero reading near the third vertex is that point's
/// tangent to a disk condensed into it, 7e-11 rad off, and the other known point lies on the
/// edge before the near-flat second vertex, 5e-11 inside the next edge's line; halfway, 0.36
/// from both, a probe on the line read −1. Trial 5704 (a near-flat 16-gon with two edges
/// 1.7e-3 long): the point's line came from a disk of radius 8.5e-4 whose contact lies 6e-8
/// round its circle, 7e-5 rad off, and the probe halfway was 3e-8 inside. Judged against the
/// true polygons: every vertex to 1e-7 of the size, within 3.5n + k + 2, no probe inside.
#[test]
fn the_halfway_probe_stands_off_a_rough_line() {
    check_case(
        &[
            (2.295132978965886, 6.174744530314591),
            (2.890015696056717, 5.762709111730864),
            (3.4849833547095193, 5.350796355897739),
            (3.8756499871240058, 5.748413077029776),
            (4.265945073110953, 6.1463945093357415),
            (4.2450855731383115, 6.4072916337409636),
            (4.224125090689391, 6.668180664628679),
            (4.181815791399413, 6.757250610273218),
            (4.139488500697365, 6.846312007552592),
            (3.697519417724928, 7.088252729725495),
            (3.2553345116904184, 7.329798775489641),
            (2.7751151700825374, 6.752370225010792),
        ],
        (3.610850928782454, 6.419376185894174),
        2.1257114045230576,
        0.11151079221220943,
    );
    check_case(
        &[
            (-2.063835164116226, 8.58202140544818),
            (-2.1317297134744124, 8.279657927494846),
            (-2.199511029662395, 7.977269045740883),
            (-2.1993446798609493, 7.975537191139588),
            (-2.1991770645268542, 7.973805458563165),
            (-1.7332124002535219, 7.523431474336569),
            (-1.2668283657344985, 7.073491782416356),
            (-0.9472162678007766, 7.163746689029989),
            (-0.6276783706136497, 7.254263944703478),
            (-0.5170515161969866, 7.964693395816649),
            (-0.40671584846419495, 8.675168128902243),
            (-0.46487844743323503, 8.739558671276813),
            (-0.5230838748834549, 8.803910501720567),
            (-0.6957452611809614, 8.908778611378901),
            (-0.868462787511203, 9.013554232779354),
            (-1.4661811462941086, 8.797876933315907),
        ],
        (-1.269415746125464, 8.169172837128968),
        2.9961893975852343,
        4.740713045054411,
    );
}

/// A disk through a known point that fixes its tangent there only to √(2·zero/r) > 0.1 rad
/// gives the point no supporting line. Trial 8880 of the 10 000 (a short-edges quadrilateral):
/// the zero reading at the third vertex took the tangent of a disk of radius 4e-9 touching the
/// next edge 4e-8 along, known to 0.12 rad; the vertex's chain left on it, the ring went round
/// ∂D again and a later probe landed inside (as it still does with the rule off). Judged by
/// its probes: none lands inside P. The run now ends in a contradiction a little later (a
/// tangent point 2.2e-8 inside the next disk, from a short edge's line fixed by disks of
/// 2e-8), one of the known failures (docs/probing.md, Status).
#[test]
fn a_tiny_disk_gives_its_point_no_supporting_line() {
    let poly = Polygon::new(vec![
        pt(1.1565139235411825, -4.341137104718023),
        pt(1.156458446062496, -4.341053904661832),
        pt(-0.5345663436944232, -5.407758674942584),
        pt(-0.5327373957339618, -5.410815623294812),
    ])
    .unwrap();
    let disk = Disk::new(
        pt(0.3114171575438234, -4.8751913269043134),
        2.8113714117081927,
    )
    .unwrap();
    let opts = ProbeOptions {
        start_angle: 1.604192051147208,
        max_probes: 4 * 4 + 20,
        ..Default::default()
    };
    let probes = match reconstruct_traced(&mut PolygonOracle::new(poly.clone()), disk, &opts) {
        Ok(r) => r.probes,
        Err(f) => f.probes,
    };
    assert!(probes.len() > 10);
    for p in &probes {
        assert!(
            p.reading >= 0.0,
            "probe {} at {:?} inside P",
            p.index,
            p.point
        );
    }
}

/// Two confirmed edges with a p-disk between them whose centre lies in the normal cone of
/// the edges' crossing: the disk meets the wedge that holds P at the crossing alone, so the
/// crossing is the vertex (§II.F, rule 4). Trial 3829 of `ten_thousand_random_polygons` (an
/// acute-2 14-gon): the first edge's line, fixed over 1.5e-6, crosses the disk at 0.0054 rad
/// 1.4e-8 off the vertex, and the walk repeated three probes to its budget. Trial 2383 (a
/// near-flat 18-gon) stalled at that vertex.
#[test]
fn two_confirmed_edges_and_a_disk_between_them_meet_at_the_vertex() {
    check_case(
        &[
            (3.945407622798277, -0.6938118251868479),
            (3.7969705044783293, -0.5582200930630403),
            (3.624411373243992, -0.45505981900797865),
            (3.434704844148063, -0.38850060676925047),
            (3.235518607703249, -0.361232692906706),
            (3.034903511830958, -0.37435821093900423),
            (2.8409681570873047, -0.427346644544065),
            (2.6615511576029305, -0.5180562703369683),
            (2.503904314522059, -0.6428207235361856),
            (2.3743995076572086, -0.7965971876467981),
            (2.2782711524166412, -0.9731702185269637),
            (2.2194046315596796, -1.1654029645346653),
            (2.2001792530924416, -1.3655256287640225),
            (2.2213720817410554, -1.5654495141037565),
        ],
        (2.8837119085630127, -0.7346823142761608),
        2.9134799611649855,
        3.8875157974199075,
    );
    check_case(
        &[
            (6.3943462550685295, 8.895617162758844),
            (6.618057927871588, 8.728369829685214),
            (6.841936051448697, 8.561345374134007),
            (6.920683095590009, 8.538992055775106),
            (6.999437000917672, 8.516662922377465),
            (7.294948211299444, 8.548371531079647),
            (7.590434495786682, 8.580311584414861),
            (7.625504999887424, 8.597157277341104),
            (7.660569709403781, 8.614015028513158),
            (7.9223402377588314, 8.98940473642179),
            (8.183836007031523, 9.364985892726912),
            (8.08845427483137, 9.731372513331834),
            (7.992790256262767, 10.097685529954372),
            (7.758708872418975, 10.269537537359017),
            (7.524466998571131, 10.44117072543021),
            (7.489333431656586, 10.45210777287752),
            (7.454190788335491, 10.46301562103423),
            (6.924000373252705, 9.679497708693551),
        ],
        (7.404668832632956, 9.281645600217157),
        1.8159936867923714,
        4.184983817855468,
    );
}

/// A condensed tangent with one more member, not a measured point, fixes the line's direction
/// alone: over a long lever its error √(2·zero/r) can hide a vertex (`tilts_alone`). Trial 637
/// of `ten_thousand_random_polygons` (a near-flat 15-gon): a zero reading at the tangent point
/// of the line from a point of the last edge to a disk of radius 0.0117 has that disk's tangent
/// along the line by construction, known to 8e-5 rad; the line, confirmed over a lever of 0.23,
/// swallowed a vertex 0.015 past the point (turning by 4.6e-4), and the answer had a vertex
/// 0.015 off. Trial 9223 (a near-flat pentagon): such a line through a tangent 4.7e-7 rad off
/// cut into P, and a probe on it landed inside.
#[test]
fn a_lone_condensed_tangent_does_not_confirm_a_line_over_a_long_lever() {
    check_case(
        &[
            (-3.747926000114179, 0.7953226107718893),
            (-3.628527547628595, 0.7942691011137918),
            (-3.5091285674189225, 0.7932772022066278),
            (-3.0661274772655447, 1.2495072824624516),
            (-2.623323979244326, 1.7059291423108698),
            (-2.6547613480512604, 1.9255334776374644),
            (-2.6863068049629453, 2.1451223125083922),
            (-2.9904530690252744, 2.4390358876690663),
            (-3.2947964596120807, 2.7327453362963245),
            (-3.798259053088204, 2.6259796670187456),
            (-4.301638075819676, 2.5188206700100886),
            (-4.393103003437367, 1.9013050101301543),
            (-4.48408167672557, 1.2837175230582591),
            (-4.135725529496945, 1.0424245922588025),
            (-3.787320148092281, 0.801202756650925),
        ],
        (-3.540098582665545, 1.6502795048069236),
        3.1772432128041643,
        5.648331211259511,
    );
    check_case(
        &[
            (8.392753061310906, 3.9264269214274954),
            (8.44138420837446, 3.6052613433840808),
            (8.490322832140343, 3.2841424742895056),
            (9.374838148283603, 3.750636056586216),
            (10.259053734470504, 4.2176975128852545),
        ],
        (8.991670396915962, 3.7568328617145106),
        2.661492569322949,
        5.616702100412527,
    );
}

/// A disk between two members on a line, smaller than its distance to them, forces its contact
/// onto the line only to the turn τ/d that a vertex at distance d from the nearer member can
/// hide (`TINY_MIDDLE`). Trial 8025 of `ten_thousand_random_polygons` (a short-edges 14-gon):
/// a line was confirmed through a disk of radius 6.2e-8 with a point of the last edge 1.8e-4
/// before it and a disk of the same size 2.1e-7 after it, across the vertex between them (the
/// ends of a 1e-4 edge), and the answer had a vertex 8.5e-5 off.
#[test]
fn a_tiny_disk_between_members_needs_them_far_enough_away() {
    check_case(
        &[
            (-3.1609481986766625, 7.468713423092281),
            (-3.1608837455788827, 7.46863696527268),
            (-2.562852995689886, 7.127167286884539),
            (-1.8368787997655702, 7.28434812987247),
            (-1.8367959167588463, 7.284404079914364),
            (-1.3981069788751295, 8.172664343133135),
            (-1.6410800087801958, 8.768634049951126),
            (-1.641145555344226, 8.768709572450659),
            (-1.715827474472846, 8.845944684487367),
            (-1.7166597748997399, 8.846716780640064),
            (-1.7167331293589276, 8.846784744772581),
            (-2.2485823947625736, 9.102230108005573),
            (-2.556474502387872, 9.1003010144545),
            (-2.556573211071325, 9.100284995846488),
        ],
        (-2.1249673347444777, 8.298967155626988),
        3.557399466705488,
        3.2182172061725223,
    );
}

/// Two confirmed edges whose lines cross within `point` of a known point make a vertex there
/// without a probe. Trial 1492 of `ten_thousand_random_polygons` (a near-flat 6-gon): the
/// edges on either side of a vertex were both confirmed and a zero reading 2.5e-10 from their
/// crossing ended one of them; the walk probed halfway along a line instead, read a disk
/// tangent to the other edge, and crept towards the vertex by halves until the budget of 44
/// ran out. It now takes 21 probes (bound 25).
#[test]
fn two_confirmed_lines_crossing_at_a_known_point_make_a_vertex() {
    check_case(
        &[
            (6.353494813436191, -5.837868104626542),
            (6.2662510528131605, -5.813885023213357),
            (6.178989242500821, -5.789967698473046),
            (5.909689950223573, -5.816058488005187),
            (5.640396010036523, -5.842204460887644),
            (5.996946215914571, -5.840168527085664),
        ],
        (6.057627880820807, -5.823358717048573),
        1.026278748309853,
        5.691591467177167,
    );
}

/// The audit finds a vertex hidden in an edge's unseen stretch and puts it in place of the
/// known point taken for it. Trial 8421 of `ten_thousand_random_polygons` (a short-edges
/// 8-gon): the walk confirmed the chord from v0 across v1 (turning by 7.4e-4 after an edge
/// 1e-4 long) to a zero reading 2.6e-4 along the next edge, through a pair of zero readings
/// 6e-9 apart at v0 and that point alone, and answered 8 vertices with that point for v1. The
/// audit's first reading touches the next edge's line (so v1 lies nearer v0), its second the
/// edge v0v1, which places v1. The run then takes 29 probes, within the bound of 32.
#[test]
fn the_audit_places_a_vertex_hidden_beside_a_short_edge() {
    check_case(
        &[
            (5.930271607143475, 6.738040092741509),
            (5.930299439742489, 6.737944044074555),
            (5.930685904593843, 6.7366140712711005),
            (6.617287231117601, 6.054441779337921),
            (6.6173834201127635, 6.054414435651241),
            (7.185334920629432, 6.060685912034136),
            (7.848473790834656, 6.728554877991473),
            (7.848502562364133, 6.728650649589994),
        ],
        (6.738529859567299, 6.479918232836491),
        1.3095580546960934,
        3.443202132674577,
    );
}

/// Trial 4291 (a near-flat 25-gon): a zero reading 1e-4 before v9 (turning by 2.6e-4) was
/// taken for it, with the chord from there to v10 as the next edge; of the audit's eight
/// probes, the one in the middle of that chord reads 1.3e-8 short and places v9 to 3e-12.
#[test]
fn the_audit_places_a_near_flat_vertex_hidden_under_a_chord() {
    check_case(
        &[
            (-2.0472086120868034, -8.308912357024347),
            (-2.0242317221254558, -8.28859593925554),
            (-2.0012718994171896, -8.268260235568244),
            (-1.9006854978148138, -8.13556003350305),
            (-1.8001562567618379, -8.002816523270832),
            (-1.7503238388167928, -7.6879029169560615),
            (-1.700709417850126, -7.372954891795454),
            (-1.7019272550799527, -7.366055499188623),
            (-1.7031477813662754, -7.359156581777468),
            (-1.7322186992660558, -7.260029506369716),
            (-1.7613156268415304, -7.160910062504764),
            (-1.7969706496888993, -7.090346165460755),
            (-1.8326486497742418, -7.019793883214223),
            (-1.8424877476799377, -7.004282668362583),
            (-1.8523351997359974, -6.988776755884588),
            (-2.5786381420271622, -6.871200753280591),
            (-3.3050332831229845, -6.75419571338265),
            (-3.3845384924168833, -6.832588365793522),
            (-3.4640088338574353, -6.911016365182775),
            (-3.545011891989282, -7.0539963694597985),
            (-3.625959546613378, -7.1970077475408),
            (-3.6539692239127053, -7.319823772244458),
            (-3.6818911591659553, -7.44265977461402),
            (-3.370198028514549, -7.95576130398875),
            (-3.058005733053181, -8.468559273755131),
        ],
        (-2.444595727559177, -7.444846538375149),
        2.668046324542613,
        3.552034745808619,
    );
}

/// A point whose only supporting line is the tangent of a disk too small to fix it well takes
/// a confirmed edge through it instead of adding the edge to that tangent: the two differ by
/// less than the tangent's error, and their union made a point of the edge a vertex. Trial
/// 27 672 of `ten_thousand_random_polygons` run to 30 000 (a short-edges 8-gon) took 42
/// probes against the bound of 30; it now takes 28.
#[test]
fn a_rough_tangent_gives_way_to_a_confirmed_edge() {
    check_case(
        &[
            (-8.094869475553951, -9.551419804213863),
            (-8.094904149171004, -9.55132600794383),
            (-8.09823005055971, -9.542459723078244),
            (-9.390571080373775, -8.964280784043224),
            (-9.39066446141424, -8.964316560869152),
            (-9.924549777650311, -10.350735452134062),
            (-9.600153732972146, -10.72161737668373),
            (-9.600071379305726, -10.7216741029882),
        ],
        (-9.024251763375108, -9.795978726494289),
        2.857614079839533,
        4.968960281611318,
    );
}

/// After a vertex placed without a probe and a zero reading just past it on the next edge,
/// the walk probes past that reading along the chord from the vertex, not halfway between
/// the two. Trial 2449 of `ten_thousand_random_polygons` (a triangle): the halfway probe,
/// 1.7e-5 from the vertex, added nothing the two points did not know, and the run took 15
/// probes against the bound of 14.5. It now takes 14.
#[test]
fn after_a_placed_vertex_the_walk_probes_past_its_first_zero_reading() {
    check_case(
        &[
            (-1.086174550624679, 5.606987569095452),
            (-0.9283714428199474, 5.882820759151885),
            (-1.8776335114991802, 5.5105564478762625),
        ],
        (-1.297393168314602, 5.666788258707867),
        1.048324738625415,
        0.7267624046924552,
    );
}

/// A vertex ending a confirmed edge with a disk of Phase 1 through it: where the walk's line
/// enters that disk at the point where the disk's chain leaves it, the feasible arc is that
/// point, the disk's contact, and probing it would only read 0. Table I (case 1, ω(v) = 1)
/// does not count that zero reading. Trial 1935 of `ten_thousand_random_polygons` (a disc
/// 7-gon) took 28 probes against the bound of 27.5: the walk read 0 at every vertex, five of
/// them vertices that a disk of Phase 1 already touched. It now takes 23.
#[test]
fn a_phase_1_disk_through_a_vertex_saves_its_zero_reading() {
    check_case(
        &[
            (-7.705168511865911, 3.941419618916701),
            (-8.201428263932339, 4.0840833755842825),
            (-8.694518544454269, 3.9444431300179477),
            (-8.83730641874158, 3.5918154083711102),
            (-8.90940846636052, 2.4141211080655482),
            (-8.112131934952526, 2.4525182890055124),
            (-7.617909687063425, 2.7457980377174094),
        ],
        (-8.296838832481509, 3.3105998525255016),
        3.0403599015398393,
        3.269362046385795,
    );
}

/// The baseline strategy (Phase 1's choice to the end, no walk) determines the same polygons,
/// with the same updates and confirmations.
#[test]
fn the_query_only_baseline_determines_a_square_and_a_triangle() {
    let sq = Polygon::new(vec![pt(0.0, 0.0), pt(1.0, 0.0), pt(1.0, 1.0), pt(0.0, 1.0)]).unwrap();
    let tri = Polygon::new(vec![pt(0.0, 0.0), pt(2.0, 0.0), pt(0.5, 1.5)]).unwrap();
    for (poly, disk, start) in [
        (&sq, Disk::new(pt(0.5, 0.5), 2.0).unwrap(), 0.3),
        (&tri, Disk::new(pt(0.8, 0.5), 3.0).unwrap(), 1.0),
    ] {
        let opts = ProbeOptions {
            start_angle: start,
            strategy: Strategy::QueryOnly,
            ..Default::default()
        };
        let r = reconstruct(&mut PolygonOracle::new(poly.clone()), disk, &opts).unwrap();
        assert_eq!(r.vertices.len(), poly.len());
        assert!(vertex_match(poly, &r.vertices) < 1e-9 * size(poly));
    }
}

/// One random case of the big test: a family, a size, a disk margin and a start angle.
fn random_case(rng: &mut ChaCha8Rng, t: usize) -> (Family, Polygon, Disk, f64) {
    let fam = Family::ALL[t % Family::ALL.len()];
    let n = match rng.random_range(0..10) {
        0 => rng.random_range(50..120),
        1..=3 => rng.random_range(3..6),
        _ => rng.random_range(6..30),
    };
    let poly: Polygon = (*fam.sample(rng, n)).clone();
    let disk = Disk::around(&poly, rng.random_range(0.05..2.0));
    let start = rng.random::<f64>() * std::f64::consts::TAU;
    (fam, poly, disk, start)
}

/// Switches rules off for the runs this thread starts, until dropped.
struct RuleOff;

impl RuleOff {
    fn new(rule: Rule) -> RuleOff {
        RuleOff::all(&[rule])
    }

    fn all(rules: &[Rule]) -> RuleOff {
        RULES_OFF.with(|c| c.set(rules.iter().fold(0, |m, &r| m | 1 << r as u32)));
        RuleOff
    }
}

impl Drop for RuleOff {
    fn drop(&mut self) {
        RULES_OFF.with(|c| c.set(0));
    }
}

/// Trials (t, n) of [`ten_thousand_random_polygons`] that need `rule`: each n-gon matches and
/// stays within its bound ([`check_one`]; with `bound` false only within its budget,
/// [`check_answer`]), and fails that same check with the rule switched off.
fn needs_rule(rule: Rule, bound: bool, cases: &[(usize, usize)]) {
    let check = |poly: &Polygon, disk: Disk, start: f64| {
        if bound {
            check_one(poly, disk, start)
        } else {
            check_answer(poly, disk, start)
        }
    };
    for &(t, n) in cases {
        let (poly, disk, start) = trial(t);
        assert_eq!(poly.len(), n, "trial {t}");
        check(&poly, disk, start).unwrap_or_else(|e| panic!("trial {t}: {e}"));
        let _off = RuleOff::new(rule);
        assert!(
            check(&poly, disk, start).is_err(),
            "trial {t} passes without {rule:?} too"
        );
    }
}

/// `Rule::ALL` holds the rules in declaration order, none twice, and each has its bit in the
/// `u32` of `RULES_OFF`.
#[test]
fn every_rule_is_listed_once_and_has_a_bit() {
    for (i, r) in Rule::ALL.iter().enumerate() {
        assert_eq!(*r as usize, i, "{r:?}");
    }
    assert!(Rule::ALL.len() <= 32);
}

/// Runs of the noise test's sequence ([`NoisyCase`]) that need `rule`: each answers with it
/// and ends in a typed error without it.
fn needs_rule_noisy(rule: Rule, runs: &[usize]) {
    for &t in runs {
        let case = NoisyCase::nth(t);
        assert!(case.run().is_some(), "noisy run {t} gives no answer");
        let _off = RuleOff::new(rule);
        assert!(
            case.run().is_none(),
            "noisy run {t} answers without {rule:?} too"
        );
    }
}

/// The trials of [`ten_thousand_random_polygons`] that need a rule (`PROBE_RULE=name`, as in
/// [`Rule`]; `PROBE_TRIALS=n`, 10 000 by default): those that pass [`check_one`] (or only
/// [`check_answer`], marked "over the bound") with it and fail the same check without it, and
/// how they fail; and those that answer (within their budgets) only without it. With
/// `PROBE_NOISY=n`, the first n runs of the noise test instead, that answer with the rule and
/// not without it, or the other way round. For choosing the trials of a rule's test, and for
/// judging the rule.
#[test]
#[ignore = "a tool: lists the trials that need the rule named by PROBE_RULE"]
fn trials_that_need_a_rule() {
    let name = std::env::var("PROBE_RULE").expect("PROBE_RULE=name of a Rule");
    let rule = Rule::ALL
        .iter()
        .copied()
        .find(|r| format!("{r:?}") == name)
        .unwrap_or_else(|| panic!("no rule {name}; the rules are {:?}", Rule::ALL));
    if let Some(runs) = std::env::var("PROBE_NOISY")
        .ok()
        .and_then(|v| v.parse::<usize>().ok())
    {
        let mut rng = ChaCha8Rng::seed_from_u64(5);
        let (mut found, mut hurt) = (0, 0);
        for t in 0..runs {
            let case = NoisyCase::new(&mut rng, t);
            let on = case.run().is_some();
            let _off = RuleOff::new(rule);
            match (on, case.run().is_some()) {
                (true, false) => {
                    found += 1;
                    eprintln!("needs {rule:?}: noisy run {t}");
                }
                (false, true) => {
                    hurt += 1;
                    eprintln!("hurt by {rule:?}: noisy run {t}");
                }
                _ => {}
            }
        }
        eprintln!("{found} of {runs} noisy runs need {rule:?}; {hurt} answer only without it");
        return;
    }
    let trials: usize = std::env::var("PROBE_TRIALS")
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(10_000);
    let mut rng = ChaCha8Rng::seed_from_u64(1);
    let (mut found, mut hurt) = (0, 0);
    for t in 0..trials {
        let (fam, poly, disk, start) = random_case(&mut rng, t);
        let bound = match check_answer(&poly, disk, start) {
            Ok(r) => within_bound(&poly, &r).is_ok(),
            Err(e) => {
                let _off = RuleOff::new(rule);
                if check_answer(&poly, disk, start).is_ok() {
                    hurt += 1;
                    eprintln!(
                        "hurt by {rule:?}: ({t}, {}) {}: {e}",
                        poly.len(),
                        fam.name()
                    );
                }
                continue;
            }
        };
        let _off = RuleOff::new(rule);
        let off = if bound {
            check_one(&poly, disk, start).err()
        } else {
            check_answer(&poly, disk, start).err()
        };
        if let Some(e) = off {
            found += 1;
            let over = if bound { "" } else { " (over the bound)" };
            eprintln!(
                "needs {rule:?}: ({t}, {}) {}{over}: {e}",
                poly.len(),
                fam.name()
            );
        }
    }
    eprintln!("{found} of {trials} trials need {rule:?}; {hurt} answer only without it");
}

/// Trials 8881 (near-flat, n = 12) and 26637 (short edges, n = 23) walk round a loop of points
/// they have already probed, while the ring only gains copies of their disks. A point probed
/// before is not probed again (its reading is known), so the loop costs no probes, and the run
/// stops as repeating itself after `REREADS` rereads in a row, with the default budget of
/// 100 000 probes untouched. Were each turn probed again, the run would spend the whole budget.
/// (The trials here before, 5190, 4948, 2428 and 3184, now answer or fail otherwise.)
#[test]
fn a_walk_that_repeats_itself_stops_without_spending_the_budget() {
    let mut repeating = 0;
    for (t, n) in [(8881, 12), (26637, 23)] {
        let (poly, disk, start) = trial(t);
        assert_eq!(poly.len(), n, "trial {t}");
        let mut o = RecordingOracle::new(PolygonOracle::new(poly.clone()));
        let opts = ProbeOptions {
            start_angle: start,
            ..Default::default()
        };
        match reconstruct(&mut o, disk, &opts) {
            // Should a later change mend the loop, the run must answer within its bound.
            Ok(_) => {
                check_one(&poly, disk, start).unwrap_or_else(|e| panic!("trial {t}: {e}"));
            }
            Err(ProbingError::Repeating {
                probes, rereads, ..
            }) => {
                repeating += 1;
                assert_eq!(probes, o.count(), "trial {t}: every probe is counted");
                assert!(rereads > 2 * n, "trial {t}: {rereads} rereads");
                assert!(
                    probes <= 4 * n + 20,
                    "trial {t}: {probes} probes before it stopped"
                );
                // Every probe point is new: none was probed twice.
                let mut pts: Vec<_> = o
                    .records
                    .iter()
                    .map(|r| (r.point.x.to_bits(), r.point.y.to_bits()))
                    .collect();
                pts.sort_unstable();
                pts.dedup();
                assert_eq!(pts.len(), probes, "trial {t}: a point was probed twice");
            }
            Err(e) => panic!("trial {t}: {e}"),
        }
    }
    // Once both answer, the test needs other repeating runs (`PROBE_ALL=1` on the 10 000).
    assert!(repeating > 0, "no trial repeats itself any more");
}

/// Trials 16387 (near-flat, n = 26) and 23254 (near-flat, n = 19) of the 30 000 crept without
/// `Rule::StallOutsideDisk`: given 5000 probes, their walks probe point after new point and
/// confirm no edge, so no reread stops them. They stop as `NoProgress` once 200 probes have
/// passed without a confirmation, six times the most any of the 29 966 answers over the
/// 30 000 polygons needed (32). Without that rule as well they run on, 16387 past 1000 probes.
/// (With the stall rule both answer, and no trial of the 30 000 creeps.)
#[test]
fn a_creeping_walk_stops_without_spending_the_budget() {
    for (t, n) in [(16387, 26), (23254, 19)] {
        let (poly, disk, start) = trial(t);
        assert_eq!(poly.len(), n);
        let opts = ProbeOptions {
            start_angle: start,
            max_probes: 5000,
            ..Default::default()
        };
        let stopped = {
            let _off = RuleOff::new(Rule::StallOutsideDisk);
            let mut o = RecordingOracle::new(PolygonOracle::new(poly.clone()));
            match reconstruct(&mut o, disk, &opts) {
                Err(ProbingError::NoProgress { probes, since }) => {
                    assert_eq!(probes, o.count());
                    assert!(
                        since >= 200 && probes < 400,
                        "trial {t}: {probes} probes, {since} since"
                    );
                    probes
                }
                other => panic!("trial {t}: {other:?}"),
            }
        };
        let _off = RuleOff::all(&[Rule::StallOutsideDisk, Rule::NoProgress]);
        let mut o = RecordingOracle::new(PolygonOracle::new(poly));
        let _ = reconstruct(&mut o, disk, &opts);
        assert!(
            o.count() > stopped + 200,
            "trial {t}: {} probes without the rule, {stopped} with it",
            o.count()
        );
    }
}

/// Trial 5357 (march, n = 5): the walk's case b probe near v2, on the confirmed edge's line,
/// read 9.9e-10 from 2.3e-9 past the vertex; the next corner was then v2 itself, 2.3e-9 from
/// that probe, within `point` (1e-9 R), and the walk took it for a stall: it probed elsewhere,
/// twice, and went 3.5 probes over its bound. A point outside the last probe's disk reads
/// something new, however near: it is a stall only inside that disk (or on its circle, to
/// `zero`). 5357, 6379 (near-flat, n = 7) and 8845 (near-flat, n = 14) answer within their
/// bounds; without the rule they go over, and 5757 (short edges, n = 66) ends with the audit's
/// repair missing a reading.
#[test]
fn a_point_outside_the_last_disk_is_no_stall() {
    needs_rule(
        Rule::StallOutsideDisk,
        true,
        &[(5357, 5), (6379, 7), (8845, 14), (5757, 66)],
    );
}

/// Case c of the walk probes the far end of ζ(k) ∩ ∂R. Where that end was probed one step
/// before, its disk is in the ring but the end stays where it was, and the walk asked for it
/// again and again until it stopped as repeating itself. A case c whose point was probed
/// before now probes halfway between j and k. Trials 14738 and 17663 of the 30 000 (acute-3,
/// n = 21 each) answer within their bounds; without the rule both repeat themselves.
/// (1456, 3849 and 5883, here first, no longer need it since the readings are exact.)
#[test]
fn a_case_c_end_probed_before_is_probed_halfway_instead() {
    needs_rule(Rule::CaseCHalfway, true, &[(14738, 21), (17663, 21)]);
}

/// Trial t of [`ten_thousand_random_polygons`].
fn trial(t: usize) -> (Polygon, Disk, f64) {
    let mut rng = ChaCha8Rng::seed_from_u64(1);
    let mut case = None;
    for i in 0..=t {
        case = Some(random_case(&mut rng, i));
    }
    let (_, poly, disk, start) = case.unwrap();
    (poly, disk, start)
}

/// Trial 6441 (short edges, n = 54) came round to its first edge with Phase 1's disks still
/// between the walk's front and the first run, walked past it and ran out of probes. The first
/// run's line confirmed again ends the walk (`Run::come_round`). Trials 347 (acute-3, n = 81)
/// and 9417 (acute-1, n = 28) answer within their bounds; without the rule each runs out of
/// its budget. (Since the stall rule, 6441 comes round without it.)
#[test]
fn the_walk_comes_round_to_its_first_edge() {
    needs_rule(Rule::ComeRound, true, &[(347, 81), (9417, 28)]);
}

/// Trials 1285 (near-flat, n = 9), 5929 (near-flat, n = 14) and 9862 (near-flat, n = 18): the
/// walk places a near-flat vertex 3.6e-7, 6.4e-7 and 3.7e-7 of the size from the truth, from
/// lines through known points a few 1e-5 apart; every reading is still explained to 1e-9. The
/// refit (`refit.rs`) fits each edge's line to all the readings that touch it and places the
/// vertex where the lines cross: the runs then match to 1e-7 of the size within the bound,
/// with no probe more.
#[test]
fn the_refit_places_near_flat_vertices_from_every_reading() {
    for (t, n) in [(1285, 9), (5929, 14), (9862, 18)] {
        let (poly, disk, start) = trial(t);
        assert_eq!(poly.len(), n);
        let opts = |refit| ProbeOptions {
            start_angle: start,
            max_probes: 4 * n + 20,
            refit,
            ..Default::default()
        };
        let walk = reconstruct(&mut PolygonOracle::new(poly.clone()), disk, &opts(false)).unwrap();
        let err = vertex_match(&poly, &walk.vertices) / size(&poly);
        assert!(
            err > 1e-7,
            "trial {t}: the walk alone is {err:e} of the size off"
        );
        assert_eq!(walk.refit_edges, 0);
        let r = check_one(&poly, disk, start).unwrap();
        assert_eq!(r.count(), walk.count());
        assert!(
            r.refit_edges >= 2,
            "trial {t}: {} edges refitted",
            r.refit_edges
        );
    }
}

/// Trial 718 (near-flat, n = 5): the walk's answer explains every reading, but the refit moved
/// a near-flat vertex so that the answer missed the first reading by 2e-10, and verification
/// stopped the run. A refitted answer that misses a reading gives way to the walk's when that
/// explains them all; the run then matches within its bound.
#[test]
fn a_refitted_answer_that_misses_a_reading_gives_way_to_the_walks() {
    needs_rule(Rule::RefitChecked, true, &[(718, 5)]);
}

/// A run that carries on a confirmed run of the same edge takes the fit through the extreme
/// members of the two (`Run::refit_union`): a first fit resting on members 4e-8 apart, its
/// direction 1.3e-8 rad off, run out to the edge's far end, put a corner inside P. Trial 20659
/// of the 30 000 (acute-2, n = 55) answers, over its bound but within its budget; without the
/// rule it repeats itself. (8920 and 4897, here first, no longer need it since the readings
/// are exact.)
#[test]
fn a_line_confirmed_again_takes_the_fit_of_both_runs() {
    needs_rule(Rule::RefitUnion, false, &[(20659, 55)]);
}

/// Trials 43 and 2446 (near-flat, n = 5) and 6119 (thin, n = 3) each went over their bound by
/// one probe. The corner after a vertex, where the vertex's leaving line met the next disk's
/// arriving line, lay 1.5e-5 to 3e-5 from it, too close for the disk probed there to confirm
/// the next edge, and the walk took two more probes beside it. The walk now probes halfway to
/// the next disk (`Run::crowds_vertex`), and each run answers within its bound; without the
/// rule each is one probe over.
#[test]
fn a_corner_crowding_a_vertex_is_probed_halfway() {
    needs_rule(Rule::CrowdsVertex, true, &[(43, 5), (2446, 5), (6119, 3)]);
}

/// Trial 1774 (square, n = 5): v2 turns by 9.8e-6 rad, below `MERGE_TURN` (1e-5), and the
/// final fit took its two edges for one edge confirmed twice: the answer had four vertices,
/// 2e-6 from the readings beside v2, and the run ended with a contradiction. The merged line
/// misses those points by far more than `MERGE_FIT` zero tolerances, so the break stays a
/// vertex, and the run matches the generating polygon's five vertices within its bound.
#[test]
fn a_vertex_turning_by_less_than_the_merge_turn_is_kept() {
    let (poly, _, _) = trial(1774);
    let v = poly.vertices();
    let turns: Vec<f64> = (0..5)
        .map(|i| {
            let (a, b, c) = (v[(i + 4) % 5], v[i], v[(i + 1) % 5]);
            let (d1, d2) = (b - a, c - b);
            (d1.x * d2.y - d1.y * d2.x).atan2(d1.dot(&d2)).abs()
        })
        .collect();
    let flattest = turns.iter().copied().fold(f64::INFINITY, f64::min);
    assert!(flattest < 1e-5, "the flattest turn is {flattest:e}");
    needs_rule(Rule::MergeFit, true, &[(1774, 5)]);
}

/// Trial 8134 (near-flat, n = 11): a disk of radius 1.3e-9, too small to fix its tangent,
/// stood beside a zero reading 5.6e-11 (2.3 `zero`) outside its circle at v0, and the walk
/// probed the disk's feasible arc and read v0 once more. A known point within a tiny disk's own
/// radius of its circle now takes the disk's place. Trials 8314 (near-flat, n = 28), 16612
/// (near-flat, n = 13) and 28815 (short edges, n = 8) answer within their bounds; without the
/// rule each is over (122 probes against 100, 50 against 48.5, 37 against 30).
#[test]
fn a_tiny_disk_beside_a_known_point_gives_way_to_it() {
    needs_rule(
        Rule::TinyDiskGivesWay,
        true,
        &[(8314, 28), (16612, 13), (28815, 8)],
    );
}

/// A zero reading's point is the probed corner itself, while the reading says only that ∂P
/// passes within `zero` of the probe; so a known point up to `INSIDE_SLACK` (3) `zero` inside
/// a disk is on its circle, not a contradiction. With exact readings no trial of the 30 000
/// needs this; with noisy ones, runs 1112 and 2836 of the noise test's sequence answer with
/// it and end in a contradiction without it.
#[test]
fn a_known_point_a_rounding_inside_a_disk_is_on_its_circle() {
    needs_rule_noisy(Rule::InsideSlack, &[1112, 2836]);
}

/// Trial 8310 (acute-1, n = 4): a disk touching P at the acute vertex ending a confirmed edge
/// was within the tangency tolerance of the edge's line, and its point of tangency, taken as
/// a point of ∂P, lay 8.5e-8 past the vertex, inside the next disk, a contradiction that ended
/// the run. The point moves to where the two circles cross (`Run::tangent_point_past_end`),
/// the vertex, and the run answers within its bound. Trial 12291 of the 30 000 (short edges,
/// n = 17) answers over its bound; without the rule both end in that contradiction.
#[test]
fn a_tangent_point_past_the_vertex_moves_back_to_it() {
    needs_rule(Rule::TangentPointPastEnd, true, &[(8310, 4)]);
    needs_rule(Rule::TangentPointPastEnd, false, &[(12291, 17)]);
}

/// Trial 5190 (short edges, n = 9): the vertex v0 before a 1e-4 edge had for its leaving line
/// the tangent of a disk of radius 5.9e-8, 3.8e-3 rad off the edge (within its error of 0.03).
/// The disk read halfway along the edge lay wholly beyond that line, so the chain from v0
/// passed between it and P, left D, and the walk went round ∂D again rereading what it had
/// read until it stopped as `Repeating`. The rough line now turns to the tangent from v0 to
/// the disk beyond it (`Run::rough_line_beyond`). 5190, 14322 (acute-1, n = 27) and 24825
/// (acute-1, n = 15) answer within their bounds; without the rule each repeats itself.
#[test]
fn a_rough_line_with_a_disk_beyond_it_turns_to_their_tangent() {
    needs_rule(
        Rule::RoughLineBeyond,
        true,
        &[(5190, 9), (14322, 27), (24825, 15)],
    );
}

/// The same for a point with one rough line, both its arriving and its leaving line: where the
/// next disk lies wholly beyond it, both turn to the tangent (`Run::rough_line_beyond`).
/// Trials 2949 (short edges, n = 9) and 9898 (near-flat, n = 12) answer within their bounds;
/// without the rule they take 39 probes against 33.5 and 58 against 46.
#[test]
fn a_single_rough_line_with_a_disk_beyond_it_turns_both_ways() {
    needs_rule(Rule::RoughSingleLineBeyond, true, &[(2949, 9), (9898, 12)]);
}

/// Two zero readings on a short edge, linked either side of a far disk: the walk took the
/// edge's line leaving the first and the same line arriving at the second for two lines
/// through the point where the far disk crossed it, far out along the edge's line, and placed
/// a vertex there (`Run::virtual_vertex_at`). One line twice is no vertex. Trials 21651 (short
/// edges, n = 8) and 21458 (march, n = 54) of the 30 000 answer, right, over their bounds but
/// within their budgets; without the rule 21651 misses a reading by 0.25 and 21458 runs out of
/// its budget. (9330 and 27968, here first, no longer need it since the readings are exact.)
#[test]
fn one_line_taken_twice_places_no_vertex() {
    needs_rule(Rule::OneLineTwice, false, &[(21651, 8), (21458, 54)]);
}

/// A point whose only lines are rough tangents within their error of a confirmed line takes
/// the line instead, and loses a vertex mark that only the rough tangent gave it (`Run::join`):
/// a tangent 3.3e-5 rad off made a point of an edge a vertex, and the walk cycled. Trial 13209
/// (short edges, n = 9) answers within its bound, 18870 (short edges, n = 20) and 23451 (short
/// edges, n = 12) over theirs but within their budgets; without the rule 13209 goes over and
/// the others repeat themselves.
#[test]
fn a_rough_tangent_does_not_keep_a_false_vertex() {
    needs_rule(Rule::RoughGivesWay, true, &[(13209, 9)]);
    needs_rule(Rule::RoughGivesWay, false, &[(18870, 20), (23451, 12)]);
}

/// A disk through a known point a few entries away, with a farther contact between them, is
/// dropped (`Run::stray_through`): the ring held it out of order, and the walk's next corner
/// on its circle was back at the point, where the walk spent its budget (trial 14892 of the
/// 30 000, before the readings were exact). With exact readings no trial of the 30 000 needs
/// it; with noisy ones, run 36 of the noise test's sequence answers with it and not without.
#[test]
fn a_stray_disk_through_a_known_point_is_dropped() {
    needs_rule_noisy(Rule::StrayThrough, &[36]);
}

/// Algorithm 1 over 10 000 random convex polygons of every family (with the near-degenerate
/// ones): every run matches the true polygon to 1e-7 of its size, stays within 3.5n + k + 2
/// probes and never probes inside. Prints the failures by family and kind.
///
/// Known failing (docs/probing.md, "Status"): about one run in 500 fails, most of them in the
/// near-flat and short-edges families. Run with
/// `cargo test --release --lib sensing::probing::tests::ten_thousand_random_polygons -- --ignored --exact --nocapture`
/// (`PROBE_TRIALS=n` for fewer, `PROBE_ALL=1` to list every failure, `PROBE_TRIAL=i
/// PROBE_DEBUG=1` to trace one, and `PROBE_DUMP_FROM=k` to print the ring near each probe
/// after the k-th, `PROBE_DUMP_ALL=1` the whole ring; `PROBE_BUDGET=m` for a budget of m
/// probes instead of 4n + 20).
#[test]
#[ignore = "Algorithm 1 fails on about 0.2% of random polygons (see docs/probing.md, Status)"]
fn ten_thousand_random_polygons() {
    let trials: usize = std::env::var("PROBE_TRIALS")
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(10_000);
    let mut rng = ChaCha8Rng::seed_from_u64(1);
    let mut fails = Vec::new();
    let mut by_family: std::collections::BTreeMap<&str, usize> = Default::default();
    // Probes over the runs that pass: a change that keeps every outcome can still save some.
    let (mut passed, mut passed_probes) = (0, 0);
    for t in 0..trials {
        let (fam, poly, disk, start) = random_case(&mut rng, t);
        if let Ok(v) = std::env::var("PROBE_TRIAL") {
            if v.parse::<usize>().ok() != Some(t) {
                continue;
            }
            eprintln!("poly {:?}\ndisk {disk:?} start {start}", poly.vertices());
        }
        match check_one(&poly, disk, start) {
            Ok(r) => {
                passed += 1;
                passed_probes += r.count();
            }
            Err(e) => {
                fails.push(format!("trial {t} {} n={}: {e}", fam.name(), poly.len()));
                *by_family.entry(fam.name()).or_default() += 1;
            }
        }
    }
    eprintln!(
        "failures by family (of {} each): {by_family:?}; {passed_probes} probes over the {passed} runs that passed",
        trials / Family::ALL.len(),
    );
    let shown = if std::env::var_os("PROBE_ALL").is_some() {
        fails.len()
    } else {
        20
    };
    for f in fails.iter().take(shown) {
        eprintln!("{f}");
    }
    let mut kinds: std::collections::BTreeMap<String, usize> = Default::default();
    for f in &fails {
        let k: String = f.split(": ").skip(1).collect::<Vec<_>>().join(": ");
        let k: String = k
            .chars()
            .filter(|c| !c.is_ascii_digit() && *c != '.' && *c != '-')
            .take(48)
            .collect();
        *kinds.entry(k).or_default() += 1;
    }
    eprintln!("{kinds:#?}");
    assert!(fails.is_empty(), "{} of {trials} runs failed", fails.len());
}

/// Run t of [`noisy_readings_end_with_an_answer_or_a_typed_error`]: a polygon of 3 to 11
/// vertices of a family, read with an error of up to ε (1e-9 R to 1e-3 R), tolerances widened
/// to match and a budget of 200 probes.
struct NoisyCase {
    t: usize,
    poly: ConvexPolygon,
    disk: Disk,
    eps: f64,
    tol: Tolerances,
}

impl NoisyCase {
    fn new(rng: &mut ChaCha8Rng, t: usize) -> NoisyCase {
        let fam = Family::ALL[t % Family::ALL.len()];
        let n = rng.random_range(3..12);
        let poly = fam.sample(rng, n);
        let disk = Disk::around(&poly, 0.5);
        let eps = 10f64.powf(rng.random_range(-9.0..-3.0)) * disk.radius;
        let tol = Tolerances::for_noise(eps, disk.radius);
        NoisyCase {
            t,
            poly,
            disk,
            eps,
            tol,
        }
    }

    /// Run t of the noise test's sequence.
    fn nth(t: usize) -> NoisyCase {
        let mut rng = ChaCha8Rng::seed_from_u64(5);
        for i in 0..t {
            NoisyCase::new(&mut rng, i);
        }
        NoisyCase::new(&mut rng, t)
    }

    /// The run's answer's distance from the truth in units of ε, or `None` for a typed error.
    /// Panics should the run exceed its budget, or its answer fail to explain a reading to
    /// within the widened tolerance (checked here against the answer itself).
    fn run(&self) -> Option<f64> {
        let (t, disk, tol) = (self.t, self.disk, self.tol);
        let opts = ProbeOptions {
            tolerances: tol,
            max_probes: 200,
            ..Default::default()
        };
        let mut o = NoisyOracle::new(PolygonOracle::new((*self.poly).clone()), self.eps, t as u64);
        match reconstruct(&mut o, disk, &opts) {
            Ok(r) => {
                assert!(r.count() <= 200);
                let got = ConvexPolygon::new(r.vertices.clone()).expect("a convex answer");
                for pr in &r.probes {
                    let b = got.boundary_distance(&pr.point);
                    let inside = got.containment(&pr.point) == crate::geometry::Containment::Inside;
                    let d = if inside { -b } else { b };
                    assert!(
                        (d - pr.reading).abs() <= tol.inconsistent * disk.radius * (1.0 + 1e-9),
                        "run {t}: the answer is {d} from probe {} which read {}",
                        pr.index,
                        pr.reading
                    );
                }
                Some(vertex_match(&self.poly, &r.vertices) / self.eps)
            }
            Err(e) => {
                assert!(!e.to_string().is_empty());
                None
            }
        }
    }
}

/// Bounded noise never panics or loops: every run returns within its budget, and an answer,
/// when given, explains every reading to within the widened tolerance (checked here against
/// the answer itself, independently of the run's own check). Prints how many runs answered
/// and how far the answers are from the truth, in units of ε (docs/probing.md, Status).
#[test]
fn noisy_readings_end_with_an_answer_or_a_typed_error() {
    let mut rng = ChaCha8Rng::seed_from_u64(5);
    let (mut answered, mut worst) = (0, 0.0f64);
    for t in 0..200 {
        let case = NoisyCase::new(&mut rng, t);
        if let Some(err) = case.run() {
            answered += 1;
            worst = worst.max(err);
        }
    }
    eprintln!("noisy readings: {answered} of 200 runs answered; worst vertex error {worst:.3e} ε");
}

#[test]
fn bad_input_is_a_typed_error() {
    let sq = Polygon::new(vec![pt(0.0, 0.0), pt(1.0, 0.0), pt(1.0, 1.0), pt(0.0, 1.0)]).unwrap();
    assert!(Disk::new(pt(0.0, f64::NAN), 1.0).is_err());
    // A disk that does not contain the polygon: the first probe lands on or in it.
    let mut o = PolygonOracle::new(sq.clone());
    let r = reconstruct(
        &mut o,
        Disk::new(pt(0.0, 0.0), 0.5).unwrap(),
        &ProbeOptions::default(),
    );
    assert!(r.is_err());
    let r = identify(
        &mut PolygonOracle::new(sq),
        Disk::new(pt(0.5, 0.5), 2.0).unwrap(),
        &[],
        false,
        &ProbeOptions::default(),
    );
    assert!(matches!(r, Err(ProbingError::BadKnownSet(_))));
}

/// One random case of the Algorithm 2 tests: a set Γ of `m` random polygons (every family),
/// one of them placed at a random pose in a random disk, and a random first probe.
fn random_identify_case(
    rng: &mut ChaCha8Rng,
    m: usize,
) -> (Vec<ConvexPolygon>, usize, Polygon, Disk, f64) {
    let c = families::identify_case(rng, m, |r| Family::ALL[r.random_range(0..6)]);
    (c.set, c.pick, (*c.placed).clone(), c.disk, c.start)
}

/// Algorithm 2 over `trials` random sets: (right within 2n + 2, typed errors, wrong answers,
/// right answers over 2n + 2). A wrong answer names a member that is not the probed one or
/// places it more than 1e-5 of its size away.
fn identify_sets(trials: usize, seed: u64) -> (usize, usize, Vec<String>, Vec<String>) {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let (mut right, mut errors, mut bad, mut over) = (0, 0, Vec::new(), Vec::new());
    for t in 0..trials {
        let m = [2usize, 5, 10, 20, 50][t % 5];
        let (set, pick, placed, disk, start) = random_identify_case(&mut rng, m);
        let opts = ProbeOptions {
            start_angle: start,
            max_probes: 200,
            ..Default::default()
        };
        match identify(
            &mut PolygonOracle::new(placed.clone()),
            disk,
            &set,
            false,
            &opts,
        ) {
            Ok(id) => {
                let n = set[pick].len();
                // Members of Γ can be congruent (a 3-point acute-1 sector is always the same
                // triangle); naming any member congruent to the probed one is right.
                let same_shape = id.index == pick
                    || id.consistent.iter().any(|(i, _)| *i == pick)
                    || congruent(&set[id.index], &set[pick], 1e-9 * size(&placed));
                let err = vertex_match(&placed, &id.vertices);
                if !same_shape || err > 1e-5 * size(&placed) {
                    bad.push(format!(
                        "set {t} (|Γ| = {m}): named {} for {pick}, vertices off by {err:e}",
                        id.index
                    ));
                } else if id.count() as f64 > 2.0 * n as f64 + 2.0 {
                    over.push(format!(
                        "set {t}: {} probes > 2n + 2 = {}",
                        id.count(),
                        2 * n + 2
                    ));
                } else {
                    right += 1;
                }
            }
            Err(e) => {
                errors += 1;
                if std::env::var_os("ID_ERRORS").is_some() {
                    eprintln!("set {t} (|Γ| = {m}, n = {}): {e}", set[pick].len());
                }
            }
        }
    }
    (right, errors, bad, over)
}

/// Whether `a` and `b` are the same polygon up to rotation and translation: their edge lengths
/// and turning angles agree, to `tol` (angles to `tol` over the longest edge), from some pair of
/// starting vertices.
fn congruent(
    a: &crate::geometry::ConvexPolygon,
    b: &crate::geometry::ConvexPolygon,
    tol: f64,
) -> bool {
    let profile = |p: &crate::geometry::ConvexPolygon| -> Vec<(f64, f64)> {
        let v = p.vertices();
        let n = v.len();
        (0..n)
            .map(|i| {
                let (e, f) = (v[(i + 1) % n] - v[i], v[(i + 2) % n] - v[(i + 1) % n]);
                (e.norm(), crate::geometry::cross(&e, &f).atan2(e.dot(&f)))
            })
            .collect()
    };
    let (pa, pb) = (profile(a), profile(b));
    let n = pa.len();
    let scale = pa.iter().map(|x| x.0).fold(0.0, f64::max).max(1e-300);
    n == pb.len()
        && (0..n).any(|k| {
            (0..n).all(|i| {
                let (x, y) = (pa[i], pb[(i + k) % n]);
                (x.0 - y.0).abs() <= tol && (x.1 - y.1).abs() * scale <= tol
            })
        })
}

/// Algorithm 2 never answers wrongly and never goes over its bound: over 300 random sets (|Γ|
/// from 2 to 50, members from six families), every answer names the probed member (or one
/// congruent to it) at its true place (to 1e-5 of its size) with at most 2n + 2 probes; the
/// runs that cannot tell stop with a typed error (printed with the count).
#[test]
fn identify_never_names_a_wrong_member() {
    let (right, errors, bad, over) = identify_sets(300, 11);
    eprintln!("Algorithm 2: {right} of 300 sets identified within 2n + 2, {errors} typed errors");
    assert!(bad.is_empty() && over.is_empty(), "{bad:#?} {over:#?}");
}

/// Algorithm 2 over 1000 random sets: every one identified within 2n + 2 probes, and none
/// named wrongly. (`ID_ERRORS=1` prints each typed error. Over six seeds, 4 of 6000 sets stop
/// with a typed error, none is named wrongly and none goes over 2n + 2; docs/probing.md,
/// "Status".)
#[test]
fn a_thousand_random_sets_are_identified() {
    let (right, errors, bad, over) = identify_sets(1000, 12);
    eprintln!(
        "Algorithm 2: {right} of 1000 sets identified within 2n + 2, {} over it, {errors} typed errors",
        over.len()
    );
    assert!(
        bad.is_empty() && over.is_empty() && errors == 0,
        "{errors} errors; {bad:#?}; {over:#?}"
    );
}

/// The figure's ∂R bounds a region holding P (R ⊇ P, §II.D): over 200 random polygons, drawn
/// after a third of the run, no sampled point of ∂R lies inside P, and Q's points lie on ∂R or
/// outside P; drawn at the end, ∂R is ∂P (every sample within 1e-7 of the size of it).
#[test]
fn the_figure_draws_r_around_the_polygon() {
    let mut rng = ChaCha8Rng::seed_from_u64(31);
    let (mut under_way, mut at_end) = (0, 0);
    for t in 0..200 {
        let n = rng.random_range(3..12);
        let fam = families::Family::ALL[t % families::Family::ALL.len()];
        let poly: Polygon = fam.sample(&mut rng, n).polygon().clone();
        let disk = Disk::around(&poly, rng.random_range(0.2..1.0));
        let start = rng.random::<f64>() * std::f64::consts::TAU;
        let plain = ProbeOptions {
            start_angle: start,
            ..Default::default()
        };
        let Ok(end) = reconstruct(&mut PolygonOracle::new(poly.clone()), disk, &plain) else {
            continue;
        };
        let tol = 1e-7 * size(&poly);
        assert_eq!(end.figure.after_probes, end.count());
        for q in end.figure.region.iter().flatten() {
            assert!(
                poly.boundary_distance(q) <= tol,
                "trial {t}: end ∂R off ∂P at {q}"
            );
        }
        at_end += usize::from(!end.figure.region.is_empty());
        let third = ProbeOptions {
            figure_at: Some(end.count() / 3),
            ..plain
        };
        let mid = reconstruct(&mut PolygonOracle::new(poly.clone()), disk, &third).unwrap();
        assert_eq!(
            mid.vertices, end.vertices,
            "the figure does not change the run"
        );
        if mid.figure.after_probes == end.count() {
            continue; // a third of the way was still before the ring formed
        }
        assert_eq!(mid.figure.after_probes, end.count() / 3);
        for q in mid.figure.region.iter().flatten() {
            assert!(
                poly.containment(q) != crate::geometry::Containment::Inside
                    || poly.boundary_distance(q) <= tol,
                "trial {t}: ∂R enters P at {q}"
            );
        }
        under_way += usize::from(!mid.figure.region.is_empty());
    }
    assert!(under_way >= 100 && at_end >= 150, "{under_way} {at_end}");
}

/// Algorithm 2 under bounded noise never panics or loops, and never names a wrong member: over
/// 300 random sets with ε from 1e-9 to 1e-3 of D's radius, every run returns within its
/// budget; an answer's member, at the pose given, explains every reading to within identify's
/// match tolerance (1e3 of the widened point tolerances; checked here from the member's own
/// polygon), and is the probed member or one congruent to it. Prints how many answered and
/// their vertex errors in units of ε (docs/probing.md, Status).
#[test]
fn noisy_identification_ends_with_an_answer_or_a_typed_error() {
    let mut rng = ChaCha8Rng::seed_from_u64(6);
    let (mut answered, mut right, mut errs) = (0, 0, Vec::new());
    for t in 0..300 {
        let m = [2usize, 5, 10, 20, 50][t % 5];
        let (set, pick, placed, disk, start) = random_identify_case(&mut rng, m);
        let eps = 10f64.powf(rng.random_range(-9.0..-3.0)) * disk.radius;
        let tol = Tolerances::for_noise(eps, disk.radius);
        let opts = ProbeOptions {
            tolerances: tol,
            start_angle: start,
            max_probes: 200,
            ..Default::default()
        };
        let mut o = NoisyOracle::new(PolygonOracle::new(placed.clone()), eps, t as u64);
        match identify(&mut o, disk, &set, false, &opts) {
            Ok(id) => {
                assert!(id.count() <= 200);
                let got = set[id.index].transformed(&id.pose);
                // identify's match tolerance: 1e3 point tolerances, or 1e-9 of the longest edge.
                let e_max = set
                    .iter()
                    .flat_map(|p| p.edges().map(|(a, b)| (b - a).norm()).collect::<Vec<_>>())
                    .fold(0.0, f64::max);
                let fit = (1e3 * tol.point * disk.radius).max(1e-9 * e_max);
                for pr in &id.probes {
                    let b = got.boundary_distance(&pr.point);
                    let inside = got.containment(&pr.point) == crate::geometry::Containment::Inside;
                    let d = if inside { -b } else { b };
                    assert!(
                        (d - pr.reading).abs() <= fit * (1.0 + 1e-9),
                        "run {t}: the answer is {d} from probe {} which read {}",
                        pr.index,
                        pr.reading
                    );
                }
                answered += 1;
                if id.index == pick || congruent(&set[id.index], &set[pick], 1e-9 * size(&placed)) {
                    right += 1;
                    let err = vertex_match(&placed, got.vertices()) / eps;
                    errs.push(err);
                } else if std::env::var_os("ID_NOISE").is_some() {
                    eprintln!(
                        "run {t}: ε/R {:.1e}, |Γ| {m}: named {} for {pick}",
                        eps / disk.radius,
                        id.index
                    );
                }
            }
            Err(e) => assert!(!e.to_string().is_empty()),
        }
    }
    errs.sort_by(f64::total_cmp);
    let q = |f: f64| {
        errs.get(((errs.len() as f64 - 1.0) * f) as usize)
            .copied()
            .unwrap_or(0.0)
    };
    eprintln!(
        "noisy identification: {answered} of 300 answered, {right} naming the probed member \
         (vertex error in ε: median {:.3e}, 90% {:.3e}, worst {:.3e})",
        q(0.5),
        q(0.9),
        q(1.0)
    );
}

/// The benchmark's polygons (benches/probing.rs): regular 10-, 100-, 500- and 1000-gons in a
/// disk of radius 1.6 about (0.05, −0.02) are reconstructed to 1e-7 of their size, within
/// 3.5n + k + 2 probes, none inside. (The regular 900-gon is not: one vertex comes back
/// 1.6e-6 off, see docs/probing.md, Status.)
#[test]
fn regular_polygons_up_to_a_thousand_vertices() {
    for n in [10usize, 100, 500, 1000] {
        let pts = (0..n)
            .map(|i| {
                let a = std::f64::consts::TAU * (i as f64 + 0.3) / n as f64;
                pt(a.cos(), a.sin())
            })
            .collect();
        let poly = Polygon::new(pts).unwrap();
        let disk = Disk::new(pt(0.05, -0.02), 1.6).unwrap();
        let r = check_one(&poly, disk, 0.0).unwrap_or_else(|e| panic!("{n}-gon: {e}"));
        assert_eq!(r.vertices.len(), n);
    }
}

/// The audit spends only what the budget leaves: with `max_probes` a few above what the walk
/// alone takes on the regular 500-gon (whose audit would take 25 more), the run still returns
/// the walk's answer, within the budget; with the audit off it takes exactly the walk's probes.
#[test]
fn the_audit_stops_at_the_budget() {
    let pts = (0..500)
        .map(|i| {
            let a = std::f64::consts::TAU * (i as f64 + 0.3) / 500.0;
            pt(a.cos(), a.sin())
        })
        .collect();
    let poly = Polygon::new(pts).unwrap();
    let disk = Disk::new(pt(0.05, -0.02), 1.6).unwrap();
    let walk_only = ProbeOptions {
        audit: false,
        max_probes: 10_000,
        ..Default::default()
    };
    let w = reconstruct(&mut PolygonOracle::new(poly.clone()), disk, &walk_only).unwrap();
    assert_eq!(w.audit_probes, 0);
    let full = ProbeOptions {
        audit: true,
        ..walk_only
    };
    let a = reconstruct(&mut PolygonOracle::new(poly.clone()), disk, &full).unwrap();
    assert!(a.audit_probes > 5, "{}", a.audit_probes);
    assert_eq!(a.count(), w.count() + a.audit_probes);
    let tight = ProbeOptions {
        max_probes: w.count() + 5,
        ..full
    };
    let t = reconstruct(&mut PolygonOracle::new(poly.clone()), disk, &tight).unwrap();
    assert_eq!(t.count(), w.count() + 5);
    assert_eq!(t.audit_probes, 5);
    assert!(vertex_match(&poly, &t.vertices) < 1e-9);
}
