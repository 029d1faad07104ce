//! Simulation time to log time: seconds (f64) to integer nanoseconds, and back.
//!
//! Log times are simulation times, never the wall clock (DESIGN.md, "MCAP"). A run starts at
//! t = 0, so log time 0 ns is the start of the simulation; Foxglove shows it as 1970-01-01,
//! which is the honest reading of "0 s since the start".

use foxglove::messages::Timestamp;

/// The largest simulation time a log can hold: foxglove's `Timestamp` keeps seconds in a `u32`.
pub const MAX_SECONDS: f64 = 4_294_967_296.0;

/// Converts a simulation time in seconds to nanoseconds, rounding to the nearest nanosecond.
///
/// Returns `None` for a negative, non-finite or too large time (≥ [`MAX_SECONDS`]). Rounding
/// (not truncation) makes `k·dt` for a timestep like 1/240 s land on the nanosecond nearest the
/// exact value, so two steps never collide and the stamps do not drift by one.
///
/// ```
/// use tabletop::log::seconds_to_nanos;
/// assert_eq!(seconds_to_nanos(1.5), Some(1_500_000_000));
/// assert_eq!(seconds_to_nanos(100.0 / 240.0), Some(416_666_667));
/// assert_eq!(seconds_to_nanos(-1.0), None);
/// assert_eq!(seconds_to_nanos(f64::NAN), None);
/// ```
pub fn seconds_to_nanos(t: f64) -> Option<u64> {
    // NaN fails the range test too.
    if !(0.0..MAX_SECONDS).contains(&t) {
        return None;
    }
    // t < 2^32 s, so t·1e9 < 4.3e18 < u64::MAX (1.8e19): the cast cannot saturate.
    Some((t * 1e9).round() as u64)
}

/// Converts a log time in nanoseconds to seconds.
pub fn nanos_to_seconds(ns: u64) -> f64 {
    // Split to keep full precision for long runs: the integer part is exact in f64.
    (ns / 1_000_000_000) as f64 + (ns % 1_000_000_000) as f64 * 1e-9
}

/// The foxglove `Timestamp` for a log time, exactly the same instant (seconds and nanoseconds).
pub(crate) fn timestamp(ns: u64) -> Timestamp {
    // ns < 2^32·1e9, so the seconds fit a u32 and the nanoseconds are already normalised.
    Timestamp::new((ns / 1_000_000_000) as u32, (ns % 1_000_000_000) as u32)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn steps_of_a_fixed_timestep_round_to_the_nearest_nanosecond() {
        // Oracle: exact rational k·1e9/240 rounded half-up in integer arithmetic.
        for k in 0u64..100_000 {
            let t = k as f64 / 240.0;
            let exact = (k * 1_000_000_000 * 2 + 240) / (2 * 240);
            assert_eq!(seconds_to_nanos(t), Some(exact), "k = {k}");
        }
    }

    #[test]
    fn out_of_range_times_are_refused() {
        for t in [
            -1e-12,
            -1.0,
            f64::NAN,
            f64::INFINITY,
            f64::NEG_INFINITY,
            MAX_SECONDS,
        ] {
            assert_eq!(seconds_to_nanos(t), None, "t = {t}");
        }
        assert!(seconds_to_nanos(MAX_SECONDS - 1.0).is_some());
    }

    #[test]
    fn timestamp_is_the_same_instant() {
        for ns in [0, 1, 999_999_999, 1_000_000_000, 4_294_967_295_999_999_999] {
            let ts = timestamp(ns);
            assert_eq!(ts.sec() as u64 * 1_000_000_000 + ts.nsec() as u64, ns);
        }
        assert_eq!(nanos_to_seconds(1_500_000_000), 1.5);
    }
}
