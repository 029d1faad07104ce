//! Experiments of sensing by inscription: Tables 1, 2 and 3 of Jia & Erdmann 1994, §2.3.

use super::{parallel, ExperimentError, ExperimentParams, ExperimentResult, ExperimentSpec};
use crate::geometry::{angle_diff, ConvexPolygon, Pose, Vector};
use crate::sensing::inscription::instances::{
    cone_of, random_pose, supporting_half_planes, DataSource,
};
use crate::sensing::inscription::{
    embed_prepared, poses_from_cones_prepared, Cone, PreparedPart, Tolerance,
};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use serde_json::{json, Value};

/// This area's experiments.
pub fn experiments() -> Vec<ExperimentSpec> {
    vec![
        ExperimentSpec {
            name: "inscription-halfplanes",
            about: "Jia & Erdmann 1994, Table 1: poses of a polygon embedded in three half-planes",
            run: halfplanes,
        },
        ExperimentSpec {
            name: "inscription-two-cones",
            about: "Jia & Erdmann 1994, Table 2: poses of a polygon inscribed in two cones (--site-ratio, default 2)",
            run: two_cones,
        },
        ExperimentSpec {
            name: "inscription-many-cones",
            about: "Jia & Erdmann 1994, Table 3: 3-10 cones, and two cones with sites 5 and 10 times farther",
            run: many_cones,
        },
        ExperimentSpec {
            name: "inscription-shape",
            about: "Jia & Erdmann 1994, Tables 1-2 by polygon elongation (diameter / width): three half-planes and two cones",
            run: shape,
        },
        ExperimentSpec {
            name: "inscription-noise",
            about: "Jia & Erdmann 1994, §4: two noisy cones (Gaussian ray noise), pose errors and tolerance coverage",
            run: noise,
        },
    ]
}

/// The paper's pose means, for the comparison column.
const TABLE1: [f64; 7] = [5.5436, 5.7006, 7.242, 10.012, 7.84, 18.709, 4.537];
const TABLE2: [f64; 7] = [1.036, 1.0117, 1.01, 1.0, 1.002, 1.003, 1.106];
const TABLE3: [f64; 6] = [1.0056, 1.0, 1.0, 1.022, 1.1158, 1.1738];

/// One table row: counts over `tests` instances.
#[derive(Default)]
struct Row {
    vertices: Vec<usize>,
    poses: Vec<usize>,
}

impl Row {
    /// A row from its trials' `(vertices, poses)`, in trial order.
    fn from_trials(outs: &[(usize, usize)]) -> Row {
        Row {
            vertices: outs.iter().map(|o| o.0).collect(),
            poses: outs.iter().map(|o| o.1).collect(),
        }
    }

    fn json(&self, label: &str, paper_mean: f64) -> Value {
        let range = |v: &[usize]| {
            format!(
                "{}-{}",
                v.iter().min().unwrap_or(&0),
                v.iter().max().unwrap_or(&0)
            )
        };
        let mean = |v: &[usize]| v.iter().sum::<usize>() as f64 / v.len().max(1) as f64;
        json!({
            "tests": self.poses.len(),
            "data source": label,
            "vertex range": range(&self.vertices),
            "vertex mean": mean(&self.vertices),
            "pose range": range(&self.poses),
            "pose mean": mean(&self.poses),
            "paper pose mean": paper_mean,
        })
    }
}

/// The generator of trial `t` of row `row` (rows are numbered across the experiments: 0.. for
/// Table 1, 100.. Table 2, 200.. Table 3, 300.. noise, 400.. shape).
fn rng_for(p: &ExperimentParams, row: u64, t: usize) -> ChaCha8Rng {
    ChaCha8Rng::seed_from_u64(parallel::trial_seed(p.seed, &[row, t as u64]))
}

fn internal(e: impl std::fmt::Display) -> ExperimentError {
    ExperimentError::Internal(e.to_string())
}

/// Table 1 (§2.3): three supporting lines drawn with uniform normals.
fn halfplanes(p: &ExperimentParams) -> Result<ExperimentResult, ExperimentError> {
    let mut res = ExperimentResult::default();
    let counts: Vec<usize> = DataSource::ALL
        .iter()
        .map(|src| p.trials.unwrap_or(src.paper_tests()))
        .collect();
    let outs = parallel::trials_by_row(&counts, |i, t| {
        let src = DataSource::ALL[i];
        let mut rng = rng_for(p, i as u64, t);
        let part = src.polygon(&mut rng);
        let h = supporting_half_planes(&mut rng, &part);
        let poses = embed_prepared(&PreparedPart::new(&part), &h).map_err(internal)?;
        Ok((part.len(), poses.len()))
    })?;
    for (i, (src, row)) in DataSource::ALL.iter().zip(&outs).enumerate() {
        res.rows
            .push(Row::from_trials(row).json(src.label(), TABLE1[i]));
    }
    res.notes.push(
        "Three supporting lines, each with a uniform outward normal (so through vertex p_i with \
         probability (π − φ_i)/2π); draws with all three lines at one vertex are redrawn."
            .into(),
    );
    Ok(res)
}

/// The poses of `part` (at the identity pose) seen from `m` sites drawn by `src` at `ratio`.
pub(crate) fn cone_trial(
    rng: &mut ChaCha8Rng,
    src: DataSource,
    part: &ConvexPolygon,
    prepared: &PreparedPart,
    m: usize,
    ratio: f64,
) -> Result<usize, ExperimentError> {
    let mut cones: Vec<Cone> = Vec::with_capacity(m);
    while cones.len() < m {
        let s = src.site(rng, ratio);
        let c = cone_of(part, &Pose::identity(), &s)
            .ok_or_else(|| internal("a site outside the bounding square sees no cone"))?;
        if cones.iter().all(|d| d.apex != c.apex) {
            cones.push(c);
        }
    }
    let poses =
        poses_from_cones_prepared(prepared, &cones, &Tolerance::exact()).map_err(internal)?;
    if poses.is_empty() {
        return Err(internal("the true pose was not found"));
    }
    Ok(poses.len())
}

/// One row of a cone table: its row number, source, number of cones (drawn uniformly from
/// the range) and site ratio.
type ConeRow = (u64, DataSource, std::ops::RangeInclusive<usize>, f64);

/// The rows of a cone table, each of `--trials` (or the source's paper count) instances.
fn cone_rows(p: &ExperimentParams, specs: &[ConeRow]) -> Result<Vec<Row>, ExperimentError> {
    let counts: Vec<usize> = specs
        .iter()
        .map(|s| p.trials.unwrap_or(s.1.paper_tests()))
        .collect();
    let outs = parallel::trials_by_row(&counts, |r, t| {
        let (row_id, src, cones, ratio) = &specs[r];
        let mut rng = rng_for(p, *row_id, t);
        let part = src.polygon(&mut rng);
        let prepared = PreparedPart::new(&part);
        let m = rng.random_range(cones.clone());
        let poses = cone_trial(&mut rng, *src, &part, &prepared, m, *ratio)?;
        Ok((part.len(), poses))
    })?;
    Ok(outs.iter().map(|o| Row::from_trials(o)).collect())
}

/// Table 2 (§2.3): two cones, sites between the bounding square (circle) and one `site_ratio`
/// times larger.
fn two_cones(p: &ExperimentParams) -> Result<ExperimentResult, ExperimentError> {
    let ratio = p.site_ratio.unwrap_or(2.0);
    if ratio <= 1.0 {
        return Err(ExperimentError::Input(format!(
            "--site-ratio {ratio}: must be greater than 1"
        )));
    }
    let mut res = ExperimentResult::default();
    let specs: Vec<ConeRow> = (0u64..)
        .zip(DataSource::ALL)
        .map(|(i, src)| (100 + i, src, 2..=2, ratio))
        .collect();
    let rows = cone_rows(p, &specs)?;
    for (i, (src, row)) in DataSource::ALL.iter().zip(rows).enumerate() {
        let paper = if ratio == 2.0 { TABLE2[i] } else { f64::NAN };
        let mut v = row.json(src.label(), paper);
        if ratio != 2.0 {
            v["paper pose mean"] = Value::Null;
        }
        res.rows.push(v);
    }
    res.notes.push(format!(
        "Two cones with distinct apexes drawn uniformly between the polygon's bounding square \
         (circle) and one {ratio} times larger; the paper's Table 2 uses 2 (its \"ratio 1/2\")."
    ));
    Ok(res)
}

/// Table 3 (§2.3): 3–10 cones on four sources; then "10 sq." with two cones at site ratios 5
/// and 10.
fn many_cones(p: &ExperimentParams) -> Result<ExperimentResult, ExperimentError> {
    let mut res = ExperimentResult::default();
    let groups = [
        (DataSource::Square10, 3..=10, 2.0),
        (DataSource::Square100, 3..=10, 2.0),
        (DataSource::Square1000, 3..=10, 2.0),
        (DataSource::CircularMarch, 3..=10, 2.0),
        (DataSource::Square10, 2..=2, 5.0),
        (DataSource::Square10, 2..=2, 10.0),
    ];
    let specs: Vec<ConeRow> = (0u64..)
        .zip(groups)
        .map(|(i, (src, m, ratio))| (200 + i, src, m, ratio))
        .collect();
    let rows = cone_rows(p, &specs)?;
    for (i, ((_, src, m, ratio), row)) in specs.iter().zip(rows).enumerate() {
        let label = if *m.start() == 2 {
            format!("{} (2 cones, ratio {ratio})", src.label())
        } else {
            format!("{} (3-10 cones)", src.label())
        };
        res.rows.push(row.json(&label, TABLE3[i]));
    }
    res.notes.push(
        "Rows 1-4: a uniform number of cones in 3..=10, sites at ratio 2; rows 5-6: two cones \
         with sites between the bounding square and one 5 (10) times larger."
            .into(),
    );
    Ok(res)
}

/// Elongation of a convex polygon: its diameter over its minimum width (1 for nothing, about 1.1
/// for a regular hexagon, large for a sliver).
fn elongation(part: &ConvexPolygon) -> f64 {
    let v = part.vertices();
    let mut diameter: f64 = 0.0;
    for (i, a) in v.iter().enumerate() {
        for b in &v[i + 1..] {
            diameter = diameter.max((a - b).norm());
        }
    }
    diameter / part.min_width().0
}

/// Tables 1 and 2 split by elongation, for the sources the paper defines loosely (circular
/// march) and precisely (10 sq.): per elongation bin, the share of polygons, Table 1's pose mean
/// (three half-planes) and Table 2's two-pose rate (two cones, site ratio 2), each instance
/// drawn as in those tables. This is how the tables depend on the shape distribution, which is
/// what a different reading of "circular march" changes.
fn shape(p: &ExperimentParams) -> Result<ExperimentResult, ExperimentError> {
    const BINS: [(f64, f64); 5] = [
        (1.0, 1.25),
        (1.25, 1.5),
        (1.5, 2.0),
        (2.0, 3.0),
        (3.0, f64::INFINITY),
    ];
    let ratio = p.site_ratio.unwrap_or(2.0);
    let sources = [DataSource::CircularMarch, DataSource::Square10];
    let tests = p.trials.unwrap_or(10_000);
    // Each instance: its elongation bin, Table 1's poses, whether Table 2 gave two poses.
    let outs = parallel::trials_by_row(&[tests; 2], |row_id, t| {
        let src = sources[row_id];
        let mut rng = rng_for(p, 400 + row_id as u64, t);
        let part = src.polygon(&mut rng);
        let prepared = PreparedPart::new(&part);
        let e = elongation(&part);
        let b = BINS
            .iter()
            .position(|(lo, hi)| e >= *lo && e < *hi)
            .unwrap_or(BINS.len() - 1);
        let h = supporting_half_planes(&mut rng, &part);
        let t1 = embed_prepared(&prepared, &h).map_err(internal)?.len();
        let t2 = cone_trial(&mut rng, src, &part, &prepared, 2, ratio)?;
        Ok((b, t1, t2 > 1))
    })?;
    let mut res = ExperimentResult::default();
    for (src, instances) in sources.into_iter().zip(outs) {
        // Per bin: polygons, Table 1 poses, Table 2 two-pose cases.
        let mut acc = [(0usize, 0usize, 0usize); BINS.len()];
        for (b, t1, two) in instances {
            acc[b].0 += 1;
            acc[b].1 += t1;
            acc[b].2 += usize::from(two);
        }
        for ((lo, hi), (n, t1, t2)) in BINS.iter().zip(acc) {
            let per = |x: usize| {
                if n == 0 {
                    f64::NAN
                } else {
                    x as f64 / n as f64
                }
            };
            res.rows.push(json!({
                "data source": src.label(),
                "elongation": if hi.is_finite() { format!("{lo}-{hi}") } else { format!("≥ {lo}") },
                "share of polygons": n as f64 / tests as f64,
                "Table 1 pose mean": per(t1),
                "Table 2 two-pose rate": per(t2),
            }));
        }
    }
    res.notes.push(format!(
        "Elongation = diameter / minimum width. Each polygon gets three random supporting lines \
         (Table 1) and two cones with sites at ratio {ratio} (Table 2)."
    ));
    Ok(res)
}

/// §4 robustness: two cones whose rays carry Gaussian angular noise. For each noise level, the
/// share of trials whose true pose lies in the tolerance box of a returned pose, the number of
/// poses, and quantiles of the error of the returned pose nearest the truth.
fn noise(p: &ExperimentParams) -> Result<ExperimentResult, ExperimentError> {
    use rand_distr::{Distribution, Normal};
    let ratio = p.site_ratio.unwrap_or(2.0);
    let trials = p.trials.unwrap_or(1000);
    let mut res = ExperimentResult::default();
    let sources = [
        DataSource::Square10,
        DataSource::Circle10,
        DataSource::CircularMarch,
    ];
    let levels = [0.01f64, 0.1, 0.5];
    let normals = levels
        .iter()
        .map(|deg| Normal::new(0.0, deg.to_radians()).map_err(internal))
        .collect::<Result<Vec<_>, _>>()?;
    // Each trial: whether a returned pose's tolerance box holds the truth, how many poses were
    // returned, and the errors (θ in degrees, position over the part's size) and θ tolerance of
    // the one nearest the truth.
    type Outcome = (bool, usize, Option<(f64, f64, f64)>);
    let outs = parallel::trials_by_row(&[trials; 3], |row_id, t| -> Result<Outcome, _> {
        let sigma = levels[row_id].to_radians();
        let normal = normals[row_id];
        let mut rng = rng_for(p, 300 + row_id as u64, t);
        let src = sources[t % sources.len()];
        let part = src.polygon(&mut rng);
        let truth = random_pose(&mut rng, 3.0);
        let mut cones = Vec::new();
        while cones.len() < 2 {
            let s = truth.apply(&src.site(&mut rng, ratio));
            let Some(mut c) = cone_of(&part, &truth, &s) else {
                continue;
            };
            c.left = turn(&c.left, normal.sample(&mut rng));
            c.right = turn(&c.right, normal.sample(&mut rng));
            cones.push(c);
        }
        let out = crate::sensing::inscription::poses_from_cones(
            &part,
            &cones,
            &Tolerance::angular(sigma),
        )
        .map_err(internal)?;
        let hit = out.iter().any(|c| c.contains(&truth));
        let size = part.radius_about_centroid();
        let nearest = out.iter().min_by(|a, b| {
            let d = |c: &crate::sensing::inscription::PoseCandidate| {
                angle_diff(c.pose.theta, truth.theta).abs()
                    + (c.pose.x - truth.x).hypot(c.pose.y - truth.y) / size
            };
            d(a).total_cmp(&d(b))
        });
        let errors = nearest.map(|c| {
            (
                angle_diff(c.pose.theta, truth.theta).abs().to_degrees(),
                (c.pose.x - truth.x).hypot(c.pose.y - truth.y) / size,
                c.tolerance.theta.to_degrees(),
            )
        });
        Ok((hit, out.len(), errors))
    })?;
    for (deg, row) in levels.into_iter().zip(outs) {
        let hits = row.iter().filter(|o| o.0).count();
        let poses: usize = row.iter().map(|o| o.1).sum();
        let nearest: Vec<(f64, f64, f64)> = row.iter().filter_map(|o| o.2).collect();
        let found = nearest.len();
        let mut eth: Vec<f64> = nearest.iter().map(|e| e.0).collect();
        let mut exy: Vec<f64> = nearest.iter().map(|e| e.1).collect();
        let mut tth: Vec<f64> = nearest.iter().map(|e| e.2).collect();
        let q = |v: &mut Vec<f64>, f: f64| {
            v.sort_by(f64::total_cmp);
            if v.is_empty() {
                return f64::NAN;
            }
            v[((v.len() - 1) as f64 * f).round() as usize]
        };
        res.rows.push(json!({
            "noise (deg)": deg,
            "trials": trials,
            "true pose within tolerance": hits as f64 / trials as f64,
            "pose mean": poses as f64 / trials as f64,
            "theta error median (deg)": q(&mut eth, 0.5),
            "theta error p99 (deg)": q(&mut eth, 0.99),
            "position error median (/size)": q(&mut exy, 0.5),
            "position error p99 (/size)": q(&mut exy, 0.99),
            "theta tolerance median (deg)": q(&mut tth, 0.5),
            "trials with a pose": found,
        }));
    }
    res.notes.push(format!(
        "Sources 10 sq., 10 cir., cir. mar. in turn; a random pose; two sites at ratio {ratio}; \
         each ray turned by Gaussian noise about its apex. Errors are those of the returned pose \
         nearest the truth; positions in units of the part's radius about its centroid."
    ));
    Ok(res)
}

fn turn(v: &Vector, a: f64) -> Vector {
    let (s, c) = a.sin_cos();
    Vector::new(c * v.x - s * v.y, s * v.x + c * v.y)
}
