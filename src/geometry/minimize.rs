//! One-dimensional minimisation.

/// The minimiser of a unimodal `f` on [lo, hi] by golden-section search: the midpoint of the
/// bracket after `iters` steps (each shrinks it by 0.618). `None` as soon as `f` returns a value
/// that is not finite.
///
/// ```
/// use tabletop::geometry::golden_section_min;
/// let x = golden_section_min(|x| (x - 0.3) * (x - 0.3), 0.0, 1.0, 80).unwrap();
/// assert!((x - 0.3).abs() < 1e-9);
/// ```
pub fn golden_section_min(
    mut f: impl FnMut(f64) -> f64,
    lo: f64,
    hi: f64,
    iters: usize,
) -> Option<f64> {
    let g = 0.5 * (5f64.sqrt() - 1.0);
    let (mut a, mut b) = (lo, hi);
    let (mut c, mut e) = (b - g * (b - a), a + g * (b - a));
    let (mut fc, mut fe) = (f(c), f(e));
    for _ in 0..iters {
        if !(fc.is_finite() && fe.is_finite()) {
            return None;
        }
        if fc < fe {
            b = e;
            e = c;
            fe = fc;
            c = b - g * (b - a);
            fc = f(c);
        } else {
            a = c;
            c = e;
            fc = fe;
            e = a + g * (b - a);
            fe = f(e);
        }
    }
    Some(0.5 * (a + b))
}
