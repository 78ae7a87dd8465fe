//! Strength intervals on one pitch (thesis §6.6): the boundaries between grid points where a
//! check changes, refined by bisection (from the check's sign) or by a bracketed false
//! position (from the margin's value), and the intersection of the two checks' intervals.

/// Sorted, disjoint closed intervals.
pub type Intervals = Vec<[f64; 2]>;

/// Bisect the boundary between `lo` (state `ok_lo`) and `hi` (the other state) of `ok`;
/// `lo` may lie above `hi`. Stops when the bracket is at most `tol` wide and returns its middle.
pub fn bisect(mut lo: f64, mut hi: f64, ok_lo: bool, tol: f64, ok: &mut impl FnMut(f64) -> bool) -> f64 {
    while (hi - lo).abs() > tol {
        let mid = 0.5 * (lo + hi);
        if ok(mid) == ok_lo {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    0.5 * (lo + hi)
}

/// Intervals of the grid where `flags` hold; `edge(k, [x_k, x_k+1], [flag_k, flag_k+1])`
/// places each boundary between grid points k and k + 1 where the flag changes.
fn intervals_on_grid(
    grid: &[f64],
    flags: &[bool],
    mut edge: impl FnMut(usize, [f64; 2], [bool; 2]) -> f64,
) -> Intervals {
    let mut out = Vec::new();
    let mut start: Option<f64> = None;
    for (k, (pair, fl)) in grid.windows(2).zip(flags.windows(2)).enumerate() {
        if k == 0 && fl[0] {
            start = Some(pair[0]);
        }
        if fl[1] != fl[0] {
            let e = edge(k, [pair[0], pair[1]], [fl[0], fl[1]]);
            if fl[1] {
                start = Some(e);
            } else if let Some(s0) = start.take() {
                out.push([s0, e]);
            }
        }
    }
    if grid.len() == 1 && flags.first() == Some(&true) {
        start = Some(grid[0]);
    }
    if let (Some(s0), Some(&last)) = (start, grid.last()) {
        out.push([s0, last]);
    }
    out
}

/// Intervals of the grid where `flags` hold, with each edge refined by bisection.
pub fn refine(grid: &[f64], flags: &[bool], tol: f64, mut ok: impl FnMut(f64) -> bool) -> Intervals {
    intervals_on_grid(grid, flags, |_, pair, fl| bisect(pair[0], pair[1], fl[0], tol, &mut ok))
}

/// A check holds where its margin is ≥ 0 (NaN fails, as in the grid scan).
pub fn holds(m: f64) -> bool {
    m >= 0.0
}

/// The boundary of `holds(margin(x))` between `lo` (margin `m_lo`) and `hi > lo` (margin
/// `m_hi`, the other state), from the margins' values. Each round takes an estimate x and
/// probes x − h and x + h (h = 0.45·tol), so that a good estimate closes the bracket to
/// 0.9·tol in two evaluations (bisection from 1 grid step to 0.02 takes six). The estimate is
/// the false position of the bracket's ends in the first round, then, where both probes fell
/// on one side, the secant through the two probes (the local slope, a Newton step); after two
/// rounds that did not halve the bracket (a kink or a jump of the sawtooth margin), the
/// midpoint. Stops when the bracket is at most `tol` wide and returns its middle, which then
/// lies within tol/2 of a sign change, as the bisection's does.
pub fn solve(
    mut lo: f64,
    mut m_lo: f64,
    mut hi: f64,
    mut m_hi: f64,
    tol: f64,
    margin: &mut impl FnMut(f64) -> f64,
) -> f64 {
    let ok_lo = holds(m_lo);
    let h = 0.45 * tol;
    let mut slow = 0;
    let mut local: Option<[(f64, f64); 2]> = None;
    while hi - lo > tol {
        let w = hi - lo;
        let estimate = match local {
            _ if slow >= 2 => f64::NAN,
            Some([(x1, m1), (x2, m2)]) => x2 - m2 * (x2 - x1) / (m2 - m1),
            None => lo - m_lo * w / (m_hi - m_lo),
        };
        let x = if estimate.is_finite() {
            estimate
        } else {
            slow = 0;
            0.5 * (lo + hi)
        };
        // An estimate within 0.8·tol of an end: one probe 0.9·tol from that end closes the
        // bracket if the estimate is right to 0.1·tol.
        if x <= lo + 0.8 * tol || x >= hi - 0.8 * tol {
            let near_lo = x <= lo + 0.8 * tol;
            let p = if near_lo { lo + 0.9 * tol } else { hi - 0.9 * tol };
            let m = margin(p);
            let end = if near_lo { (lo, m_lo) } else { (hi, m_hi) };
            local = None;
            if holds(m) == ok_lo {
                (lo, m_lo) = (p, m);
                if near_lo {
                    local = Some([end, (p, m)]);
                }
            } else {
                (hi, m_hi) = (p, m);
                if !near_lo {
                    local = Some([(p, m), end]);
                }
            }
            if hi - lo > 0.5 * w {
                slow += 1;
            }
            continue;
        }
        // hi − lo > tol > 2h, so the clamp's range is not empty.
        let x = x.clamp(lo + h, hi - h);
        let (p1, p2) = (x - h, x + h);
        let m1 = margin(p1);
        local = None;
        if holds(m1) != ok_lo {
            (hi, m_hi) = (p1, m1);
        } else {
            (lo, m_lo) = (p1, m1);
            let m2 = margin(p2);
            if holds(m2) != ok_lo {
                (hi, m_hi) = (p2, m2);
            } else {
                (lo, m_lo) = (p2, m2);
                local = Some([(p1, m1), (p2, m2)]);
            }
        }
        if hi - lo > 0.5 * w {
            slow += 1;
        }
    }
    0.5 * (lo + hi)
}

/// Intervals where a check holds on a grid, from the flag at its first point, the grid indices
/// `k` of its changes (between k − 1 and k, ascending) and the margins at both ends of each
/// change (`value(k)`, as [`super::traced::LazyFlags`] keeps them), each edge refined by
/// [`solve`] from those values. Only the changes are walked, not the grid.
pub fn refine_changes(
    grid: &[f64],
    first: bool,
    changes: &[usize],
    value: impl Fn(usize) -> Option<f64>,
    tol: f64,
    mut margin: impl FnMut(f64) -> f64,
) -> Intervals {
    let mut out = Vec::new();
    let mut start = if first { grid.first().copied() } else { None };
    let mut state = first;
    for &k in changes {
        let (Some(&x0), Some(&x1)) = (k.checked_sub(1).and_then(|i| grid.get(i)), grid.get(k)) else {
            continue;
        };
        let fl = [state, !state];
        let (m0, m1) = (value(k - 1).unwrap_or(f64::NAN), value(k).unwrap_or(f64::NAN));
        // A change between known values: NaN (not expected, as lazy_flags evaluates both ends
        // of every change) falls back to the midpoint estimate inside `solve`.
        let (m0, m1) = if m0.is_finite() && m1.is_finite() {
            (m0, m1)
        } else {
            (if fl[0] { 1.0 } else { -1.0 }, if fl[1] { 1.0 } else { -1.0 })
        };
        let e = solve(x0, m0, x1, m1, tol, &mut margin);
        state = fl[1];
        if state {
            start = Some(e);
        } else if let Some(s0) = start.take() {
            out.push([s0, e]);
        }
    }
    if let (Some(s0), Some(&last)) = (start, grid.last()) {
        out.push([s0, last]);
    }
    out
}

/// Grid indices `k` where `flags[k - 1] != flags[k]`: where the boundaries lie on the grid.
pub fn changes(flags: &[bool]) -> Vec<usize> {
    flags
        .windows(2)
        .enumerate()
        .filter(|(_, w)| w[0] != w[1])
        .map(|(k, _)| k + 1)
        .collect()
}

/// The intersection of two interval lists.
pub fn intersect(a: &Intervals, b: &Intervals) -> Intervals {
    let mut out = Vec::new();
    let (mut i, mut j) = (0, 0);
    while let (Some(x), Some(y)) = (a.get(i), b.get(j)) {
        let lo = x[0].max(y[0]);
        let hi = x[1].min(y[1]);
        if hi > lo {
            out.push([lo, hi]);
        }
        if x[1] < y[1] {
            i += 1;
        } else {
            j += 1;
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn refine_finds_edges_within_tolerance() {
        let grid: Vec<f64> = (0..=10).map(|k| k as f64).collect();
        let f = |x: f64| (2.3..=7.6).contains(&x);
        let flags: Vec<bool> = grid.iter().map(|&x| f(x)).collect();
        let iv = refine(&grid, &flags, 0.01, f);
        assert_eq!(iv.len(), 1);
        assert!((iv[0][0] - 2.3).abs() < 0.01 && (iv[0][1] - 7.6).abs() < 0.01, "{iv:?}");
    }

    #[test]
    fn refine_keeps_open_ends_and_several_intervals() {
        let grid: Vec<f64> = (0..=10).map(|k| k as f64).collect();
        let f = |x: f64| x < 1.5 || (4.2..6.5).contains(&x);
        let flags: Vec<bool> = grid.iter().map(|&x| f(x)).collect();
        let iv = refine(&grid, &flags, 0.01, f);
        assert_eq!(iv.len(), 2, "{iv:?}");
        assert_eq!(iv[0][0], 0.0);
        assert!((iv[1][1] - 6.5).abs() < 0.01);
    }

    #[test]
    fn refine_true_throughout_is_the_whole_axis() {
        let grid = [0.0, 1.0, 2.0];
        assert_eq!(refine(&grid, &[true; 3], 0.01, |_| true), vec![[0.0, 2.0]]);
        assert!(refine(&grid, &[false; 3], 0.01, |_| false).is_empty());
    }

    #[test]
    fn solve_closes_a_smooth_root_in_few_evaluations() {
        let m = |x: f64| (x - 3.3) * (1.0 + 0.2 * x);
        let mut n = 0;
        let mut f = |x: f64| {
            n += 1;
            m(x)
        };
        let r = solve(3.0, m(3.0), 4.0, m(4.0), 0.02, &mut f);
        assert!((r - 3.3).abs() <= 0.01, "{r}");
        assert!(n <= 3, "{n} evaluations");
    }

    #[test]
    fn solve_finds_a_jump_within_tolerance() {
        // A step (a shear-mode switch) at 0.737: the false position is far off, halving saves it.
        let mut f = |x: f64| if x < 0.737 { -5.0 } else { 0.01 };
        let r = solve(0.0, -5.0, 1.0, 0.01, 0.02, &mut f);
        assert!((r - 0.737).abs() <= 0.01, "{r}");
        let mut g = |x: f64| if x < 0.2 { 1.0 } else { -1.0 };
        let r = solve(0.0, 1.0, 1.0, -1.0, 0.02, &mut g);
        assert!((r - 0.2).abs() <= 0.01, "{r}");
    }

    #[test]
    fn refine_changes_equals_refine_on_smooth_margins() {
        // One interval inside the grid; two, one open at the top; one from the axis' start.
        let grid: Vec<f64> = (0..=20).map(|k| k as f64).collect();
        type Case = (fn(f64) -> f64, &'static [[f64; 2]]);
        let cases: [Case; 3] = [
            (|x| (x - 2.3) * (7.6 - x), &[[2.3, 7.6]]),
            (|x| (x - 2.3) * (7.6 - x) * (12.2 - x), &[[2.3, 7.6], [12.2, 20.0]]),
            (|x| (3.1 - x) * (x + 9.4), &[[0.0, 3.1]]),
        ];
        for (m, want) in cases {
            let values: Vec<Option<f64>> = grid.iter().map(|&x| Some(m(x))).collect();
            let flags: Vec<bool> = grid.iter().map(|&x| holds(m(x))).collect();
            let a = refine_changes(&grid, flags[0], &changes(&flags), |k| values[k], 0.01, m);
            let b = refine(&grid, &flags, 0.01, |x| holds(m(x)));
            assert_eq!(a.len(), want.len(), "{a:?}");
            for ((x, y), w) in a.iter().zip(&b).zip(want) {
                for i in 0..2 {
                    assert!(
                        (x[i] - y[i]).abs() <= 0.01 && (x[i] - w[i]).abs() <= 0.005,
                        "{a:?} {b:?}"
                    );
                }
            }
        }
        // No changes: the whole axis or nothing; a one-point grid; no grid.
        assert_eq!(
            refine_changes(&[0.0, 1.0], true, &[], |_| None, 0.01, |_| 1.0),
            vec![[0.0, 1.0]]
        );
        assert!(refine_changes(&[0.0, 1.0], false, &[], |_| None, 0.01, |_| -1.0).is_empty());
        assert_eq!(
            refine_changes(&[5.0], true, &[], |_| None, 0.01, |_| 1.0),
            vec![[5.0, 5.0]]
        );
        assert!(refine_changes(&[], true, &[], |_| None, 0.01, |_| 1.0).is_empty());
    }

    #[test]
    fn changes_name_the_upper_grid_index() {
        assert_eq!(changes(&[false, true, true, false]), vec![1, 3]);
        assert!(changes(&[true, true]).is_empty());
    }

    #[test]
    fn intersect_intervals() {
        let a = vec![[0.0, 5.0], [7.0, 10.0]];
        let b = vec![[3.0, 8.0]];
        assert_eq!(intersect(&a, &b), vec![[3.0, 5.0], [7.0, 8.0]]);
    }
}
