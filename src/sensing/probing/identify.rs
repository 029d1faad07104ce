//! Algorithm 2 of Adler, Panahi, van der Stappen & Goldberg (§V): identify a convex polygon from
//! a known finite set Γ (up to rotation and translation) with at most 2n + 2 probes.

use super::kit::{circle_circle, dir, outer_tangent, rot90, rot_cw};
use super::{Disk, ProbeOptions, ProbeOracle, ProbeRecord, ProbingError};
use crate::geometry::{cross, Containment, ConvexPolygon, Point, Polygon, Pose, Vector};
use std::f64::consts::{FRAC_PI_2, PI};

/// The result of [`identify`].
#[derive(Clone, Debug)]
pub struct Identification {
    /// Index of the identified member of Γ (the first, if several members are congruent).
    pub index: usize,
    /// Whether the match needed the member's mirror image (only with `reflections`).
    pub reflected: bool,
    /// The pose mapping the member's own vertices to the world (for a reflected match: the
    /// member's vertices with x negated, then this pose).
    pub pose: Pose,
    /// The identified polygon's vertices in the world, counterclockwise.
    pub vertices: Vec<Point>,
    /// Every probe, in order.
    pub probes: Vec<ProbeRecord>,
    /// The paper's bound 2n + 2 (Theorem V.5) for the identified member's n.
    pub bound: f64,
    /// Every member (index, reflected) still consistent with the readings (congruent ones).
    pub consistent: Vec<(usize, bool)>,
}

impl Identification {
    /// Number of probes used.
    pub fn count(&self) -> usize {
        self.probes.len()
    }
}

/// A member of Γ as the walk sees it: vertices in clockwise order, edge lengths and exterior
/// angles. `len[i]` is |w_i w_{i+1}|, `ext[i]` the exterior angle at w_i (turning clockwise).
#[derive(Clone, Debug)]
struct Member {
    index: usize,
    reflected: bool,
    /// Own-frame vertices, clockwise.
    w: Vec<Point>,
    len: Vec<f64>,
    ext: Vec<f64>,
}

impl Member {
    fn new(index: usize, reflected: bool, poly: &ConvexPolygon) -> Member {
        let mut w: Vec<Point> = poly.vertices().to_vec();
        if reflected {
            for p in &mut w {
                p.x = -p.x;
            }
        } else {
            w.reverse();
        }
        // `w` is now clockwise in both cases (a reflection turns counterclockwise into clockwise).
        let n = w.len();
        let len = (0..n).map(|i| (w[(i + 1) % n] - w[i]).norm()).collect();
        let ext = (0..n)
            .map(|i| {
                let a = w[i] - w[(i + n - 1) % n];
                let b = w[(i + 1) % n] - w[i];
                // Clockwise turn from a to b, in (0, π).
                (-cross(&a, &b)).atan2(a.dot(&b))
            })
            .collect();
        Member {
            index,
            reflected,
            w,
            len,
            ext,
        }
    }
}

/// Identifies which member of `known` (convex polygons in their own frames) lies, at an unknown
/// pose, strictly inside `disk`: Algorithm 2 of Adler, Panahi, van der Stappen & Goldberg (§V),
/// with at most 2n + 2 probes (Theorem V.5).
///
/// - Lemma V.3: two probes on ∂D closer than d = min(e_min, r₀ sin((π − ψ_max)/2)) (Lemma V.1:
///   their disks touch one edge, one vertex, or an edge and its endpoint), a third at the
///   tangency of their common tangent L₀,₁ on the larger disk; a zero reading confirms the first
///   edge (3 probes), otherwise one more probe confirms an edge and its endpoint (4 probes).
/// - Lemma V.4: one probe from the intersection of the regions from which every candidate next
///   vertex is the nearest point gives that vertex.
/// - Theorem V.5: one probe near the current vertex, beyond the extension of the current edge by
///   less than e_min, is tangent to the next edge.
///
/// Every member, placed with each of its vertices at the first vertex found and the first edge
/// along the confirmed line, predicts every reading exactly; hypotheses whose prediction misses
/// a reading are dropped, and the run stops as soon as all that remain are the same polygon at
/// the same pose. (Measuring edge lengths and angles from the readings instead, as the lemmas
/// read, compounds the errors along the walk: a vertex off by e tilts the next edge by about
/// e/δ.) Where Lemma V.3 leaves both tangents from a vertex possible, both are placed.
///
/// Decision (where the paper's Theorem V.5 is wrong): at an acute vertex (exterior angle above
/// π/2) a probe on the extension of the current edge is nearest to the vertex itself, not to the
/// next edge. We turn the probe direction clockwise by ψ chosen so that every candidate exterior
/// angle φ satisfies φ − π/2 < ψ < φ; when no such ψ exists (candidates spanning more than π/2)
/// a reading that hits the vertex costs one more probe. With tolerances widened for noise
/// (`Tolerances::for_noise`), the answer is confirmed before it is returned by one probe off
/// each of its vertices (n more, so noisy runs can exceed 2n + 2); a member that does not then
/// fit every reading is dropped. Reflections: with `reflections` the set
/// is augmented by the members' mirror images (§V, Remark).
///
/// ```
/// use tabletop::geometry::{pt, ConvexPolygon, Polygon, Pose};
/// use tabletop::sensing::probing::{identify, Disk, PolygonOracle, ProbeOptions};
/// let tri = ConvexPolygon::new(vec![pt(0.0, 0.0), pt(2.0, 0.0), pt(0.0, 1.0)]).unwrap();
/// let sq = ConvexPolygon::new(vec![pt(0.0, 0.0), pt(1.0, 0.0), pt(1.0, 1.0), pt(0.0, 1.0)]).unwrap();
/// let placed: Polygon = sq.transformed(&Pose::new(0.3, -0.2, 0.7)).polygon().clone();
/// let mut oracle = PolygonOracle::new(placed);
/// let id = identify(&mut oracle, Disk::new(pt(0.3, 0.3), 3.0).unwrap(), &[tri, sq], false,
///                   &ProbeOptions::default()).unwrap();
/// assert_eq!(id.index, 1);
/// assert!(id.count() as f64 <= id.bound);
/// ```
pub fn identify(
    oracle: &mut dyn ProbeOracle,
    disk: Disk,
    known: &[ConvexPolygon],
    reflections: bool,
    opts: &ProbeOptions,
) -> Result<Identification, ProbingError> {
    let disk = Disk::new(disk.center, disk.radius)?;
    if known.is_empty() {
        return Err(ProbingError::BadKnownSet("Γ is empty".into()));
    }
    let mut members = Vec::new();
    for (i, p) in known.iter().enumerate() {
        members.push(Member::new(i, false, p));
        if reflections {
            members.push(Member::new(i, true, p));
        }
    }
    let e_min = members
        .iter()
        .flat_map(|m| m.len.iter().copied())
        .fold(f64::INFINITY, f64::min);
    let e_max = members
        .iter()
        .flat_map(|m| m.len.iter().copied())
        .fold(0.0, f64::max);
    // ψ_max: the largest interior angle; φ = π − ψ is the exterior angle.
    let ext_min = members
        .iter()
        .flat_map(|m| m.ext.iter().copied())
        .fold(f64::INFINITY, f64::min);
    let psi_max = PI - ext_min;
    let tol = opts.tolerances.scaled(disk.radius);
    let mut w = Walker {
        oracle,
        probes: Vec::new(),
        budget: opts.max_probes,
        tol_match: (1e3 * tol.point).max(1e-9 * e_max),
    };
    // Lemma V.3: the first edge (a line, a point on it, its outward normal) and maybe a vertex.
    let starts = first_edge(&mut w, disk, e_min, psi_max, opts.start_angle)?;
    // Every hypothesis places its member: its vertex j at v_1, the edge into it along d. From
    // here on each reading is checked against each placed member's own distance (not against
    // edge lengths and angles measured from the readings, whose errors would compound along the
    // walk: a vertex off by e tilts the next edge by e/δ). Where Lemma V.3 leaves two tangents,
    // both are placed and the readings decide.
    let mut placed: Vec<Placed> = Vec::new();
    let mut shared: Option<FirstVertexProbe> = None;
    for start in &starts {
        // Orient: walking clockwise, P is on the right of d and the outward normal on the left.
        let d = rot_cw(start.normal);
        // v_1: known already (the vertex found is the clockwise end), else one probe (Lemma
        // V.4; candidates v_1 = base + s·d, s ∈ [0, e_max]).
        match start.vertex {
            Some(v) if (start.point - v).dot(&d) <= 0.0 => {
                for (mi, mm) in members.iter().enumerate() {
                    for j in 0..mm.w.len() {
                        placed.extend(Placed::new(mm, mi, j, v, d));
                    }
                }
            }
            found => {
                let base = found.unwrap_or(start.point);
                let phis: Vec<f64> = members.iter().flat_map(|m| m.ext.iter().copied()).collect();
                // With v_n known each member's v_1 is v_n + its edge's length along d: the probe
                // only tells members apart, and is taken once for all starts.
                let probe = match (found, &shared) {
                    (Some(_), Some(p)) => FirstVertexProbe {
                        s_vertex: 0.0,
                        ..*p
                    },
                    _ => vertex_probe(&mut w, base, d, e_max, &phis, e_min)?,
                };
                if found.is_some() {
                    shared = Some(FirstVertexProbe { ..probe });
                }
                let mut here = Vec::new();
                for (mi, mm) in members.iter().enumerate() {
                    let n = mm.w.len();
                    for j in 0..n {
                        // The edge into w_j is the first edge: v_1 lies `len` beyond the
                        // vertex found behind, or within `len` of the point found on it.
                        let len = mm.len[(j + n - 1) % n];
                        let ss = if found.is_some() {
                            vec![len]
                        } else {
                            probe.positions(len, |s| Placed::new(mm, mi, j, base + s * d, d))
                        };
                        for s in ss {
                            if let Some(p) = Placed::new(mm, mi, j, base + s * d, d) {
                                here.push(((s - probe.s_vertex).abs(), p));
                            }
                        }
                    }
                }
                // Hypotheses that see v_1 itself from the probe (the paper's case, and most of
                // them) first: the walk's probes are aimed at the first hypothesis.
                here.sort_by(|a, b| a.0.total_cmp(&b.0));
                placed.extend(here.into_iter().map(|(_, p)| p));
            }
        }
    }
    // With noisy readings (tolerances widened past the exact ones) every survivor is re-posed
    // to fit all readings and kept only within half a point tolerance (4ε for
    // `Tolerances::for_noise`): the match tolerance, 1e3 point tolerances, is what lets P survive
    // its first edge's error, and would let other members survive with it.
    let noisy = opts.tolerances.point > super::Tolerances::default().point;
    let (fit_tol, refit_tol) = if noisy {
        (0.5 * tol.point, 0.5 * tol.point)
    } else {
        (w.tol_match, REFIT_FIT * disk.radius)
    };
    // Hypotheses are checked against the readings since `from`; one that misses them by less
    // than REFIT_MISS is re-posed to fit every reading so far before it is given up.
    let filter = |placed: &mut Vec<Placed>, probes: &[ProbeRecord], from: usize| {
        let kept: Vec<Placed> = std::mem::take(placed)
            .into_iter()
            .filter_map(|p| {
                let miss = p.misfit(&probes[from..]);
                if miss <= fit_tol {
                    Some(p)
                } else if miss <= REFIT_MISS * disk.radius {
                    p.refit(&members[p.m], probes, disk.radius, refit_tol)
                } else {
                    None
                }
            })
            .collect();
        *placed = kept;
    };
    filter(&mut placed, &w.probes, 0);
    let mut k = 0usize;
    let mut confirmed = false;
    loop {
        if placed.is_empty() {
            return Err(ProbingError::NotIdentified {
                probes: w.probes.len(),
                what: "the readings match no member of the known set".into(),
            });
        }
        // Identified when every consistent hypothesis is the same polygon at the same place.
        let p0 = &placed[0];
        let agreed = placed.iter().all(|p| p.same_as(p0, 1e3 * fit_tol));
        if agreed && noisy && !confirmed {
            // With noise the readings so far may fit a member that is not P as well as P
            // itself (which may have been dropped). One probe off each vertex of the answer,
            // along its outward bisector, e_min/4 out: P, if it is another member or elsewhere,
            // reads differently at one of them, or the probe lands inside it.
            confirmed = true;
            let seen = w.probes.len();
            let pts: Vec<Point> = (0..p0.world.len())
                .map(|k| {
                    let (a, v, b) = (
                        p0.vertex(k + p0.world.len() - 1),
                        p0.vertex(k),
                        p0.vertex(k + 1),
                    );
                    let n = rot90((v - a).normalize()) + rot90((b - v).normalize());
                    v + 0.25 * e_min * n.normalize()
                })
                .collect();
            for x in pts {
                w.read(x).map_err(|e| match e {
                    ProbingError::ProbeInside { .. } => ProbingError::NotIdentified {
                        probes: w.probes.len(),
                        what: "a probe confirming the answer landed inside the part".into(),
                    },
                    e => e,
                })?;
            }
            filter(&mut placed, &w.probes, seen);
            continue;
        }
        if agreed {
            let mm = &members[p0.m];
            let mut consistent: Vec<(usize, bool)> = placed
                .iter()
                .map(|p| (members[p.m].index, members[p.m].reflected))
                .collect();
            consistent.sort_unstable();
            consistent.dedup();
            let n = mm.w.len();
            let mut world = p0.world.clone();
            world.reverse();
            return Ok(Identification {
                index: mm.index,
                reflected: mm.reflected,
                pose: p0.pose,
                vertices: world,
                probes: std::mem::take(&mut w.probes),
                bound: 2.0 * n as f64 + 2.0,
                consistent,
            });
        }
        if k > members.iter().map(|m| m.w.len()).max().unwrap_or(0) {
            return Err(ProbingError::NotIdentified {
                probes: w.probes.len(),
                what: "the walk went round without telling the consistent members apart".into(),
            });
        }
        // Next edge at the current vertex (Theorem V.5), then its far vertex (Lemma V.4), aimed
        // at the first hypothesis for which the probe lies outside every surviving one: where
        // the survivors do not agree on the vertex (placed from Lemma V.4's reading on their
        // own), a probe aimed at one of them can lie inside another, which may be P.
        let phis: Vec<f64> = placed.iter().map(|p| p.ext(&members, k)).collect();
        let seen = w.probes.len();
        let known = |x: Point| agreed_reading(&placed, x, fit_tol);
        let mut aimed = false;
        for pp in &placed {
            let v = pp.vertex(k);
            let cur_d = (v - pp.vertex(k + pp.world.len() - 1)).normalize();
            let safe = |x: Point| outside_all(&placed, x);
            if next_edge_probe(&mut w, v, cur_d, &phis, e_min, &safe, &known)? {
                aimed = true;
                break;
            }
        }
        if !aimed {
            // No such hypothesis: a probe outside all of them that tells them apart, if there
            // is one, and the walk resumes at the same vertex; else the first is aimed at.
            if let Some(x) = separating_probe(&placed, k, 0.25 * e_min, fit_tol) {
                w.read(x)?;
                filter(&mut placed, &w.probes, seen);
                continue;
            }
            let pp = &placed[0];
            let v = pp.vertex(k);
            let cur_d = (v - pp.vertex(k + pp.world.len() - 1)).normalize();
            next_edge_probe(&mut w, v, cur_d, &phis, e_min, &|_| true, &known)?;
        }
        filter(&mut placed, &w.probes, seen);
        if placed.is_empty() {
            continue;
        }
        let lens: Vec<f64> = placed.iter().map(|p| p.len(&members, k)).collect();
        let nexts: Vec<f64> = placed.iter().map(|p| p.ext(&members, k + 1)).collect();
        let seen = w.probes.len();
        let aim = |pp: &Placed| {
            let v = pp.vertex(k);
            vertex_probe_point(v, (pp.vertex(k + 1) - v).normalize(), &lens, &nexts, e_min)
        };
        let x = placed
            .iter()
            .map(aim)
            .find(|&x| outside_all(&placed, x))
            .unwrap_or_else(|| aim(&placed[0]));
        if agreed_reading(&placed, x, fit_tol).is_none() {
            w.read(x)?;
        }
        filter(&mut placed, &w.probes, seen);
        k += 1;
    }
}

/// A hypothesis placed in the world: member `m` with its vertex `j0` at v_1.
#[derive(Clone, Debug)]
struct Placed {
    m: usize,
    j0: usize,
    pose: Pose,
    /// The placed vertices in walk (clockwise) order, from v_1.
    world: Vec<Point>,
    /// The same polygon, for its readings.
    shape: Polygon,
}

impl Placed {
    /// `None` if rounding made the placed polygon degenerate.
    fn new(mm: &Member, m: usize, j0: usize, v1: Point, d: Vector) -> Option<Placed> {
        let n = mm.w.len();
        let a = mm.w[j0] - mm.w[(j0 + n - 1) % n];
        let theta = d.y.atan2(d.x) - a.y.atan2(a.x);
        let rot = Pose::new(0.0, 0.0, theta);
        let t = v1 - rot.apply(&mm.w[j0]);
        Placed::at(mm, m, j0, Pose::new(t.x, t.y, theta))
    }

    /// Member `m` at `pose`, walked from its vertex `j0`.
    fn at(mm: &Member, m: usize, j0: usize, pose: Pose) -> Option<Placed> {
        let n = mm.w.len();
        let world: Vec<Point> = (0..n).map(|i| pose.apply(&mm.w[(j0 + i) % n])).collect();
        let shape = Polygon::new(world.clone()).ok()?;
        Some(Placed {
            m,
            j0,
            pose,
            world,
            shape,
        })
    }

    /// The largest difference between a reading and this hypothesis's prediction.
    fn misfit(&self, probes: &[ProbeRecord]) -> f64 {
        probes
            .iter()
            .map(|pr| (self.reading(pr.point) - pr.reading).abs())
            .fold(0.0, f64::max)
    }

    /// The same member re-posed to fit every reading (Gauss-Newton on the pose, numerical
    /// derivatives), if it then fits all to `tol`. See [`REFIT_MISS`]. The derivative steps are
    /// small (1e-9 of the disk's radius and 1e-9 rad): a probe that read nearly zero sits next
    /// to a vertex, where the distance's gradient jumps, and wider steps straddling the jump
    /// left P's own fit stuck at 1e-8 (seed 12, set 776).
    fn refit(&self, mm: &Member, probes: &[ProbeRecord], scale: f64, tol: f64) -> Option<Placed> {
        let mut cur = self.clone();
        for _ in 0..40 {
            if cur.misfit(probes) <= tol {
                return Some(cur);
            }
            // Signed distances: a reading near zero sits on the kink of the unsigned one.
            let res: Vec<f64> = probes
                .iter()
                .map(|pr| cur.signed(pr.point) - pr.reading)
                .collect();
            let (h_t, h_a) = (1e-9 * scale, 1e-9);
            let p0 = cur.pose;
            let mut jac = vec![[0.0; 3]; probes.len()];
            for (c, h) in [h_t, h_t, h_a].into_iter().enumerate() {
                let shift = |sgn: f64| {
                    let mut q = [p0.x, p0.y, p0.theta];
                    q[c] += sgn * h;
                    Placed::at(mm, cur.m, cur.j0, Pose::new(q[0], q[1], q[2]))
                };
                let (plus, minus) = (shift(1.0)?, shift(-1.0)?);
                for (i, pr) in probes.iter().enumerate() {
                    jac[i][c] = (plus.signed(pr.point) - minus.signed(pr.point)) / (2.0 * h);
                }
            }
            let mut jtj = nalgebra::Matrix3::<f64>::zeros();
            let mut jtr = nalgebra::Vector3::<f64>::zeros();
            for (row, r) in jac.iter().zip(&res) {
                let g = nalgebra::Vector3::new(row[0], row[1], row[2]);
                jtj += g * g.transpose();
                jtr += g * *r;
            }
            let damp = 1e-12 * jtj.trace().max(1e-300);
            let step = (jtj + nalgebra::Matrix3::identity() * damp).try_inverse()? * jtr;
            cur = Placed::at(
                mm,
                cur.m,
                cur.j0,
                Pose::new(p0.x - step[0], p0.y - step[1], p0.theta - step[2]),
            )?;
        }
        (cur.misfit(probes) <= tol).then_some(cur)
    }

    fn vertex(&self, k: usize) -> Point {
        self.world[k % self.world.len()]
    }

    /// Exterior angle at walk vertex k.
    fn ext(&self, members: &[Member], k: usize) -> f64 {
        let mm = &members[self.m];
        mm.ext[(self.j0 + k) % mm.w.len()]
    }

    /// Length of the edge from walk vertex k.
    fn len(&self, members: &[Member], k: usize) -> f64 {
        let mm = &members[self.m];
        mm.len[(self.j0 + k) % mm.w.len()]
    }

    /// What a probe at x would read if this were the polygon: the distance to its boundary,
    /// −1 strictly inside.
    fn reading(&self, x: Point) -> f64 {
        if self.shape.containment(&x) == Containment::Inside {
            -1.0
        } else {
            self.shape.boundary_distance(&x)
        }
    }

    /// The distance from `x` to the boundary, negative inside.
    fn signed(&self, x: Point) -> f64 {
        let d = self.shape.boundary_distance(&x);
        if self.shape.containment(&x) == Containment::Inside {
            -d
        } else {
            d
        }
    }

    /// The same polygon at the same place: every vertex of one within `tol` of one of the other.
    fn same_as(&self, other: &Placed, tol: f64) -> bool {
        self.world.len() == other.world.len()
            && self
                .world
                .iter()
                .all(|p| other.world.iter().any(|q| (p - q).norm() <= tol))
    }
}

fn rotate(v: Vector, a: f64) -> Vector {
    let (s, c) = a.sin_cos();
    Vector::new(c * v.x - s * v.y, s * v.x + c * v.y)
}

struct Walker<'o> {
    oracle: &'o mut dyn ProbeOracle,
    probes: Vec<ProbeRecord>,
    budget: usize,
    tol_match: f64,
}

impl Walker<'_> {
    fn read(&mut self, x: Point) -> Result<f64, ProbingError> {
        if self.probes.len() >= self.budget {
            return Err(ProbingError::BudgetExceeded {
                budget: self.budget,
            });
        }
        let index = self.probes.len();
        let f = self.oracle.probe(x);
        self.probes.push(ProbeRecord {
            index,
            point: x,
            reading: f,
        });
        if f == -1.0 {
            return Err(ProbingError::ProbeInside { index, point: x });
        }
        if !(f.is_finite() && f >= 0.0) {
            return Err(ProbingError::BadReading {
                index,
                point: x,
                reading: f,
            });
        }
        Ok(f)
    }
}

/// What Lemma V.3 found.
struct Start {
    /// A point of P on the first edge's line.
    point: Point,
    /// The line's outward unit normal (away from P).
    normal: Vector,
    /// An endpoint of the edge, if confirmed.
    vertex: Option<Point>,
}

/// Lemma V.3.
fn first_edge(
    w: &mut Walker,
    disk: Disk,
    e_min: f64,
    psi_max: f64,
    start_angle: f64,
) -> Result<Vec<Start>, ProbingError> {
    let (dc, rd) = (disk.center, disk.radius);
    let x0 = dc + rd * dir(start_angle);
    let r0 = w.read(x0)?;
    if r0 <= 0.0 {
        return Err(ProbingError::NotInsideDisk {
            point: x0,
            reading: r0,
        });
    }
    let d = e_min.min(r0 * ((PI - psi_max) / 2.0).sin());
    // x1 on ∂D at chord 0.9·d from x0.
    let step = 2.0 * ((0.45 * d / rd).min(1.0)).asin();
    let x1 = dc + rd * dir(start_angle + step);
    let r1 = w.read(x1)?;
    if r1 <= 0.0 {
        return Err(ProbingError::NotInsideDisk {
            point: x1,
            reading: r1,
        });
    }
    // L_{0,1}: the outer tangent on P's side (towards D's centre).
    let cands: Vec<_> = [true, false]
        .iter()
        .filter_map(|&l| outer_tangent(x0, r0, x1, r1, l))
        .collect();
    let t = cands
        .iter()
        .min_by(|a, b| {
            let da = ((a.t1 + a.t2.coords) / 2.0 - dc).norm();
            let db = ((b.t1 + b.t2.coords) / 2.0 - dc).norm();
            da.total_cmp(&db)
        })
        .copied()
        .ok_or_else(|| ProbingError::NotIdentified {
            probes: w.probes.len(),
            what: "the first two probe disks have no common tangent".into(),
        })?;
    let (xb, rb, tb) = if r1 >= r0 {
        (x1, r1, t.t2)
    } else {
        (x0, r0, t.t1)
    };
    // p_{0,1}: the intersection of the two circles on P's side.
    let p01 = circle_circle(x0, r0, x1, r1, 1e-12 * rd)
        .into_iter()
        .min_by(|a, b| (a - dc).norm().total_cmp(&(b - dc).norm()));
    // Every probe on a probe disk's circle is pushed into that disk (which holds no point of P):
    // a point computed on ∂P would otherwise round into P half the time and read −1.
    let nudge = 1e-11 * rd;
    let x2 = tb;
    let r2 = w.read(x2 + nudge * (xb - tb).normalize())?;
    let zero = 3e-11 * rd;
    let out = |q: Point, from: Point| (from - q).normalize();
    if r2 <= zero {
        // (a): L_{0,1} is the first edge.
        return Ok(vec![Start {
            point: x2,
            normal: out(x2, xb),
            vertex: None,
        }]);
    }
    let Some(p01) = p01 else {
        return Err(ProbingError::NotIdentified {
            probes: w.probes.len(),
            what: "the first two probe disks do not meet (is the polygon inside the disk?)".into(),
        });
    };
    let cone = [out(p01, x0), out(p01, x1), out(p01, x2)];
    if (r2 - (x2 - p01).norm()).abs() <= 1e3 * zero {
        // (b): p_{0,1} is a vertex; one probe near it on the far side of its normal cone.
        return edge_at_vertex(w, p01, &cone, e_min);
    }
    // (c): probe p_{0,1}.
    let x3 = p01;
    let r3 = w.read(x3 + nudge * (((x0.coords + x1.coords) / 2.0 - x3.coords).normalize()))?;
    if r3 <= zero {
        // The vertex p_{0,1}; C_2 touches one of its edges: the tangent from p_{0,1} to C_2.
        return tangent_edge(p01, x2, r2, &cone);
    }
    // C_3 is tangent to L_{1,2}, the paper says, which is then the first edge, and its
    // intersection with C_0 its endpoint. Decision: that does not always hold. With C_0 and C_1
    // touching a vertex v and an edge e at v (Lemma V.1), C_2 touches the other edge at v and
    // C_3 touches e, so the edge is the tangent of C_3 and whichever of C_0, C_1 touches e; the
    // tangent of the larger disk and C_2 passes near v but along neither edge (9 of the 35 runs
    // through this case in the 1000-set test named no member). Every line tangent to two of
    // the four disks, with an endpoint on a third, is kept if the edge it implies (from the
    // endpoint through both points of tangency) enters none of the disks; the readings that
    // follow decide between those kept.
    let disks = [(x0, r0), (x1, r1), (x2, r2), (x3, r3)];
    let starts = edges_from_disks(&disks, 1e-9 * rd);
    if !starts.is_empty() {
        return Ok(starts);
    }
    let l12 = [true, false]
        .iter()
        .filter_map(|&l| outer_tangent(xb, rb, x2, r2, l))
        .min_by(|a, b| {
            let da = (a.t2 - x3).norm();
            let db = (b.t2 - x3).norm();
            da.total_cmp(&db)
        })
        .ok_or_else(|| ProbingError::NotIdentified {
            probes: w.probes.len(),
            what: "no common tangent of the second and third probe disks".into(),
        })?;
    Ok(vec![Start {
        point: l12.t2,
        normal: out(l12.t2, x2),
        vertex: None,
    }])
}

/// Candidate first edges from probe disks (centre, radius): for every pair of disks, each
/// common outer tangent line, with each point where it crosses the circle of a third disk as
/// the edge's endpoint v. Kept when both points of tangency lie on the same side of v and the
/// segment from v to the farther one (which would be part of ∂P) enters no disk by more than
/// `tol`.
fn edges_from_disks(disks: &[(Point, f64)], tol: f64) -> Vec<Start> {
    let mut out: Vec<Start> = Vec::new();
    for i in 0..disks.len() {
        for j in i + 1..disks.len() {
            let ((ca, ra), (cb, rb)) = (disks[i], disks[j]);
            for left in [true, false] {
                let Some(t) = outer_tangent(ca, ra, cb, rb, left) else {
                    continue;
                };
                let along = t.t2 - t.t1;
                if along.norm() <= tol {
                    continue;
                }
                let u = along.normalize();
                let normal = if ra > 0.0 {
                    (ca - t.t1).normalize()
                } else {
                    (cb - t.t2).normalize()
                };
                for (k, &(ce, re)) in disks.iter().enumerate() {
                    if k == i || k == j {
                        continue;
                    }
                    // |t1 + s·u − ce| = re, the larger s first.
                    let Some([s_lo, s_hi]) = super::reconstruct::line_circle(t.t1, u, ce, re)
                    else {
                        continue;
                    };
                    for s in [s_hi, s_lo] {
                        let v = t.t1 + s * u;
                        let (sa, sb) = ((t.t1 - v).dot(&u), (t.t2 - v).dot(&u));
                        if sa * sb <= 0.0 {
                            continue;
                        }
                        let far = if sa.abs() > sb.abs() { t.t1 } else { t.t2 };
                        let clear = disks.iter().all(|&(c, r)| {
                            crate::geometry::point_segment_distance(&c, &v, &far) >= r - tol
                        });
                        let near = if sa.abs() > sb.abs() { t.t2 } else { t.t1 };
                        let dup = out.iter().any(|s| {
                            s.vertex.is_some_and(|w| (w - v).norm() <= 1e3 * tol)
                                && s.normal.dot(&normal) >= 1.0 - 1e-12
                        });
                        if clear && !dup {
                            out.push(Start {
                                point: near,
                                normal,
                                vertex: Some(v),
                            });
                        }
                    }
                }
            }
        }
    }
    out
}

/// The edges through a confirmed vertex `v` tangent to the probe disk (c, r), as starts with
/// `v` for their vertex: both tangents from `v`, the one along which the probe disks through
/// `v` (normals `cone`) are least entered first.
fn tangent_edge(v: Point, c: Point, r: f64, cone: &[Vector]) -> Result<Vec<Start>, ProbingError> {
    let dv = c - v;
    let dist = dv.norm();
    if dist <= r {
        return Err(ProbingError::NotIdentified {
            probes: 0,
            what: "a vertex lies inside a probe disk".into(),
        });
    }
    let a = (r / dist).asin();
    let base = dv / dist;
    let mut both: Vec<(f64, Point, Vector)> = Vec::new();
    for sgn in [1.0, -1.0] {
        let u = rotate(base, sgn * a);
        let tp = v + u * (dist * a.cos());
        // Along the edge from v, P must not enter the disks that pass through v.
        let bad = cone
            .iter()
            .map(|n| u.dot(n))
            .fold(f64::NEG_INFINITY, f64::max);
        let normal = (c - tp).normalize();
        both.push((bad, tp, normal));
    }
    // Both tangents can pass the test; the readings that follow tell them apart.
    both.sort_by(|a, b| a.0.total_cmp(&b.0));
    Ok(both
        .into_iter()
        .map(|(_, point, normal)| Start {
            point,
            normal,
            vertex: Some(v),
        })
        .collect())
}

/// Case (b) of Lemma V.3: a vertex `v` whose normal cone holds `cone`: one probe at distance
/// e_min/2 from `v`, a quarter turn beyond the cone's extreme normal, touches an incident edge.
fn edge_at_vertex(
    w: &mut Walker,
    v: Point,
    cone: &[Vector],
    e_min: f64,
) -> Result<Vec<Start>, ProbingError> {
    // The extreme pair of normals.
    let mut cone: Vec<Vector> = cone.to_vec();
    for _ in 0..4 {
        // nb: the counterclockwise end of the pair (na, nb) with the largest cross(na, nb).
        let (mut ib, mut best) = (0, -2.0);
        for i in 0..cone.len() {
            for j in 0..cone.len() {
                let c = cross(&cone[i], &cone[j]);
                if c > best {
                    best = c;
                    ib = j;
                }
            }
        }
        // Rotate nb a quarter turn away from na (counterclockwise, since cross(na, nb) > 0).
        let nb = cone[ib];
        let wdir = rot90(nb);
        let delta = 0.5 * e_min;
        let x = v + delta * wdir;
        let r = w.read(x)?;
        if r <= 1e-12 * delta {
            return Ok(vec![Start {
                point: x,
                normal: nb,
                vertex: Some(v),
            }]);
        }
        if (r - delta).abs() <= 1e-9 * delta {
            // Still in the vertex's cone: widen it and try again.
            cone.push((x - v).normalize());
            continue;
        }
        return tangent_edge(v, x, r, &cone);
    }
    Err(ProbingError::NotIdentified {
        probes: w.probes.len(),
        what: "could not find an edge at the first vertex".into(),
    })
}

/// A hypothesis that misses the readings by less than this (× the disk's radius) is re-posed
/// to fit all of them before it is dropped.
///
/// Decision: every hypothesis is placed from the first edge's line, and Lemma V.1's step d
/// shrinks with the flattest vertex of Γ (r₀·sin((π − ψ_max)/2)): with a vertex turning by
/// 3e-4 rad anywhere in Γ the first two probes are 7e-5 apart, their common tangent is known
/// only to about 1e-5 rad, and a reading 10 away misses the true member by 1e-4. Re-posing
/// it to all readings (Gauss-Newton on its pose) recovers it; a member that is not P does
/// not fit them all however it is posed.
const REFIT_MISS: f64 = 1e-3;

/// How closely (× the disk's radius) a re-posed hypothesis must fit every reading: far tighter
/// than an unmoved one must, since a wrong member posed freely can fit a few readings to 1e-7
/// (seen with five), while P's readings are exact and P re-posed fits them to rounding.
const REFIT_FIT: f64 = 1e-10;

/// Exterior angles below this are treated as this one when Lemma V.4's probe for v_1 is placed.
///
/// Decision: the lemma puts the probe λ = e_max·cot(φ_min) out from the first edge's line, so
/// that every candidate v_1 is the nearest point of P for every candidate exterior angle φ.
/// With a vertex turning by 3e-4 rad anywhere in Γ, λ is about 3000·e_max, and the line's
/// rounding (about 1e-8 rad) moves v_1 by 1e-5 to 1e-3 along the edge. With φ clipped at 0.2 rad
/// (λ ≤ 5·e_max + e_min/4) the members whose v_1 would see the probe past its cone, nearer
/// their next edge or beyond, are placed from the reading on their own (see
/// [`FirstVertexProbe::positions`]), and the readings after it decide between them.
const V1_PHI_CLIP: f64 = 0.2;

/// Lemma V.4's probe for v_1 = base + s·d, s ∈ [0, s_hi], with its reading.
#[derive(Clone, Copy)]
struct FirstVertexProbe {
    x: Point,
    reading: f64,
    /// Where v_1 is for every member that sees it from `x` (the paper's case).
    s_vertex: f64,
}

impl FirstVertexProbe {
    /// Every s in [0, len] at which `place(s)` (a member with v_1 = base + s·d) reads what
    /// the probe read. The distance from a fixed point to a convex polygon translated by s·d is
    /// convex in s, so there are at most two: the minimum is found by a golden-section search,
    /// and each side is bisected.
    fn positions(&self, len: f64, place: impl Fn(f64) -> Option<Placed>) -> Vec<f64> {
        let g = |s: f64| place(s).map_or(f64::NAN, |p| p.reading(self.x) - self.reading);
        let Some(s_min) = crate::geometry::golden_section_min(g, 0.0, len, 80) else {
            return Vec::new();
        };
        let g_min = g(s_min);
        let mut out = Vec::new();
        if !g_min.is_finite() {
            return out;
        }
        if g_min >= 0.0 {
            // Touches the reading only at its minimum (or not at all; the filter decides).
            out.push(s_min);
            return out;
        }
        for (lo, hi) in [(0.0, s_min), (s_min, len)] {
            let (glo, ghi) = (g(lo), g(hi));
            if !(glo.is_finite() && ghi.is_finite()) || (glo > 0.0) == (ghi > 0.0) {
                continue;
            }
            let (mut l, mut h) = (lo, hi);
            for _ in 0..200 {
                let mid = 0.5 * (l + h);
                if mid <= l || mid >= h {
                    break;
                }
                if (g(mid) > 0.0) == (glo > 0.0) {
                    l = mid;
                } else {
                    h = mid;
                }
            }
            out.push(0.5 * (l + h));
        }
        out
    }
}

/// Lemma V.4 with a continuous range: v_1 = base + s·d for an unknown s ∈ [0, s_hi]; `phis`
/// are the candidate exterior angles at v_1 (clipped at [`V1_PHI_CLIP`]).
fn vertex_probe(
    w: &mut Walker,
    base: Point,
    d: Vector,
    s_hi: f64,
    phis: &[f64],
    e_min: f64,
) -> Result<FirstVertexProbe, ProbingError> {
    let cot = phis
        .iter()
        .map(|&p| {
            if p < FRAC_PI_2 {
                1.0 / p.max(V1_PHI_CLIP).tan()
            } else {
                0.0
            }
        })
        .fold(0.0, f64::max);
    let lam = s_hi * cot + 0.25 * e_min;
    let m = rot90(d);
    let x = base + s_hi * d + lam * m;
    let r = w.read(x)?;
    let q = (r * r - lam * lam).max(0.0).sqrt();
    Ok(FirstVertexProbe {
        x,
        reading: r,
        s_vertex: s_hi - q,
    })
}

/// The reading every hypothesis predicts at `x`, if they agree to `tol`. Such a probe is not
/// taken: whichever of them is P, its reading is already known and tells none apart.
fn agreed_reading(placed: &[Placed], x: Point, tol: f64) -> Option<f64> {
    let r0 = placed.first()?.reading(x);
    placed[1..]
        .iter()
        .all(|p| (p.reading(x) - r0).abs() <= tol)
        .then_some(r0)
}

/// A point outside every hypothesis whose predicted readings differ the most between them
/// (by more than `tol`), among points `h` out from each hypothesis's walk vertex k along the
/// normals of its two edges there and their bisector.
fn separating_probe(placed: &[Placed], k: usize, h: f64, tol: f64) -> Option<Point> {
    let mut best: Option<(f64, Point)> = None;
    for p in placed {
        let n = p.world.len();
        let (a, v, b) = (p.vertex(k + n - 1), p.vertex(k), p.vertex(k + 1));
        // Outward normals of the edges into and out of v (the walk is clockwise).
        let n1 = rot90((v - a).normalize());
        let n2 = rot90((b - v).normalize());
        for u in [n1, n2, (n1 + n2).normalize()] {
            let x = v + h * u;
            if !outside_all(placed, x) {
                continue;
            }
            let rs = placed.iter().map(|q| q.reading(x));
            let (lo, hi) = rs.fold((f64::INFINITY, f64::NEG_INFINITY), |(l, h), r| {
                (l.min(r), h.max(r))
            });
            if hi - lo > tol && best.is_none_or(|(s, _)| hi - lo > s) {
                best = Some((hi - lo, x));
            }
        }
    }
    best.map(|(_, x)| x)
}

/// Whether `x` lies outside (or on the boundary of) every hypothesis.
fn outside_all(placed: &[Placed], x: Point) -> bool {
    placed.iter().all(|p| p.reading(x) >= 0.0)
}

/// Lemma V.4 with finitely many candidates (lengths `lens`, next exterior angles `nexts`): the
/// point from which every candidate next vertex is the nearest point of P. Its reading is
/// judged by the caller, against each hypothesis.
fn vertex_probe_point(base: Point, d: Vector, lens: &[f64], nexts: &[f64], e_min: f64) -> Point {
    let s_hi = lens.iter().copied().fold(0.0, f64::max);
    let mut lam: f64 = 0.0;
    for (&s, &p) in lens.iter().zip(nexts) {
        if p < FRAC_PI_2 {
            lam = lam.max((s_hi - s) / p.tan());
        }
    }
    let lam = lam + 0.25 * e_min;
    base + s_hi * d + lam * rot90(d)
}

/// Theorem V.5: one probe at distance e_min/2 from vertex `v`, turned clockwise from the
/// extension of the current edge `d` by ψ (see [`identify`]'s decision), touches the next edge
/// (a second one if the first reads the vertex itself). The readings are judged by the caller,
/// against each hypothesis. Returns `false`, without probing, when its first probe would not be
/// `safe`; a probe whose reading is `known` is not taken.
fn next_edge_probe(
    w: &mut Walker,
    v: Point,
    d: Vector,
    phis: &[f64],
    e_min: f64,
    safe: &dyn Fn(Point) -> bool,
    known: &dyn Fn(Point) -> Option<f64>,
) -> Result<bool, ProbingError> {
    // φ, the next edge's exterior angle, is one of the candidates in [lo_phi, ∞). A probe at
    // v + δ·u, u turned clockwise by ψ from d, lies outside P for ψ < φ, reads the distance to
    // the next edge's line for φ − π/2 < ψ < φ, and reads δ (v itself) for ψ ≤ φ − π/2.
    let mut lo_phi = f64::NEG_INFINITY;
    let delta = 0.5 * e_min;
    for _ in 0..8 {
        let live: Vec<f64> = phis.iter().copied().filter(|&p| p >= lo_phi).collect();
        let hi = live.iter().copied().fold(f64::INFINITY, f64::min);
        let lo = live.iter().copied().fold(f64::NEG_INFINITY, f64::max) - FRAC_PI_2;
        if live.is_empty() {
            break;
        }
        let mut psi = if lo < hi {
            (lo.max(0.0) + hi) / 2.0
        } else {
            hi / 2.0
        };
        if lo < 0.0 && hi > 0.0 {
            // The paper's choice (the edge's extension) works for every candidate: keep it
            // unless it would touch the next edge at its very end.
            psi = 0.0_f64.max(lo + 0.5 * (hi - lo).min(0.2));
        }
        let u = rotate(d, -psi);
        let x = v + delta * u;
        // Only the first probe is checked: once one is taken, the walk goes on from it.
        if lo_phi == f64::NEG_INFINITY && !safe(x) {
            return Ok(false);
        }
        let r = match known(x) {
            Some(r) => r,
            None => w.read(x)?,
        };
        if (r - delta).abs() <= 1e-9 * delta {
            // Nearest to the vertex: the next edge turns by at least ψ + π/2.
            lo_phi = psi + FRAC_PI_2;
            continue;
        }
        // On the next edge's line (a zero reading) or nearest to a point of the next edge.
        return Ok(true);
    }
    Err(ProbingError::NotIdentified {
        probes: w.probes.len(),
        what: "no probe touched the next edge".into(),
    })
}
