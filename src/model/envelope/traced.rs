//! The traced slice: the grid scan's flags at a fraction of its margin evaluations.
//!
//! The grid scan evaluates both checks at every strength grid point of every pitch. Here the
//! (expensive, traction) check is evaluated on a coarse safety scan (every [`COARSE`]-th grid
//! point, the "knots"), and more grid points only where a boundary can lie:
//!
//! * traced from the neighbouring pitch: its boundary's grid bracket (k − 1, k) is evaluated;
//!   if the check still changes there, that is the bracket (two evaluations); if not, and the
//!   coarse cell around it shows no change at its ends either (the boundary's interval may have
//!   narrowed to less than a cell, or a narrow gap closed), the whole cell is evaluated;
//! * where a knot's margin is not finite, its cells throughout;
//! * where two neighbouring evaluated points differ, the grid points between them are
//!   bisected (on grid indices) down to one grid step.
//!
//! What this guarantees: every evaluated grid point has the grid scan's flag (the same margin
//! on the same soil state), and every change between neighbouring grid points that the flags
//! show lies between two evaluated points, so it is the grid scan's bracket. A feature (an
//! interval where the check holds, or a gap where it fails) is missed only if it lies strictly
//! between two evaluated points of the same state, at most [`COARSE`] grid steps apart: every
//! feature at least [`COARSE`] grid steps wide is found, the narrower ones where they are traced
//! from a neighbouring pitch ([`resolution`]). (A near-zero test on the measured local slope,
//! tried before, is no guarantee on a sawtooth margin that jumps, and it cost more evaluations
//! than the knots.) The grid scan itself finds features narrower than one grid
//! step only where a grid point happens to fall in them.

/// Grid points per coarse cell of the safety scan.
pub const COARSE: usize = 10;

/// The guaranteed resolution on a strength grid of step `grid_step`: every interval and gap at
/// least this wide is found (see the module doc).
pub fn resolution(grid_step: f64) -> f64 {
    COARSE as f64 * grid_step
}

/// The coarse cell that holds the grid bracket (k − 1, k).
pub fn cell_of(k: usize) -> usize {
    k.saturating_sub(1) / COARSE
}

/// The check's flags on a grid: `flags[k]` is margin ≥ 0 at point k; `values[k]` the margin
/// where it was evaluated.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct LazyFlags {
    pub flags: Vec<bool>,
    pub values: Vec<Option<f64>>,
}

impl LazyFlags {
    /// Whether grid point k was evaluated.
    pub fn evaluated(&self, k: usize) -> bool {
        self.values.get(k).is_some_and(Option::is_some)
    }

    /// Evaluates both points of the grid bracket (k − 1, k) where they were not, keeping the
    /// values; whether they have the flags given them. False for a bracket off the grid.
    pub fn confirm(&mut self, k: usize, mut margin: impl FnMut(usize) -> f64) -> bool {
        if k == 0 || k >= self.flags.len() {
            return false;
        }
        for i in [k - 1, k] {
            // i < flags.len() = values.len() (checked above).
            if self.values[i].is_none() {
                let m = margin(i);
                self.values[i] = Some(m);
                if (m >= 0.0) != self.flags[i] {
                    return false;
                }
            }
        }
        true
    }
}

/// The check's flags (margin ≥ 0) at every point of a grid of `len` points, evaluating
/// `margin(k)` only where a boundary can lie (see the module doc). `hints` are the grid
/// indices `k` of the neighbouring pitches' boundaries (between `k − 1` and `k`).
pub fn lazy_flags(len: usize, hints: &[usize], margin: impl FnMut(usize) -> f64) -> LazyFlags {
    lazy_flags_with_probes(len, hints, &[], margin)
}

/// [`lazy_flags`], and also both points of every grid bracket (k − 1, k) in `probes`: where the
/// model knows the margin jumps (an element's grouser leaving the soil, see
/// `PitchCase::traction_knots`), so that a pocket beside the jump is found as the grid scan
/// finds it, however narrow against the coarse scan.
pub fn lazy_flags_with_probes(
    len: usize,
    hints: &[usize],
    probes: &[usize],
    mut margin: impl FnMut(usize) -> f64,
) -> LazyFlags {
    let mut val: Vec<Option<f64>> = vec![None; len];
    if len < 2 {
        for (k, v) in val.iter_mut().enumerate() {
            *v = Some(margin(k));
        }
        return finish(val);
    }
    // Every index below is < len = val.len(): knots are, cells c < knots.len() − 1 have
    // knots[c + 1], and the bisection and hint indices lie between two of them.
    let mut knots: Vec<usize> = (0..len).step_by(COARSE).collect();
    if knots.last() != Some(&(len - 1)) {
        knots.push(len - 1);
    }
    let mut eval = |k: usize, val: &mut Vec<Option<f64>>| -> f64 {
        match val[k] {
            Some(m) => m,
            None => {
                let m = margin(k);
                val[k] = Some(m);
                m
            }
        }
    };
    for &k in &knots {
        eval(k, &mut val);
    }
    for &k in probes {
        if (1..len).contains(&k) {
            eval(k - 1, &mut val);
            eval(k, &mut val);
        }
    }
    let cells = knots.len() - 1;
    let mut filled = vec![false; cells];
    // A change, or a value that is not finite (then the cell is evaluated throughout).
    let differ = |a: f64, b: f64| !(a.is_finite() && b.is_finite()) || (a >= 0.0) != (b >= 0.0);
    for &k in hints {
        if !(1..len).contains(&k) {
            continue;
        }
        let (m0, m1) = (eval(k - 1, &mut val), eval(k, &mut val));
        let c = cell_of(k).min(cells - 1);
        if differ(m0, m1) || filled[c] {
            continue;
        }
        let (a, b) = (knots[c], knots[c + 1]);
        if !differ(eval(a, &mut val), eval(b, &mut val)) {
            for j in a + 1..b {
                eval(j, &mut val);
            }
            filled[c] = true;
        }
    }
    // A margin that is not finite at a knot: evaluate its cells throughout.
    for c in 0..cells {
        let (a, b) = (knots[c], knots[c + 1]);
        let finite = |k: usize| val[k].is_some_and(f64::is_finite);
        if !(filled[c] || finite(a) && finite(b)) {
            for j in a + 1..b {
                eval(j, &mut val);
            }
            filled[c] = true;
        }
    }
    // Bisect on grid indices between neighbouring evaluated points that differ, down to
    // neighbouring grid points; each discarded part has ends of one state.
    let mut prev: Option<usize> = None;
    for k in 0..len {
        if val[k].is_none() {
            continue;
        }
        if let Some(j) = prev {
            let (mut lo, mut hi) = (j, k);
            let flag = |m: Option<f64>| m.is_some_and(|m| m >= 0.0);
            let f_lo = flag(val[j]);
            if f_lo != flag(val[k]) {
                while hi > lo + 1 {
                    let mid = (lo + hi) / 2;
                    if flag(Some(eval(mid, &mut val))) != f_lo {
                        hi = mid;
                    } else {
                        lo = mid;
                    }
                }
            }
        }
        prev = Some(k);
    }
    finish(val)
}

/// Unevaluated points lie between two evaluated ones of the same state and take it.
fn finish(val: Vec<Option<f64>>) -> LazyFlags {
    let mut flags = Vec::with_capacity(val.len());
    let mut last = false;
    for v in &val {
        if let Some(m) = v {
            last = *m >= 0.0;
        }
        flags.push(last);
    }
    LazyFlags { flags, values: val }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn full(len: usize, f: impl Fn(usize) -> f64) -> Vec<bool> {
        (0..len).map(|k| f(k) >= 0.0).collect()
    }

    #[test]
    fn a_smooth_margin_needs_few_evaluations() {
        // A straight line through zero at 37.5: the knots, then the bisection points in the
        // cell that holds the root (⌈log2 COARSE⌉ at most); nothing else.
        let f = |k: usize| k as f64 - 37.5;
        let mut n = 0;
        let flags = lazy_flags(111, &[], |k| {
            n += 1;
            f(k)
        });
        assert_eq!(flags.flags, full(111, f));
        let knots = 110usize.div_ceil(COARSE) + 1;
        let bisection = (COARSE as f64).log2().ceil() as usize;
        assert!(n <= knots + bisection, "{n} evaluations");
    }

    #[test]
    fn features_a_cell_wide_are_found_narrower_ones_may_not_be() {
        // A gap of COARSE grid points always holds a knot: found, with its exact edges.
        let wide = |k: usize| if (40..40 + COARSE).contains(&k) { -1.0 } else { 1.0 };
        assert_eq!(lazy_flags(111, &[], wide).flags, full(111, wide));
        let wide = |k: usize| if (43..43 + COARSE).contains(&k) { -1.0 } else { 1.0 };
        assert_eq!(lazy_flags(111, &[], wide).flags, full(111, wide));
        // The limit of the coarse scan: a one-point dip between knots, with no boundary at the
        // neighbouring pitch, is missed.
        let dip = |k: usize| if k == 42 { -1.0 } else { 0.5 + 0.01 * k as f64 };
        assert_ne!(lazy_flags(111, &[], dip).flags, full(111, dip));
    }

    #[test]
    fn a_previous_boundary_is_traced_even_far_from_zero() {
        // A spike to positive at 21 from a margin of −100: only the hint finds it.
        let f = |k: usize| if k == 21 { 1.0 } else { -100.0 };
        assert_ne!(lazy_flags(111, &[], f).flags, full(111, f));
        assert_eq!(lazy_flags(111, &[21, 22], f).flags, full(111, f));
    }

    #[test]
    fn non_finite_margins_are_evaluated_around() {
        // A NaN at a knot fails the check (as in the grid scan); the cells beside it are
        // evaluated throughout.
        let (nan, len) = (COARSE, 3 * COARSE);
        let f = |k: usize| {
            if k == nan {
                f64::NAN
            } else if k == nan + 2 {
                -1.0
            } else {
                1.0
            }
        };
        assert_eq!(lazy_flags(len, &[], f).flags, full(len, f));
        let flags = lazy_flags(len, &[], |k| if k == nan { f64::NEG_INFINITY } else { 1.0 }).flags;
        assert!(!flags[nan] && flags[nan - 1] && flags[nan + 1]);
    }

    #[test]
    fn a_probe_finds_a_pocket_beside_a_jump() {
        // A one-point pocket at 44 beside a jump at 45: the coarse scan misses it, a probe at the
        // jump's bracket (44, 45) finds it with its edges.
        let f = |k: usize| if k == 44 { 1.0 } else { -1.0 };
        assert_ne!(lazy_flags(111, &[], f).flags, full(111, f));
        assert_eq!(lazy_flags_with_probes(111, &[], &[45], f).flags, full(111, f));
    }

    #[test]
    fn short_grids() {
        assert_eq!(lazy_flags(1, &[], |_| 1.0).flags, vec![true]);
        assert_eq!(lazy_flags(3, &[5], |k| k as f64 - 1.0).flags, vec![false, true, true]);
    }
}
