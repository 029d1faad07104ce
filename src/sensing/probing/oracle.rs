//! Where readings come from: the probe oracle trait, the exact polygon oracle, and wrappers that
//! record and perturb readings.

use crate::geometry::{Containment, Point, Polygon};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

/// A proximity probe (Adler et al., §II.A): `probe(x)` returns f_P(x), the distance from `x` to
/// the nearest object boundary, or −1 when `x` is inside an object.
///
/// Implemented by [`PolygonOracle`] (exact, from a polygon's edges), by the live simulator's probe
/// sensor, by the wrappers [`RecordingOracle`] and [`NoisyOracle`], and by [`ReplayOracle`].
pub trait ProbeOracle {
    /// f_P(x): distance to the nearest boundary, or −1 inside.
    fn probe(&mut self, x: Point) -> f64;
}

impl<O: ProbeOracle + ?Sized> ProbeOracle for &mut O {
    fn probe(&mut self, x: Point) -> f64 {
        (**self).probe(x)
    }
}

/// The exact probe of one polygon: the distance to its boundary (within a few units in the last
/// place of the distance itself, [`Polygon::boundary_distance`]), −1 strictly inside (exact
/// containment). A point on the boundary reads 0.
///
/// ```
/// use tabletop::geometry::{pt, Polygon};
/// use tabletop::sensing::probing::{PolygonOracle, ProbeOracle};
/// let sq = Polygon::new(vec![pt(0.0, 0.0), pt(1.0, 0.0), pt(1.0, 1.0), pt(0.0, 1.0)]).unwrap();
/// let mut o = PolygonOracle::new(sq);
/// assert_eq!(o.probe(pt(3.0, 0.5)), 2.0);
/// assert_eq!(o.probe(pt(0.5, 0.5)), -1.0);
/// ```
#[derive(Clone, Debug)]
pub struct PolygonOracle {
    poly: Polygon,
}

impl PolygonOracle {
    /// An oracle for a polygon in world coordinates.
    pub fn new(poly: Polygon) -> Self {
        PolygonOracle { poly }
    }

    /// The polygon probed.
    pub fn polygon(&self) -> &Polygon {
        &self.poly
    }
}

impl ProbeOracle for PolygonOracle {
    fn probe(&mut self, x: Point) -> f64 {
        if self.poly.containment(&x) == Containment::Inside {
            -1.0
        } else {
            self.poly.boundary_distance(&x)
        }
    }
}

/// One probe: where it was placed and what it read.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ProbeRecord {
    /// 0-based index in the run.
    pub index: usize,
    /// The probe point.
    pub point: Point,
    /// The reading (−1 inside).
    pub reading: f64,
}

/// Records every probe passed through it (point and reading, in order).
#[derive(Debug)]
pub struct RecordingOracle<O> {
    inner: O,
    /// The probes so far.
    pub records: Vec<ProbeRecord>,
}

impl<O: ProbeOracle> RecordingOracle<O> {
    /// Wraps an oracle.
    pub fn new(inner: O) -> Self {
        RecordingOracle {
            inner,
            records: Vec::new(),
        }
    }

    /// How many probes were made.
    pub fn count(&self) -> usize {
        self.records.len()
    }

    /// The wrapped oracle back.
    pub fn into_inner(self) -> O {
        self.inner
    }
}

impl<O: ProbeOracle> ProbeOracle for RecordingOracle<O> {
    fn probe(&mut self, x: Point) -> f64 {
        let r = self.inner.probe(x);
        self.records.push(ProbeRecord {
            index: self.records.len(),
            point: x,
            reading: r,
        });
        r
    }
}

/// Replays a recorded run's readings in order: the i-th probe reads what the i-th recorded probe
/// read if it is placed at the recorded point, NaN otherwise (which
/// [`super::reconstruct`] stops on as a bad reading). Algorithm 1 is deterministic, so a run
/// with the same disk and options asks for the same points again: a replay times the algorithm
/// without the oracle's O(n) readings, or takes a run's figure part of the way through.
///
/// ```
/// use tabletop::geometry::{pt, Polygon};
/// use tabletop::sensing::probing::{
///     reconstruct, Disk, PolygonOracle, ProbeOptions, RecordingOracle, ReplayOracle,
/// };
/// let tri = Polygon::new(vec![pt(0.0, 0.0), pt(2.0, 0.0), pt(0.5, 1.5)]).unwrap();
/// let disk = Disk::new(pt(0.8, 0.5), 3.0).unwrap();
/// let opts = ProbeOptions::default();
/// let mut rec = RecordingOracle::new(PolygonOracle::new(tri));
/// let first = reconstruct(&mut rec, disk, &opts).unwrap();
/// let again = reconstruct(&mut ReplayOracle::new(&rec.records), disk, &opts).unwrap();
/// assert_eq!(again.vertices, first.vertices);
/// // Another start asks for other points, which the replay cannot answer.
/// let moved = ProbeOptions { start_angle: 1.0, ..opts };
/// assert!(reconstruct(&mut ReplayOracle::new(&rec.records), disk, &moved).is_err());
/// ```
#[derive(Debug)]
pub struct ReplayOracle<'a> {
    records: &'a [ProbeRecord],
    next: usize,
}

impl<'a> ReplayOracle<'a> {
    /// Replays `records` from the first.
    pub fn new(records: &'a [ProbeRecord]) -> Self {
        ReplayOracle { records, next: 0 }
    }
}

impl ProbeOracle for ReplayOracle<'_> {
    fn probe(&mut self, x: Point) -> f64 {
        let reading = match self.records.get(self.next) {
            Some(r) if r.point == x => r.reading,
            _ => f64::NAN,
        };
        self.next += 1;
        reading
    }
}

/// Adds a bounded uniform error in [−ε, ε] to every non-negative reading (clamped at 0); −1 is
/// passed through. Seeded (ChaCha8) so runs repeat.
#[derive(Debug)]
pub struct NoisyOracle<O> {
    inner: O,
    eps: f64,
    rng: ChaCha8Rng,
}

impl<O: ProbeOracle> NoisyOracle<O> {
    /// Wraps an oracle with error bound `eps ≥ 0` and a seed.
    pub fn new(inner: O, eps: f64, seed: u64) -> Self {
        NoisyOracle {
            inner,
            eps: eps.abs(),
            rng: ChaCha8Rng::seed_from_u64(seed),
        }
    }
}

impl<O: ProbeOracle> ProbeOracle for NoisyOracle<O> {
    fn probe(&mut self, x: Point) -> f64 {
        let r = self.inner.probe(x);
        if r < 0.0 || self.eps == 0.0 {
            return r;
        }
        let e = (self.rng.random::<f64>() * 2.0 - 1.0) * self.eps;
        (r + e).max(0.0)
    }
}
