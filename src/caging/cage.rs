//! Cage formation: the fewest disc robots around a part whose gaps stay below its coverage
//! diameter (Vongmasa & Sudsang, Lemma 1).

use super::offset_curve::OffsetCurve;
use super::{coverage_diameter, CagingError};
use crate::geometry::predicates::segments_intersect;
use crate::geometry::{Point, Polygon, Pose};

/// A ring of disc robots around a part, in counterclockwise order.
#[derive(Clone, Debug, PartialEq)]
pub struct Cage {
    /// Robot centres (world frame), counterclockwise around the part.
    pub centres: Vec<Point>,
    /// Robot radius.
    pub r: f64,
    /// The part's coverage diameter `φ_cov`.
    pub phi_cov: f64,
    /// The margin asked for.
    pub margin: f64,
    /// `φ_cov − margin`: every surface gap is below this.
    pub gap_bound: f64,
    /// Distance `d` of the centres from the part's convex hull.
    pub offset: f64,
    /// Surface gap `‖c_i − c_{i+1}‖ − 2r` between robot `i` and robot `i + 1` (cyclically).
    pub gaps: Vec<f64>,
    /// Fewest robots any ring meeting the gap bound can have around this part:
    /// `⌊perimeter(hull) / (2r + gap_bound)⌋ + 1` (and at least 3).
    pub lower_bound: usize,
    /// The part at its pose (world frame).
    pub part_world: Polygon,
}

impl Cage {
    /// The largest surface gap.
    pub fn max_gap(&self) -> f64 {
        self.gaps.iter().copied().fold(f64::NEG_INFINITY, f64::max)
    }
}

/// Options of [`form_cage_with`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CageOptions {
    /// Smallest distance between a robot's surface and the part's convex hull.
    /// Default (`None`): `r / 50`.
    pub clearance: Option<f64>,
    /// The part's coverage diameter, if already known (saves computing it again).
    pub phi_cov: Option<f64>,
    /// Largest ring to try before giving up with [`CagingError::NoPlacement`]. Default 10 000.
    pub max_robots: usize,
}

impl Default for CageOptions {
    fn default() -> Self {
        CageOptions {
            clearance: None,
            phi_cov: None,
            max_robots: 10_000,
        }
    }
}

/// Places the fewest robots of radius `r` around `part` at `pose` so that no robot overlaps the
/// part or another robot, the part lies inside the ring, and every surface gap
/// (`centre distance − 2r`) is below `φ_cov − margin`: by Lemma 1 of Vongmasa & Sudsang the part
/// is then caged, and stays caged while the ring deforms as long as the gaps stay below `φ_cov`.
///
/// Placement family: `k` centres spaced evenly by arc length on the offset curve
/// `∂(H ⊕ D_d)` of the part's convex hull `H`, starting at a fixed point of it, with
/// `d ≥ r + clearance`. "Fewest" means: the smallest `k`, tried upward from the bound every ring
/// must meet ([`Cage::lower_bound`]), for which the ring at `d = r + clearance` — or, if its
/// robots overlap each other or a ring edge cuts the part, at the smallest offset that cures this
/// (found by doubling then bisection) — has every gap below the bound. Larger offsets only widen
/// the gaps, so they are not tried further. The result is checked exactly on the returned centres
/// (gaps, distances to the part's own edges, robot pairs, ring edges against the part's edges).
///
/// Errors: `r` or `margin` not positive and finite ([`CagingError::BadRadius`],
/// [`CagingError::BadMargin`]), a non-finite pose, and `margin ≥ φ_cov`
/// ([`CagingError::NoCagePossible`]).
///
/// ```
/// use tabletop::caging::form_cage;
/// use tabletop::geometry::{pt, Polygon, Pose};
/// let part = Polygon::new(vec![pt(0.0, 0.0), pt(60.0, 0.0), pt(60.0, 30.0), pt(0.0, 30.0)]).unwrap();
/// let cage = form_cage(&part, Pose::new(100.0, 50.0, 0.3), 10.0, 5.0).unwrap();
/// assert!(cage.max_gap() < 30.0 - 5.0);          // φ_cov of the rectangle is 30
/// assert!(cage.centres.len() >= cage.lower_bound);
/// ```
pub fn form_cage(part: &Polygon, pose: Pose, r: f64, margin: f64) -> Result<Cage, CagingError> {
    form_cage_with(part, pose, r, margin, &CageOptions::default())
}

/// As [`form_cage`], with options.
pub fn form_cage_with(
    part: &Polygon,
    pose: Pose,
    r: f64,
    margin: f64,
    options: &CageOptions,
) -> Result<Cage, CagingError> {
    if !(r.is_finite() && r > 0.0) {
        return Err(CagingError::BadRadius { r });
    }
    if !(margin.is_finite() && margin > 0.0) {
        return Err(CagingError::BadMargin { margin });
    }
    if !pose.is_finite() {
        return Err(CagingError::NonFinite {
            what: "pose".into(),
        });
    }
    let clearance = options.clearance.unwrap_or(r / 50.0);
    if !(clearance.is_finite() && clearance > 0.0) {
        return Err(CagingError::NonFinite {
            what: format!("clearance {clearance} (must be positive and finite)"),
        });
    }
    let phi_cov = match options.phi_cov {
        Some(p) => p,
        None => coverage_diameter(part)?.phi_cov,
    };
    let gap_bound = phi_cov - margin;
    if gap_bound <= 0.0 || gap_bound.is_nan() {
        return Err(CagingError::NoCagePossible { margin, phi_cov });
    }
    let part_world = part.transformed(&pose);
    let hull = part_world.convex_hull();
    let lower_bound = ((hull.perimeter() / (2.0 * r + gap_bound)).floor() as usize + 1).max(3);
    let d_min = r + clearance;
    let ring = |k: usize, d: f64| {
        let curve = OffsetCurve::new(&hull, d);
        let spacing = curve.length() / k as f64;
        let centres: Vec<Point> = (0..k).map(|m| curve.point_at(m as f64 * spacing)).collect();
        let gaps = surface_gaps(&centres, r);
        Cage {
            centres,
            r,
            phi_cov,
            margin,
            gap_bound,
            offset: d,
            gaps,
            lower_bound,
            part_world: part_world.clone(),
        }
    };
    // Robots that overlap each other, or a ring edge that cuts the part, both go away as the
    // ring moves out; the gaps grow as it does.
    let crowded = |c: &Cage| {
        matches!(
            verify_cage(c),
            Err(CageDefect::RobotsOverlap { .. } | CageDefect::RingCrossesPart { .. })
        )
    };
    for k in lower_bound..=options.max_robots.max(lower_bound) {
        let first = ring(k, d_min);
        if first.max_gap() >= gap_bound {
            continue;
        }
        if verify_cage(&first).is_ok() {
            return Ok(first);
        }
        if !crowded(&first) {
            continue;
        }
        // The smallest uncrowded offset: double the excess over d_min until the ring is
        // uncrowded (or its gaps too large), then bisect.
        let mut lo = 0.0;
        let mut excess = r;
        let mut doublings = 0;
        loop {
            let c = ring(k, d_min + excess);
            if !crowded(&c) || c.max_gap() >= gap_bound || doublings == 60 {
                break;
            }
            lo = excess;
            excess *= 2.0;
            doublings += 1;
        }
        let mut hi = excess;
        if crowded(&ring(k, d_min + hi)) {
            continue;
        }
        for _ in 0..60 {
            let mid = 0.5 * (lo + hi);
            if crowded(&ring(k, d_min + mid)) {
                lo = mid;
            } else {
                hi = mid;
            }
        }
        let best = ring(k, d_min + hi);
        if verify_cage(&best).is_ok() {
            return Ok(best);
        }
    }
    Err(CagingError::NoPlacement {
        max_robots: options.max_robots,
        gap_bound,
        r,
    })
}

/// Surface gaps `‖c_i − c_{i+1}‖ − 2r` of a ring, cyclically.
pub(crate) fn surface_gaps(centres: &[Point], r: f64) -> Vec<f64> {
    let k = centres.len();
    (0..k)
        .map(|i| (centres[(i + 1) % k] - centres[i]).norm() - 2.0 * r)
        .collect()
}

/// What is wrong with a ring of robots as a cage of its part.
#[derive(Clone, Debug, PartialEq)]
pub enum CageDefect {
    /// The ring has fewer than three robots.
    TooFew,
    /// A surface gap is not below the bound.
    GapTooLarge {
        /// The robot after which the gap opens.
        robot: usize,
    },
    /// A robot's disc reaches the part (touching or overlapping).
    TouchesPart {
        /// The robot.
        robot: usize,
    },
    /// Two robots' discs overlap.
    RobotsOverlap {
        /// One robot.
        a: usize,
        /// The other.
        b: usize,
    },
    /// A segment between consecutive robot centres meets the part: the part is not inside the ring.
    RingCrossesPart {
        /// The robot where the segment starts.
        robot: usize,
    },
}

/// Checks a cage against its constraints on its own centres, using the part's exact edges (not
/// its hull): every gap below `gap_bound`, every centre outside the part at distance more than `r`
/// from its boundary, no two discs overlapping (all pairs), and no segment between consecutive
/// centres meeting an edge of the part (exact predicates), so the part lies inside the ring.
pub fn verify_cage(cage: &Cage) -> Result<(), CageDefect> {
    let c = &cage.centres;
    let k = c.len();
    if k < 3 {
        return Err(CageDefect::TooFew);
    }
    for i in 0..k {
        // Written so that a NaN gap fails.
        let below = (c[(i + 1) % k] - c[i]).norm() - 2.0 * cage.r < cage.gap_bound;
        if !below {
            return Err(CageDefect::GapTooLarge { robot: i });
        }
    }
    for (i, p) in c.iter().enumerate() {
        let clear = cage.part_world.boundary_distance(p) > cage.r;
        if cage.part_world.contains(p) || !clear {
            return Err(CageDefect::TouchesPart { robot: i });
        }
    }
    for a in 0..k {
        for b in a + 1..k {
            let apart = (c[a] - c[b]).norm() >= 2.0 * cage.r;
            if !apart {
                return Err(CageDefect::RobotsOverlap { a, b });
            }
        }
    }
    for i in 0..k {
        let (p, q) = (c[i], c[(i + 1) % k]);
        if cage
            .part_world
            .edges()
            .any(|(u, v)| segments_intersect(&p, &q, &u, &v))
        {
            return Err(CageDefect::RingCrossesPart { robot: i });
        }
    }
    Ok(())
}
