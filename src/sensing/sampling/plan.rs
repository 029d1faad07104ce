//! Robust sample points that tell a finite set of poses apart (Jia & Erdmann 1994, §3.6), and
//! identification of a pose from point-detector readings.

use super::exact::{exact_minimum, ExactResult};
use super::greedy_bucket::{greedy_hitting_set, GreedyOutcome};
use super::greedy_partition::greedy_partition;
use super::instance::{ceil_log2, check_lemma1, DiscriminatingSet};
use crate::geometry::arrangement::{Arrangement, ArrangementError, Face};
use crate::geometry::inscribed_circle::{largest_inscribed_circle, InscribedCircle};
use crate::geometry::{Point, Polygon};

/// Why no sample plan could be made.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum SamplingError {
    /// No pose was given.
    #[error("no poses to tell apart")]
    NoPoses,
    /// The clearance is negative or not finite.
    #[error("clearance {0} must be a finite number ≥ 0")]
    BadClearance(f64),
    /// The subdivision could not be built.
    #[error(transparent)]
    Arrangement(#[from] ArrangementError),
    /// Two poses cover exactly the same regions: no point set can tell them apart.
    #[error(
        "poses {first} and {second} cover the same region of the plane: no point tells them apart"
    )]
    Indistinguishable {
        /// The first pose (index into the input).
        first: usize,
        /// The second pose.
        second: usize,
    },
    /// Every region telling some pair apart is narrower than the clearance.
    #[error(
        "no region basis at clearance {clearance}: poses {first} and {second} differ only in \
         regions narrower than that; the largest clearance that works is {largest}"
    )]
    NoBasisAtClearance {
        /// The clearance asked for.
        clearance: f64,
        /// The largest clearance at which a basis exists (to within the inscribed-circle
        /// precision, a thousandth of each region's size).
        largest: f64,
        /// A pair that limits it.
        first: usize,
        /// The other pose of that pair.
        second: usize,
    },
    /// A result failed its own check (a bug).
    #[error("internal error: {0}")]
    Internal(String),
}

/// Which implementation of the greedy heuristic to run (both are the greedy of §3.4).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum GreedyMethod {
    /// The bucket structure on explicit symmetric differences ([`greedy_hitting_set`]).
    Bucket,
    /// Partition refinement with lazy counts ([`greedy_partition`]).
    Partition,
    /// Partition refinement, whose canonical tie-break (lowest region index, and regions are
    /// numbered largest first) favours roomy regions; the bucket structure breaks ties by list
    /// order. Both make the same greedy choices up to ties.
    #[default]
    Auto,
}

/// Largest `Σ |S_i △ S_j|` for which [`GreedyMethod::Bucket`] builds the explicit instance;
/// beyond it the bucket method falls back to partition refinement.
pub const BUCKET_LIMIT: u64 = 50_000_000;

/// Options of [`plan_sampling`].
#[derive(Clone, Copy, Debug)]
pub struct SamplingOptions {
    /// Every sample point is at least this far (world units) from every pose's boundary.
    pub clearance: f64,
    /// Greedy implementation.
    pub method: GreedyMethod,
    /// Node budget of the exact minimum (branch and bound), or `None` to skip it. It runs only
    /// for at most 64 poses.
    pub exact_budget: Option<u64>,
}

impl Default for SamplingOptions {
    fn default() -> Self {
        SamplingOptions {
            clearance: 0.0,
            method: GreedyMethod::Auto,
            exact_budget: None,
        }
    }
}

/// Sample points and the signature each pose leaves on them.
#[derive(Clone, Debug, PartialEq)]
pub struct SamplePlan {
    /// Where to place the point detectors.
    pub points: Vec<Point>,
    /// Each point's distance to the nearest pose boundary (its inscribed-circle radius).
    pub point_clearance: Vec<f64>,
    /// `signatures[pose][point]`: whether that pose covers that point.
    pub signatures: Vec<Vec<bool>>,
    /// The clearance asked for.
    pub clearance: f64,
}

/// A plan with everything learned on the way.
#[derive(Clone, Debug)]
pub struct SamplingReport {
    /// The plan.
    pub plan: SamplePlan,
    /// The subdivision of the poses.
    pub arrangement: Arrangement,
    /// The faces of [`SamplingReport::arrangement`] chosen as the region basis, one per point.
    pub basis_faces: Vec<usize>,
    /// Number of regions Ω (faces inside at least one pose).
    pub regions: usize,
    /// `⌈log₂ n⌉` (Lemma 1).
    pub lower_bound: usize,
    /// Size of a minimum region basis at the same clearance, when the exact search finished.
    pub exact_minimum: Option<usize>,
    /// Which greedy implementation ran.
    pub method: GreedyMethod,
}

/// Sample points for the poses (already placed polygons), each at least `clearance` from every
/// boundary: the greedy region basis of §3.4 sampled at the centres of largest inscribed circles
/// (§3.6). See [`plan_sampling`].
///
/// ```
/// use tabletop::geometry::{pt, Polygon};
/// use tabletop::sensing::sampling::{identify, sample_points};
/// let square = |x: f64| Polygon::new(vec![pt(x, 0.0), pt(x + 2.0, 0.0), pt(x + 2.0, 2.0), pt(x, 2.0)]).unwrap();
/// let poses = [square(0.0), square(1.0), square(3.0)];
/// let plan = sample_points(&poses, 0.1).unwrap();
/// assert_eq!(plan.points.len(), 2);
/// for (k, sig) in plan.signatures.iter().enumerate() {
///     assert_eq!(identify(&plan, sig), Some(k));
/// }
/// ```
pub fn sample_points(poses: &[Polygon], clearance: f64) -> Result<SamplePlan, SamplingError> {
    plan_sampling(
        poses,
        &SamplingOptions {
            clearance,
            ..SamplingOptions::default()
        },
    )
    .map(|r| r.plan)
}

/// The pose whose signature matches the detector readings (`readings[k]`: point `k` covered),
/// or `None` if no pose matches (or the number of readings is wrong).
pub fn identify(plan: &SamplePlan, readings: &[bool]) -> Option<usize> {
    if readings.len() != plan.points.len() {
        return None;
    }
    plan.signatures.iter().position(|s| s == readings)
}

/// Inscribed circles of faces, computed on demand.
struct Circles<'a> {
    arr: &'a Arrangement,
    cache: Vec<Option<InscribedCircle>>,
}

impl Circles<'_> {
    /// Upper bound on a face's inscribed radius from its area (`π r² ≤ area`).
    fn upper(&self, f: usize) -> f64 {
        (self.arr.faces()[f].area.max(0.0) / std::f64::consts::PI).sqrt()
    }

    fn get(&mut self, f: usize) -> InscribedCircle {
        if let Some(c) = self.cache[f] {
            return c;
        }
        let face: &Face = &self.arr.faces()[f];
        let outer = self.arr.ring_points(&face.outer);
        let holes: Vec<Vec<Point>> = face.holes.iter().map(|h| self.arr.ring_points(h)).collect();
        let precision = 1e-3 * face.area.max(0.0).sqrt();
        let c = largest_inscribed_circle(&outer, &holes, precision);
        self.cache[f] = Some(c);
        c
    }

    fn usable(&mut self, f: usize, clearance: f64) -> bool {
        if self.upper(f) < clearance {
            return false;
        }
        let r = self.get(f).radius;
        r > 0.0 && r >= clearance
    }
}

/// The full pipeline: subdivision, containing sets, greedy region basis with regions narrower
/// than the clearance left out, sample points at largest-inscribed-circle centres, checks of
/// Lemma 1 and of discrimination, and optionally the exact minimum at the same clearance.
///
/// Decisions where the paper leaves room: the paper thresholds regions by *area* (footnote 11)
/// for speed; we threshold by the inscribed radius itself, which is what robustness needs, and
/// keep it cheap by testing only the regions the greedy is about to take (after an area-based
/// upper bound). Each chosen region is then swapped for the region with the same containing set
/// and the largest inscribed circle (same signatures, more room). Each point is the centre found
/// by [`largest_inscribed_circle`] and its reported clearance is its actual distance to the
/// boundary, never less than the clearance asked for.
pub fn plan_sampling(
    poses: &[Polygon],
    opts: &SamplingOptions,
) -> Result<SamplingReport, SamplingError> {
    let clearance = opts.clearance;
    if !(clearance.is_finite() && clearance >= 0.0) {
        return Err(SamplingError::BadClearance(clearance));
    }
    if poses.is_empty() {
        return Err(SamplingError::NoPoses);
    }
    let n = poses.len();
    let arr = Arrangement::new(poses)?;
    let (inst, faces) = DiscriminatingSet::from_arrangement(&arr);
    if let Some((first, second)) = inst.indistinguishable_pair() {
        return Err(SamplingError::Indistinguishable { first, second });
    }
    let mut circles = Circles {
        arr: &arr,
        cache: vec![None; arr.faces().len()],
    };
    let method = match opts.method {
        GreedyMethod::Bucket if inst.hitting_set_size() <= BUCKET_LIMIT => GreedyMethod::Bucket,
        _ => GreedyMethod::Partition,
    };
    let GreedyOutcome { chosen, unresolved } = match method {
        GreedyMethod::Bucket => greedy_hitting_set(&inst, |e| circles.usable(faces[e], clearance)),
        _ => greedy_partition(&inst, |e| circles.usable(faces[e], clearance)),
    };
    if !unresolved.is_empty() {
        return Err(no_basis(
            &inst,
            &faces,
            &mut circles,
            clearance,
            &unresolved,
        ));
    }
    check_lemma1(n, chosen.len()).map_err(SamplingError::Internal)?;
    if !inst.discriminates(&chosen) {
        return Err(SamplingError::Internal(
            "the greedy basis does not discriminate".into(),
        ));
    }
    let exact_minimum = match opts.exact_budget {
        Some(budget) if n <= super::exact::EXACT_MAX_SUBSETS => {
            let usable: Vec<bool> = (0..inst.elements())
                .map(|e| clearance == 0.0 || circles.usable(faces[e], clearance))
                .collect();
            match exact_minimum(&inst, |e| usable[e], Some(&chosen), budget) {
                ExactResult::Optimal(s) => {
                    check_lemma1(n, s.len()).map_err(SamplingError::Internal)?;
                    if !inst.discriminates(&s) {
                        return Err(SamplingError::Internal(
                            "the exact basis does not discriminate".into(),
                        ));
                    }
                    Some(s.len())
                }
                _ => None,
            }
        }
        _ => None,
    };
    let chosen = roomiest_equivalents(&inst, &faces, &mut circles, &chosen);
    let mut points = Vec::with_capacity(chosen.len());
    let mut point_clearance = Vec::with_capacity(chosen.len());
    for &e in &chosen {
        let c = circles.get(faces[e]);
        points.push(c.centre);
        point_clearance.push(c.radius);
    }
    let signatures = (0..n).map(|s| inst.signature(s, &chosen)).collect();
    let basis_faces = chosen.iter().map(|&e| faces[e]).collect();
    Ok(SamplingReport {
        plan: SamplePlan {
            points,
            point_clearance,
            signatures,
            clearance,
        },
        regions: inst.elements(),
        basis_faces,
        arrangement: arr,
        lower_bound: ceil_log2(n),
        exact_minimum,
        method,
    })
}

/// Each chosen region replaced by the region with the same containing set (so the same
/// signatures and the same discriminating power) whose inscribed circle is largest: the greedy
/// cares only about containing sets, the sensor about room for error.
fn roomiest_equivalents(
    inst: &DiscriminatingSet,
    faces: &[usize],
    circles: &mut Circles,
    chosen: &[usize],
) -> Vec<usize> {
    let mut same: std::collections::BTreeMap<&[u32], Vec<usize>> = Default::default();
    for e in 0..inst.elements() {
        same.entry(inst.col(e)).or_default().push(e);
    }
    chosen
        .iter()
        .map(|&e| {
            let mut group = same[inst.col(e)].clone();
            group.sort_by(|&x, &y| {
                circles
                    .upper(faces[y])
                    .total_cmp(&circles.upper(faces[x]))
                    .then(x.cmp(&y))
            });
            let mut best = (circles.get(faces[e]).radius, e);
            for f in group {
                if circles.upper(faces[f]) <= best.0 {
                    break;
                }
                let r = circles.get(faces[f]).radius;
                if r > best.0 {
                    best = (r, f);
                }
            }
            best.1
        })
        .collect()
}

/// The error for pairs left unresolved at `clearance`, with the largest clearance that works:
/// `min over pairs of max over the regions telling the pair apart of the inscribed radius`
/// (pairs already resolved have a region at least `clearance` wide, so only these pairs count).
fn no_basis(
    inst: &DiscriminatingSet,
    faces: &[usize],
    circles: &mut Circles,
    clearance: f64,
    unresolved: &[(usize, usize)],
) -> SamplingError {
    let mut largest = f64::INFINITY;
    let mut limiting = unresolved[0];
    for &(i, j) in unresolved {
        let (a, b) = (inst.row(i), inst.row(j));
        let mut diff: Vec<u32> = a
            .iter()
            .filter(|e| b.binary_search(e).is_err())
            .chain(b.iter().filter(|e| a.binary_search(e).is_err()))
            .copied()
            .collect();
        diff.sort_by(|&x, &y| {
            circles
                .upper(faces[y as usize])
                .total_cmp(&circles.upper(faces[x as usize]))
        });
        let mut best: f64 = 0.0;
        for e in diff {
            let f = faces[e as usize];
            if circles.upper(f) <= best {
                break;
            }
            best = best.max(circles.get(f).radius);
        }
        if best < largest {
            largest = best;
            limiting = (i, j);
        }
    }
    SamplingError::NoBasisAtClearance {
        clearance,
        largest,
        first: limiting.0,
        second: limiting.1,
    }
}
