//! The traced slice: the grid scan's result at a fraction of its margin evaluations.
//!
//! The grid scan evaluates both checks at every strength grid point of every pitch. Here a
//! check is evaluated on a coarse safety scan (every [`COARSE`]-th grid point), and a coarse
//! cell is filled in to every grid point only where a boundary can lie in it:
//!
//! * the check differs at the cell's two ends (a boundary is inside);
//! * the previous pitch had a boundary in the cell (the boundary is traced from there, so an
//!   interval that narrows and vanishes between coarse points is still followed);
//! * the margin is near zero for its local slope: a margin of one sign at both ends can only
//!   change sign inside if |m_a| + |m_b| ≤ slope · width; the slope is the steepest measured
//!   between neighbouring evaluated points in this cell and the two beside it, times
//!   [`SLOPE_SAFETY`]. A filled cell's finer slopes feed its neighbours' tests again, until no
//!   cell is added. This is the safety net that finds a mobile interval appearing.
//!
//! Between the ends of a cell not filled in the check holds or fails throughout, as it does at
//! both ends. On the resulting grid flags the same bisection as the grid scan's refines every
//! boundary to the tolerance, so where both see the same flags both give the same edges.

/// Grid points per coarse cell of the safety scan.
pub const COARSE: usize = 4;
/// Factor on the measured local slope in the near-zero test.
pub const SLOPE_SAFETY: f64 = 2.0;

/// The coarse cell that holds the grid bracket (k − 1, k).
pub fn cell_of(k: usize) -> usize {
    k.saturating_sub(1) / COARSE
}

/// The check's flags on a grid: `flags[k]` is margin ≥ 0 at point k; `filled[c]` says that
/// coarse cell c was evaluated at every grid point.
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct LazyFlags {
    pub flags: Vec<bool>,
    pub filled: Vec<bool>,
}

impl LazyFlags {
    /// Whether the grid bracket (k − 1, k) was evaluated at both points.
    pub fn knows(&self, k: usize) -> bool {
        self.filled.get(cell_of(k)).copied().unwrap_or(false)
    }
}

/// The check's flags (margin ≥ 0) at every point of a grid of `len` points, evaluating
/// `margin(k)` only where a boundary can lie (see the module doc). `hints` are the grid
/// indices `k` of the neighbouring pitches' boundaries (between `k − 1` and `k`).
pub fn lazy_flags(len: usize, hints: &[usize], mut margin: impl FnMut(usize) -> f64) -> LazyFlags {
    if len < 2 {
        return LazyFlags {
            flags: (0..len).map(|k| margin(k) >= 0.0).collect(),
            filled: vec![true; len.saturating_sub(1)],
        };
    }
    let mut knots: Vec<usize> = (0..len).step_by(COARSE).collect();
    if knots.last() != Some(&(len - 1)) {
        knots.push(len - 1);
    }
    let mut val: Vec<Option<f64>> = vec![None; len];
    for &k in &knots {
        val[k] = Some(margin(k));
    }
    // Indexing below cannot fail: every knot is < len (= val.len()), and every cell index c
    // is < cells = knots.len() − 1, so knots[c + 1] exists.
    let cells = knots.len() - 1;
    let mut filled = vec![false; cells];
    let mut fill = |c: usize, val: &mut Vec<Option<f64>>, filled: &mut Vec<bool>| {
        filled[c] = true;
        let (a, b) = (knots[c], knots[c + 1]);
        for (k, v) in val.iter_mut().enumerate().take(b).skip(a + 1) {
            *v = Some(margin(k));
        }
    };
    for &k in hints {
        if (1..len).contains(&k) {
            // The bracket (k − 1, k) lies in the cell that starts at or below k − 1.
            let c = cell_of(k).min(cells - 1);
            if !filled[c] {
                fill(c, &mut val, &mut filled);
            }
        }
    }
    loop {
        let mut added = false;
        for c in 0..cells {
            if filled[c] {
                continue;
            }
            let (a, b) = (knots[c], knots[c + 1]);
            let (ma, mb) = (val[a].unwrap_or(f64::NAN), val[b].unwrap_or(f64::NAN));
            let need = if !(ma.is_finite() && mb.is_finite()) || (ma >= 0.0) != (mb >= 0.0) {
                true
            } else {
                let lo = knots[c.saturating_sub(1)];
                let hi = knots[(c + 2).min(cells)];
                let slope = steepest(&val[lo..=hi]);
                ma.abs() + mb.abs() <= SLOPE_SAFETY * slope * (b - a) as f64
            };
            if need {
                fill(c, &mut val, &mut filled);
                added = true;
            }
        }
        if !added {
            break;
        }
    }
    // Unfilled interiors take their cell's (common) end state.
    let mut flags = Vec::with_capacity(len);
    let mut last = false;
    for v in &val {
        if let Some(m) = v {
            last = *m >= 0.0;
        }
        flags.push(last);
    }
    LazyFlags { flags, filled }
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
        let steep = |k: usize| if k == 42 { -1.0 } else { 45.5 - k as f64 };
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
