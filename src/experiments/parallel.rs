//! The trial loop every sweep shares: trials run in parallel on the current rayon pool, a shard
//! runs only its slice of them, and `tabletop merge` replays the slices' records through the
//! experiment's own aggregation, so a merged result is the unsharded one, row for row.
//!
//! An experiment routes its trials through [`trials`] once: it builds its flat list of trials
//! (say part × ratio × trial), asks `trials(n, |i| ...)` for their outcomes and folds them into
//! rows. The closure must be a function of the trial index alone (seed each trial from the
//! index, never from a generator shared between trials), so that the outcome of a trial does not
//! depend on which thread, shard or machine ran it. Outcomes come back in trial order.
//!
//! How the call behaves depends on how the experiment was started (an ambient plan, like rayon's
//! ambient pool, so experiment signatures stay `fn(&ExperimentParams)`):
//! - [`run_full`]: every trial runs and `trials` returns all outcomes.
//! - [`run_shard`]: only the trials of the shard run; their outcomes are recorded as JSON and
//!   `trials` returns [`ExperimentError::Sharded`], which ends the experiment without rows.
//! - [`run_replay`]: no trial runs; `trials` returns the recorded outcomes of all shards, and
//!   the experiment folds them exactly as an unsharded run would.
//!
//! Only the first `trials` call of an experiment is sharded; later calls (and calls made inside
//! a trial) run in full wherever they happen.

use super::{ExperimentError, ExperimentParams, ExperimentSpec};
use rayon::prelude::*;
use serde::de::DeserializeOwned;
use serde::Serialize;
use serde_json::Value;
use std::cell::RefCell;

/// Shard `index` of `count` (1-based, `1 ≤ index ≤ count`): the trials `i` with
/// `i mod count = index − 1`. Striding rather than cutting into blocks spreads trials whose
/// cost depends on their position (a part, a ratio) evenly over the shards.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Shard {
    /// `K`, from 1.
    pub index: usize,
    /// `N`, at least 1.
    pub count: usize,
}

impl Shard {
    /// The shard `K/N`; `None` unless `1 ≤ K ≤ N`.
    pub fn new(index: usize, count: usize) -> Option<Shard> {
        (count >= 1 && (1..=count).contains(&index)).then_some(Shard { index, count })
    }

    /// The whole: shard 1 of 1.
    pub fn whole() -> Shard {
        Shard { index: 1, count: 1 }
    }

    /// Whether item `i` (from 0) belongs to this shard.
    pub fn contains(&self, i: usize) -> bool {
        i % self.count == self.index - 1
    }

    /// The items of `0..n` in this shard, in order.
    pub fn slice(&self, n: usize) -> Vec<usize> {
        (self.index - 1..n).step_by(self.count).collect()
    }
}

impl std::fmt::Display for Shard {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "{}/{}", self.index, self.count)
    }
}

impl std::str::FromStr for Shard {
    type Err = String;
    /// `K/N` with integers `1 ≤ K ≤ N`.
    fn from_str(s: &str) -> Result<Shard, String> {
        let (k, n) = s
            .split_once('/')
            .ok_or_else(|| format!("`{s}`: expected K/N, e.g. 2/8"))?;
        let parse = |t: &str, what: &str| {
            t.trim()
                .parse::<usize>()
                .map_err(|_| format!("`{s}`: {what} `{t}` is not a whole number"))
        };
        let (k, n) = (parse(k, "K")?, parse(n, "N")?);
        if n == 0 {
            return Err(format!("`{s}`: N must be at least 1"));
        }
        Shard::new(k, n).ok_or_else(|| format!("`{s}`: K must be between 1 and N = {n}"))
    }
}

/// The seed of one trial, from the experiment's `--seed` and the trial's indices (part, row,
/// repetition, ...): SplitMix64 steps over them, so neighbouring trials get unrelated streams
/// and a trial's stream depends neither on how many trials there are nor on where it runs.
pub fn trial_seed(seed: u64, keys: &[u64]) -> u64 {
    let mix = |mut z: u64| {
        z = z.wrapping_add(0x9E37_79B9_7F4A_7C15);
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    };
    keys.iter().fold(mix(seed), |h, &k| mix(h ^ mix(k)))
}

/// The recorded outcomes of one shard's trials (or, joined, of all of them).
#[derive(Clone, Debug, Default, PartialEq)]
pub struct TrialRecords {
    /// How many trials the experiment planned in all.
    pub total: usize,
    /// `(trial index, outcome as JSON)`, in trial order.
    pub records: Vec<(usize, Value)>,
}

/// What the ambient plan of this thread says `trials` should do.
enum Plan {
    Full,
    Shard {
        shard: Shard,
        out: Option<TrialRecords>,
    },
    /// Records in trial order, each with the file it came from (for error messages).
    Replay(Vec<(Value, String)>),
}

thread_local! {
    static PLAN: RefCell<Plan> = const { RefCell::new(Plan::Full) };
}

/// Runs trials `0..n` through `f` on the current rayon pool and returns their outcomes in trial
/// order (or the first error, in trial order), as the ambient plan says: see the module doc.
///
/// Outcomes travel through JSON between a shard and `merge`, so `T` must survive the round trip
/// exactly: finite floats (non-finite ones are an internal error naming the trial), no maps
/// with unordered keys.
pub fn trials<T, F>(n: usize, f: F) -> Result<Vec<T>, ExperimentError>
where
    T: Serialize + DeserializeOwned + Send,
    F: Fn(usize) -> Result<T, ExperimentError> + Sync,
{
    // Taken, not borrowed: a trial that itself calls `trials` (possibly on this very thread,
    // which works for the pool while it waits) runs in full.
    match PLAN.with(|p| p.replace(Plan::Full)) {
        Plan::Full => map_in_order(&(0..n).collect::<Vec<_>>(), &f),
        Plan::Shard {
            shard,
            out: Some(done),
        } => {
            PLAN.with(|p| {
                p.replace(Plan::Shard {
                    shard,
                    out: Some(done),
                })
            });
            Err(ExperimentError::Sharded)
        }
        Plan::Shard { shard, out: None } => {
            let idx = shard.slice(n);
            let outs = map_in_order(&idx, &|i| {
                let t = f(i)?;
                record(i, &t)
            })?;
            let records = idx.into_iter().zip(outs).collect();
            PLAN.with(|p| {
                p.replace(Plan::Shard {
                    shard,
                    out: Some(TrialRecords { total: n, records }),
                })
            });
            Err(ExperimentError::Sharded)
        }
        Plan::Replay(recs) => {
            if recs.len() != n {
                return Err(ExperimentError::Input(format!(
                    "the shards recorded {} trials, but this experiment with these parameters plans {n}: \
                     were they made from other input files or another version?",
                    recs.len()
                )));
            }
            recs.into_iter()
                .enumerate()
                .map(|(i, (v, file))| {
                    serde_json::from_value(v).map_err(|e| {
                        ExperimentError::Input(format!("{file}: trial {i}: unreadable record: {e}"))
                    })
                })
                .collect()
        }
    }
}

/// [`trials`] for a table whose row `r` has `counts[r]` trials: trial `t` of row `r` is flat
/// trial `counts[0] + … + counts[r−1] + t`, and `f(r, t)` computes it. Returns each row's
/// outcomes, in trial order.
pub fn trials_by_row<T, F>(counts: &[usize], f: F) -> Result<Vec<Vec<T>>, ExperimentError>
where
    T: Serialize + DeserializeOwned + Send,
    F: Fn(usize, usize) -> Result<T, ExperimentError> + Sync,
{
    // starts[r] is the flat index of row r's first trial; starts[rows] the total.
    let starts: Vec<usize> = std::iter::once(0)
        .chain(counts.iter().scan(0, |s, &c| {
            *s += c;
            Some(*s)
        }))
        .collect();
    let total = *starts.last().unwrap_or(&0);
    let flat = trials(total, |j| {
        // The last row starting at or before j (rows of no trials start where the next does).
        let r = starts.partition_point(|&s| s <= j) - 1;
        f(r, j - starts[r])
    })?;
    let mut flat = flat.into_iter();
    Ok(counts
        .iter()
        .map(|&c| flat.by_ref().take(c).collect())
        .collect())
}

/// `f` over `idx` in parallel; outcomes in the order of `idx`, or the first error in that order.
fn map_in_order<T: Send>(
    idx: &[usize],
    f: &(dyn Fn(usize) -> Result<T, ExperimentError> + Sync),
) -> Result<Vec<T>, ExperimentError> {
    let outs: Vec<Result<T, ExperimentError>> = if rayon::current_num_threads() <= 1 {
        idx.iter().map(|&i| f(i)).collect()
    } else {
        idx.par_iter().map(|&i| f(i)).collect()
    };
    outs.into_iter().collect()
}

/// A trial's outcome as JSON, checked to read back to the same JSON.
fn record<T: Serialize + DeserializeOwned>(i: usize, t: &T) -> Result<Value, ExperimentError> {
    let bad = |why: String| ExperimentError::Internal(format!("trial {i}: outcome {why}"));
    let v = serde_json::to_value(t).map_err(|e| bad(format!("cannot be recorded: {e}")))?;
    let back: T = serde_json::from_value(v.clone()).map_err(|e| {
        bad(format!(
            "does not read back from JSON ({e}): a non-finite number?"
        ))
    })?;
    if serde_json::to_value(&back).ok().as_ref() != Some(&v) {
        return Err(bad("changes on its way through JSON".into()));
    }
    Ok(v)
}

/// Runs an experiment whole: every trial, all rows.
pub fn run_full(
    spec: &ExperimentSpec,
    params: &ExperimentParams,
) -> Result<super::ExperimentResult, ExperimentError> {
    with_plan(Plan::Full, || (spec.run)(params)).0
}

/// Runs shard `shard` of an experiment's trials and returns their records. An experiment that
/// does not route its trials through [`trials`] cannot be split: an input error says so.
pub fn run_shard(
    spec: &ExperimentSpec,
    params: &ExperimentParams,
    shard: Shard,
) -> Result<TrialRecords, ExperimentError> {
    match with_plan(Plan::Shard { shard, out: None }, || (spec.run)(params)) {
        (Err(ExperimentError::Sharded), Plan::Shard { out: Some(r), .. }) => Ok(r),
        (Err(ExperimentError::Sharded), _) => Err(ExperimentError::Internal(
            "a shard ended without records".into(),
        )),
        (Err(e), _) => Err(e),
        (Ok(_), _) => Err(ExperimentError::Input(format!(
            "--shard: experiment `{}` runs as one piece (its trials share one random stream) \
             and cannot be split; run it without --shard",
            spec.name
        ))),
    }
}

/// Runs an experiment on recorded trials (all shards joined, in trial order, each with the file
/// it came from): the rows an unsharded run gives.
pub fn run_replay(
    spec: &ExperimentSpec,
    params: &ExperimentParams,
    records: Vec<(Value, String)>,
) -> Result<super::ExperimentResult, ExperimentError> {
    match with_plan(Plan::Replay(records), || (spec.run)(params)) {
        (Ok(_), Plan::Replay(_)) => Err(ExperimentError::Internal(format!(
            "experiment `{}` did not ask for its trials",
            spec.name
        ))),
        (r, _) => r,
    }
}

/// Runs `f` under `plan` on this thread, then returns its result and what is left of the plan.
fn with_plan<R>(plan: Plan, f: impl FnOnce() -> R) -> (R, Plan) {
    let old = PLAN.with(|p| p.replace(plan));
    let r = f();
    let left = PLAN.with(|p| p.replace(old));
    (r, left)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::experiments::ExperimentResult;
    use serde_json::json;

    #[test]
    fn shard_flags_parse_and_reject_what_they_should() {
        assert_eq!("2/8".parse::<Shard>(), Ok(Shard::new(2, 8).unwrap()));
        assert_eq!("1/1".parse::<Shard>(), Ok(Shard::whole()));
        for bad in ["0/3", "4/3", "1/0", "3", "a/3", "1/b", "-1/3", "1/3/4", ""] {
            assert!(bad.parse::<Shard>().is_err(), "{bad}");
        }
    }

    #[test]
    fn trial_seeds_differ_between_neighbours_and_orders() {
        let mut seen = std::collections::BTreeSet::new();
        for a in 0..30u64 {
            for b in 0..30u64 {
                assert!(seen.insert(trial_seed(1, &[a, b])), "{a} {b}");
            }
        }
        assert_ne!(trial_seed(1, &[1, 2]), trial_seed(1, &[2, 1]));
        assert_ne!(trial_seed(1, &[0]), trial_seed(2, &[0]));
        assert_ne!(trial_seed(1, &[0]), trial_seed(1, &[0, 0]));
    }

    #[test]
    fn the_shards_of_n_partition_every_range() {
        for count in 1..7 {
            for n in 0..20 {
                let mut seen = vec![0; n];
                for k in 1..=count {
                    let s = Shard::new(k, count).unwrap();
                    for i in s.slice(n) {
                        assert!(s.contains(i));
                        seen[i] += 1;
                    }
                    assert_eq!(s.slice(n).len(), (0..n).filter(|&i| s.contains(i)).count());
                }
                assert!(seen.iter().all(|&c| c == 1), "{count} shards of {n}");
            }
        }
    }

    /// A toy sweep: trial `i` draws from its own stream; rows fold the outcomes in order.
    fn toy(p: &ExperimentParams) -> Result<ExperimentResult, ExperimentError> {
        use rand::{Rng, SeedableRng};
        let n = p.trials.unwrap_or(10);
        let outs: Vec<(usize, f64)> = trials(n, |i| {
            let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(p.seed ^ i as u64);
            if p.seed == 99 && i == 3 {
                return Err(ExperimentError::Input(format!("trial {i} refuses")));
            }
            Ok((i, rng.random::<f64>()))
        })?;
        let order: Vec<usize> = outs.iter().map(|o| o.0).collect();
        let sum: f64 = outs.iter().map(|o| o.1).sum();
        Ok(ExperimentResult {
            rows: vec![json!({"order": order, "sum": sum})],
            notes: vec![],
        })
    }

    const TOY: ExperimentSpec = ExperimentSpec {
        name: "toy",
        about: "",
        run: toy,
    };

    fn params(trials: usize, seed: u64) -> ExperimentParams {
        ExperimentParams {
            trials: Some(trials),
            seed,
            site_ratio: None,
            parts_file: None,
            exact_budget: None,
        }
    }

    #[test]
    fn outcomes_come_back_in_trial_order_on_any_pool() {
        let p = params(37, 5);
        // The oracle: the same trials, one after another, without the trial loop.
        use rand::{Rng, SeedableRng};
        let sum: f64 = (0..37)
            .map(|i| rand_chacha::ChaCha8Rng::seed_from_u64(5 ^ i as u64).random::<f64>())
            .sum();
        for threads in [1, 3] {
            let pool = rayon::ThreadPoolBuilder::new()
                .num_threads(threads)
                .build()
                .unwrap();
            let r = pool.install(|| run_full(&TOY, &p)).unwrap();
            assert_eq!(r.rows[0]["order"], json!((0..37).collect::<Vec<_>>()));
            assert_eq!(r.rows[0]["sum"], json!(sum));
        }
    }

    #[test]
    fn joined_shards_replay_to_the_full_result() {
        let p = params(23, 8);
        let full = run_full(&TOY, &p).unwrap();
        for count in [1, 2, 5, 23, 30] {
            let mut all: Vec<(usize, Value)> = Vec::new();
            for k in 1..=count {
                let r = run_shard(&TOY, &p, Shard::new(k, count).unwrap()).unwrap();
                assert_eq!(r.total, 23);
                all.extend(r.records);
            }
            all.sort_by_key(|r| r.0);
            assert_eq!(
                all.iter().map(|r| r.0).collect::<Vec<_>>(),
                (0..23).collect::<Vec<_>>()
            );
            let recs = all.into_iter().map(|(_, v)| (v, "f".to_string())).collect();
            let merged = run_replay(&TOY, &p, recs).unwrap();
            assert_eq!(merged.rows, full.rows, "{count} shards");
        }
    }

    #[test]
    fn replay_rejects_records_that_do_not_fit() {
        let p = params(4, 8);
        let recs: Vec<(Value, String)> = run_shard(&TOY, &p, Shard::whole())
            .unwrap()
            .records
            .into_iter()
            .map(|(_, v)| (v, "a.json".to_string()))
            .collect();
        let e = run_replay(&TOY, &params(5, 8), recs.clone()).unwrap_err();
        assert!(
            matches!(e, ExperimentError::Input(ref m) if m.contains("plans 5")),
            "{e}"
        );
        let mut bad = recs;
        bad[2].0 = json!("not a pair");
        let e = run_replay(&TOY, &p, bad).unwrap_err();
        assert!(
            matches!(e, ExperimentError::Input(ref m) if m.starts_with("a.json: trial 2")),
            "{e}"
        );
    }

    #[test]
    fn trials_by_row_hands_each_row_its_own_trials_in_order() {
        // Rows of no trials at the start, in the middle and at the end.
        let counts = [0usize, 3, 0, 0, 1, 4, 0];
        // The oracle: the (row, trial) pairs written out by nested loops.
        let want: Vec<Vec<(usize, usize)>> = counts
            .iter()
            .enumerate()
            .map(|(r, &c)| (0..c).map(|t| (r, t)).collect())
            .collect();
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(3)
            .build()
            .unwrap();
        let got = pool
            .install(|| trials_by_row(&counts, |r, t| Ok((r, t))))
            .unwrap();
        assert_eq!(got, want);
        let none: Vec<Vec<usize>> = trials_by_row(&[], |_, _| Ok(0)).unwrap();
        assert!(none.is_empty());
        let empty: Vec<Vec<usize>> = trials_by_row(&[0, 0], |_, _| Ok(0)).unwrap();
        assert_eq!(empty, vec![Vec::<usize>::new(); 2]);
    }

    #[test]
    fn errors_are_the_first_in_trial_order_and_one_piece_experiments_refuse_shards() {
        let e = run_full(&TOY, &params(10, 99)).unwrap_err();
        assert_eq!(e.to_string(), "trial 3 refuses");
        let e = run_shard(&TOY, &params(10, 99), Shard::new(4, 5).unwrap()).unwrap_err();
        assert_eq!(e.to_string(), "trial 3 refuses");
        fn whole(_: &ExperimentParams) -> Result<ExperimentResult, ExperimentError> {
            Ok(ExperimentResult::default())
        }
        let spec = ExperimentSpec {
            name: "whole",
            about: "",
            run: whole,
        };
        let e = run_shard(&spec, &params(1, 1), Shard::new(1, 2).unwrap()).unwrap_err();
        assert!(e.to_string().contains("cannot be split"), "{e}");
    }

    #[test]
    fn outcomes_that_json_cannot_carry_are_an_error_not_a_wrong_merge() {
        fn nan(_: &ExperimentParams) -> Result<ExperimentResult, ExperimentError> {
            trials(2, |_| Ok(f64::NAN))?;
            Ok(ExperimentResult::default())
        }
        let spec = ExperimentSpec {
            name: "nan",
            about: "",
            run: nan,
        };
        let e = run_shard(&spec, &params(1, 1), Shard::whole()).unwrap_err();
        assert!(
            matches!(e, ExperimentError::Internal(ref m) if m.contains("trial 0")),
            "{e}"
        );
    }
}
