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
//! * near zero for its local slope: a margin of one sign at both ends of a cell can only
//!   change sign inside if |m_a| + |m_b| ≤ slope · width; the slope is the steepest measured
//!   between neighbouring evaluated points in this cell and the two beside it, times
//!   [`SLOPE_SAFETY`]; such a cell is evaluated throughout (a safety net, not a guarantee: the
//!   sawtooth margin can jump);
//! * where two neighbouring evaluated points differ, the grid points between them are
//!   bisected (on grid indices) down to one grid step.
//!
//! What this guarantees: every evaluated grid point has the grid scan's flag (the same margin
//! on the same soil state), and every change between neighbouring grid points that the flags
//! show lies between two evaluated points, so it is the grid scan's bracket. A feature (an
//! interval where the check holds, or a gap where it fails) is missed only if it lies strictly
//! between two evaluated points of the same state, at most [`COARSE`] grid steps apart: every
//! feature at least [`COARSE`] grid steps wide is found, the narrower ones where they are traced
//! or near zero ([`resolution`]). The grid scan itself finds features narrower than one grid
//! step only where a grid point happens to fall in them.

/// Grid points per coarse cell of the safety scan.
pub const COARSE: usize = 8;
/// Factor on the measured local slope in the near-zero test.
pub const SLOPE_SAFETY: f64 = 1.0;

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
}

/// The check's flags (margin ≥ 0) at every point of a grid of `len` points, evaluating
/// `margin(k)` only where a boundary can lie (see the module doc). `hints` are the grid
/// indices `k` of the neighbouring pitches' boundaries (between `k − 1` and `k`).
pub fn lazy_flags(len: usize, hints: &[usize], mut margin: impl FnMut(usize) -> f64) -> LazyFlags {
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
    let cells = knots.len() - 1;
    let mut filled = vec![false; cells];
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
    loop {
        let mut added = false;
        // Near zero for the local slope, or not finite: evaluate the whole cell.
        for c in 0..cells {
            if filled[c] {
                continue;
            }
            let (a, b) = (knots[c], knots[c + 1]);
            let (ma, mb) = (val[a].unwrap_or(f64::NAN), val[b].unwrap_or(f64::NAN));
            let need = if !(ma.is_finite() && mb.is_finite()) {
                true
            } else if (ma >= 0.0) != (mb >= 0.0) {
                false
            } else {
                let lo = knots[c.saturating_sub(1)];
                let hi = knots[(c + 2).min(cells)];
                let slope = steepest(&val[lo..=hi]);
                ma.abs() + mb.abs() <= SLOPE_SAFETY * slope * (b - a) as f64
            };
            if need {
                for j in a + 1..b {
                    eval(j, &mut val);
                }
                filled[c] = true;
                added = true;
            }
        }
        // Bisect on grid indices between neighbouring evaluated points that differ.
        let mut prev: Option<(usize, f64)> = None;
        let mut k = 0;
        while k < len {
            if let Some(m) = val[k] {
                if let Some((j, p)) = prev {
                    if k > j + 1 && differ(p, m) {
                        eval((j + k) / 2, &mut val);
                        added = true;
                        // Go on from j: the new point splits (j, k).
                        prev = None;
                        k = j;
                        continue;
                    }
                }
                prev = Some((k, m));
            }
            k += 1;
        }
        if !added {
            break;
        }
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

/// The steepest change per grid step between neighbouring evaluated points; infinite where a
/// value is not finite (then everything near it is filled in).
fn steepest(val: &[Option<f64>]) -> f64 {
    let mut prev: Option<(usize, f64)> = None;
    let mut s = 0.0f64;
    for (k, v) in val.iter().enumerate() {
        if let Some(m) = *v {
            if let Some((j, p)) = prev {
                let d = ((m - p) / (k - j) as f64).abs();
                s = if d.is_nan() { f64::INFINITY } else { s.max(d) };
            }
            prev = Some((k, m));
        }
    }
    s
}

#[cfg(test)]
mod tests {
    use super::*;

    fn full(len: usize, f: impl Fn(usize) -> f64) -> Vec<bool> {
        (0..len).map(|k| f(k) >= 0.0).collect()
    }

    #[test]
    fn a_smooth_margin_needs_few_evaluations() {
        // A straight line through zero at 37.5: the cell holding the root is filled, plus the
        // cells whose ends are within 2·slope·4 of zero.
        let f = |k: usize| k as f64 - 37.5;
        let mut n = 0;
        let flags = lazy_flags(111, &[], |k| {
            n += 1;
            f(k)
        });
        assert_eq!(flags.flags, full(111, f));
        assert!(n < 50, "{n} evaluations");
    }

    #[test]
    fn a_dip_near_zero_is_found_but_not_one_on_a_flat_margin() {
        // Near zero where the margin falls steeply nearby: the cell is filled in.
        let steep = |k: usize| if k == 42 { -1.0 } else { 50.5 - k as f64 };
        assert_eq!(lazy_flags(111, &[], steep).flags, full(111, steep));
        // The limit of any coarse scan: a one-point dip on a flat margin, with no boundary at
        // the neighbouring pitch, lies between coarse points that show no slope, and is missed.
        let flat = |k: usize| if k == 42 { -1.0 } else { 0.5 + 0.01 * k as f64 };
        assert_ne!(lazy_flags(111, &[], flat).flags, full(111, flat));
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
        // A NaN fails the check (as in the grid scan); the cells beside it are filled in.
        let f = |k: usize| {
            if k == 8 {
                f64::NAN
            } else if k == 10 {
                -1.0
            } else {
                1.0
            }
        };
        assert_eq!(lazy_flags(20, &[], f).flags, full(20, f));
        let flags = lazy_flags(20, &[], |k| if k == 8 { f64::NEG_INFINITY } else { 1.0 }).flags;
        assert!(!flags[8] && flags[7] && flags[9]);
    }

    #[test]
    fn short_grids() {
        assert_eq!(lazy_flags(1, &[], |_| 1.0).flags, vec![true]);
        assert_eq!(lazy_flags(3, &[5], |k| k as f64 - 1.0).flags, vec![false, true, true]);
    }
}
