//! Strength intervals on one pitch (thesis §6.6): the boundaries between grid points where a
//! check changes, refined by bisection, and the intersection of the two checks' intervals.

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

/// Intervals of the grid where `flags` hold, with each edge refined by bisection.
pub fn refine(grid: &[f64], flags: &[bool], tol: f64, mut ok: impl FnMut(f64) -> bool) -> Intervals {
    let mut out = Vec::new();
    let mut start: Option<f64> = None;
    for (k, (pair, fl)) in grid.windows(2).zip(flags.windows(2)).enumerate() {
        if k == 0 && fl[0] {
            start = Some(pair[0]);
        }
        if fl[1] != fl[0] {
            let edge = bisect(pair[0], pair[1], fl[0], tol, &mut ok);
            if fl[1] {
                start = Some(edge);
            } else if let Some(s0) = start.take() {
                out.push([s0, edge]);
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
