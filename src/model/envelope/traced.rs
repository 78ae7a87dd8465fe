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

/// The check's flags on a grid of `len` points, kept sparse: the evaluated grid points in
/// ascending order with their margins and tags. An unevaluated point lies between two evaluated points
/// of the same state and takes it (see the module doc), so the flag at k is that of the last
/// evaluated point at or below k, and every change between neighbouring grid points lies
/// between two neighbouring evaluated points.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct LazyFlags {
    len: usize,
    /// (grid index, margin, tag): the tag is what the caller's margin function returned with
    /// the margin, kept for it ([`LazyFlags::tag`]; 0 where it keeps nothing).
    points: Vec<(usize, f64, u8)>,
}

/// A margin and the tag its caller keeps with it ([`LazyFlags::tag`]).
pub type Tagged = (f64, u8);

/// The dense cache of margins one slice evaluates, kept between slices so that no slice
/// allocates it (every entry is `None` between calls).
#[derive(Clone, Debug, Default)]
pub struct Scratch {
    values: Vec<Option<Tagged>>,
}

impl LazyFlags {
    /// The number of grid points.
    pub fn len(&self) -> usize {
        self.len
    }

    /// The flags of margins evaluated at every grid point (the grid scan's).
    pub fn dense(margins: &[Tagged]) -> LazyFlags {
        LazyFlags {
            len: margins.len(),
            points: margins.iter().enumerate().map(|(k, &(m, t))| (k, m, t)).collect(),
        }
    }

    /// Whether the grid has no points (the flags of a tipping pitch, or of the grid scan with
    /// its limits refined).
    pub fn is_empty(&self) -> bool {
        self.len == 0
    }

    /// Where grid point k is, or would be, in `points`.
    fn find(&self, k: usize) -> Result<usize, usize> {
        self.points.binary_search_by_key(&k, |p| p.0)
    }

    /// Whether grid point k was evaluated.
    pub fn evaluated(&self, k: usize) -> bool {
        self.find(k).is_ok()
    }

    /// The margin at grid point k where it was evaluated.
    pub fn value(&self, k: usize) -> Option<f64> {
        self.find(k).ok().and_then(|i| self.points.get(i)).map(|p| p.1)
    }

    /// The evaluated grid points strictly between a and b, ascending.
    pub fn evaluated_between(&self, a: usize, b: usize) -> impl Iterator<Item = usize> + '_ {
        let from = self.points.partition_point(|p| p.0 <= a);
        self.points
            .get(from..)
            .unwrap_or_default()
            .iter()
            .take_while(move |p| p.0 < b)
            .map(|p| p.0)
    }

    /// The tag kept with the margin at grid point k where it was evaluated.
    pub fn tag(&self, k: usize) -> Option<u8> {
        self.find(k).ok().and_then(|i| self.points.get(i)).map(|p| p.2)
    }

    /// The flag at grid point k (margin ≥ 0; NaN fails): its own where evaluated, else that of
    /// the last evaluated point below it; false below the first one (and off the grid's end,
    /// the last point's).
    pub fn flag(&self, k: usize) -> bool {
        let i = self.points.partition_point(|p| p.0 <= k);
        i.checked_sub(1)
            .and_then(|i| self.points.get(i))
            .is_some_and(|p| p.1 >= 0.0)
    }

    /// The flags at every grid point (what the grid scan would give where the module doc's
    /// guarantee holds).
    pub fn flags(&self) -> Vec<bool> {
        (0..self.len()).map(|k| self.flag(k)).collect()
    }

    /// [`LazyFlags::flags`] into `out` (cleared first), walking the evaluated points once.
    pub fn flags_into(&self, out: &mut Vec<bool>) {
        out.clear();
        let mut flag = false;
        let mut next = self.points.iter().peekable();
        for k in 0..self.len {
            while let Some(&(_, m, _)) = next.next_if(|p| p.0 <= k) {
                flag = m >= 0.0;
            }
            out.push(flag);
        }
    }

    /// Grid indices `k` where the flags of k − 1 and k differ, ascending: the boundaries. Only
    /// neighbouring evaluated points can differ, and those are neighbouring grid points.
    pub fn changes(&self) -> Vec<usize> {
        self.points
            .windows(2)
            .filter(|w| (w[0].1 >= 0.0) != (w[1].1 >= 0.0))
            .map(|w| w[1].0)
            .collect()
    }

    /// Evaluates both points of the grid bracket (k − 1, k) where they were not, keeping the
    /// values; whether they have the flags given them. False for a bracket off the grid.
    pub fn confirm(&mut self, k: usize, mut margin: impl FnMut(usize) -> Tagged) -> bool {
        if k == 0 || k >= self.len() {
            return false;
        }
        for i in [k - 1, k] {
            if let Err(at) = self.find(i) {
                let given = self.flag(i);
                let (m, tag) = margin(i);
                self.points.insert(at, (i, m, tag));
                if (m >= 0.0) != given {
                    return false;
                }
            }
        }
        true
    }
}

/// The margins evaluated so far in one call of [`lazy_flags_in`]: the scratch's dense cache
/// and the evaluated points in the order evaluated (sorted where the walk needs it).
struct Work<'a> {
    values: &'a mut Vec<Option<Tagged>>,
    evaluated: Vec<usize>,
}

impl Work<'_> {
    fn value(&self, k: usize) -> Option<f64> {
        self.values.get(k).copied().flatten().map(|v| v.0)
    }

    /// The margin at grid point `k` (NaN off the grid), evaluated once: the cached value, else
    /// `margin(k)`, kept. Inlined always: the app's wasm is built at opt-level "z", where this
    /// call was a twentieth of an envelope's instructions (callgrind, docs/performance.md).
    #[inline(always)]
    fn eval(&mut self, k: usize, len: usize, margin: &mut impl FnMut(usize) -> Tagged) -> f64 {
        match self.values.get_mut(k) {
            _ if k >= len => f64::NAN,
            Some(Some((m, _))) => *m,
            Some(v @ None) => {
                let (m, tag) = margin(k);
                *v = Some((m, tag));
                self.evaluated.push(k);
                m
            }
            None => f64::NAN,
        }
    }

    /// The sparse flags, leaving the scratch all `None` again.
    fn finish(self, len: usize) -> LazyFlags {
        let mut evaluated = self.evaluated;
        evaluated.sort_unstable();
        let points = evaluated
            .iter()
            .map(|&k| {
                let (m, tag) = self.values.get_mut(k).and_then(Option::take).unwrap_or((f64::NAN, 0));
                (k, m, tag)
            })
            .collect();
        LazyFlags { len, points }
    }
}

/// The check's flags (margin ≥ 0) at every point of a grid of `len` points, evaluating
/// `margin(k)` only where a boundary can lie (see the module doc). `hints` are the grid
/// indices `k` of the neighbouring pitches' boundaries (between `k − 1` and `k`).
pub fn lazy_flags(len: usize, hints: &[usize], mut margin: impl FnMut(usize) -> f64) -> LazyFlags {
    lazy_flags_in(&mut Scratch::default(), len, hints, &[], |k| (margin(k), 0))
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
    lazy_flags_in(&mut Scratch::default(), len, hints, probes, |k| (margin(k), 0))
}

/// [`lazy_flags_with_probes`] with its cache in `scratch`, and with a tag kept beside each
/// margin: `margin(k)` returns both ([`LazyFlags::tag`]).
pub fn lazy_flags_in(
    scratch: &mut Scratch,
    len: usize,
    hints: &[usize],
    probes: &[usize],
    mut margin: impl FnMut(usize) -> Tagged,
) -> LazyFlags {
    if scratch.values.len() < len {
        scratch.values.resize(len, None);
    }
    let mut lf = Work {
        values: &mut scratch.values,
        evaluated: Vec::with_capacity(4 * len.div_ceil(COARSE) + 8),
    };
    // Every index passed to `eval` below is < len ≤ values.len(): knots are, and the probe,
    // hint, fill and bisection indices lie between two of them. (The check keeps it safe
    // anyway: the scratch may be longer than this grid.)
    if len < 2 {
        for k in 0..len {
            lf.eval(k, len, &mut margin);
        }
        return lf.finish(len);
    }
    // The knots: every COARSE-th grid point and the last; cell c runs from knot(c) to knot(c + 1).
    let cells = (len - 1).div_ceil(COARSE);
    let knot = |c: usize| (c * COARSE).min(len - 1);
    for c in 0..=cells {
        lf.eval(knot(c), len, &mut margin);
    }
    for &k in probes {
        if (1..len).contains(&k) {
            lf.eval(k - 1, len, &mut margin);
            lf.eval(k, len, &mut margin);
        }
    }
    let mut filled = vec![false; cells];
    // A change, or a value that is not finite (then the cell is evaluated throughout).
    let differ = |a: f64, b: f64| !(a.is_finite() && b.is_finite()) || (a >= 0.0) != (b >= 0.0);
    for &k in hints {
        if !(1..len).contains(&k) {
            continue;
        }
        let (m0, m1) = (lf.eval(k - 1, len, &mut margin), lf.eval(k, len, &mut margin));
        let c = cell_of(k).min(cells - 1);
        // c < cells = filled.len().
        if differ(m0, m1) || filled[c] {
            continue;
        }
        let (a, b) = (knot(c), knot(c + 1));
        if !differ(lf.eval(a, len, &mut margin), lf.eval(b, len, &mut margin)) {
            for j in a + 1..b {
                lf.eval(j, len, &mut margin);
            }
            filled[c] = true;
        }
    }
    // A margin that is not finite at a knot: evaluate its cells throughout.
    for (c, done) in filled.iter().enumerate() {
        let (a, b) = (knot(c), knot(c + 1));
        let finite = |k: usize| lf.value(k).is_some_and(f64::is_finite);
        if !(*done || finite(a) && finite(b)) {
            for j in a + 1..b {
                lf.eval(j, len, &mut margin);
            }
        }
    }
    // Bisect on grid indices between neighbouring evaluated points that differ, down to
    // neighbouring grid points; each discarded part has ends of one state.
    lf.evaluated.sort_unstable();
    let flag = |m: f64| m >= 0.0;
    for i in 1..lf.evaluated.len() {
        // The new points lie between evaluated[i − 1] and evaluated[i] and are pushed after
        // the entries this loop walks (its range was fixed before), which stay in place.
        let (mut lo, mut hi) = (lf.evaluated[i - 1], lf.evaluated[i]);
        let f_lo = flag(lf.eval(lo, len, &mut margin));
        if f_lo != flag(lf.eval(hi, len, &mut margin)) {
            while hi > lo + 1 {
                let mid = (lo + hi) / 2;
                if flag(lf.eval(mid, len, &mut margin)) != f_lo {
                    hi = mid;
                } else {
                    lo = mid;
                }
            }
        }
    }
    lf.finish(len)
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
        assert_eq!(flags.flags(), full(111, f));
        let knots = 110usize.div_ceil(COARSE) + 1;
        let bisection = (COARSE as f64).log2().ceil() as usize;
        assert!(n <= knots + bisection, "{n} evaluations");
    }

    #[test]
    fn features_a_cell_wide_are_found_narrower_ones_may_not_be() {
        // A gap of COARSE grid points always holds a knot: found, with its exact edges.
        let wide = |k: usize| if (40..40 + COARSE).contains(&k) { -1.0 } else { 1.0 };
        assert_eq!(lazy_flags(111, &[], wide).flags(), full(111, wide));
        let wide = |k: usize| if (43..43 + COARSE).contains(&k) { -1.0 } else { 1.0 };
        assert_eq!(lazy_flags(111, &[], wide).flags(), full(111, wide));
        // The limit of the coarse scan: a one-point dip between knots, with no boundary at the
        // neighbouring pitch, is missed.
        let dip = |k: usize| if k == 42 { -1.0 } else { 0.5 + 0.01 * k as f64 };
        assert_ne!(lazy_flags(111, &[], dip).flags(), full(111, dip));
    }

    #[test]
    fn a_previous_boundary_is_traced_even_far_from_zero() {
        // A spike to positive at 21 from a margin of −100: only the hint finds it.
        let f = |k: usize| if k == 21 { 1.0 } else { -100.0 };
        assert_ne!(lazy_flags(111, &[], f).flags(), full(111, f));
        assert_eq!(lazy_flags(111, &[21, 22], f).flags(), full(111, f));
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
        assert_eq!(lazy_flags(len, &[], f).flags(), full(len, f));
        let flags = lazy_flags(len, &[], |k| if k == nan { f64::NEG_INFINITY } else { 1.0 }).flags();
        assert!(!flags[nan] && flags[nan - 1] && flags[nan + 1]);
    }

    #[test]
    fn a_probe_finds_a_pocket_beside_a_jump() {
        // A one-point pocket at 44 beside a jump at 45: the coarse scan misses it, a probe at the
        // jump's bracket (44, 45) finds it with its edges.
        let f = |k: usize| if k == 44 { 1.0 } else { -1.0 };
        assert_ne!(lazy_flags(111, &[], f).flags(), full(111, f));
        assert_eq!(lazy_flags_with_probes(111, &[], &[45], f).flags(), full(111, f));
    }

    #[test]
    fn tags_are_kept_beside_the_evaluated_margins() {
        // A margin that holds up to 41.5 and fails beyond, tagged with a code of its own per
        // evaluated point (k % 7 + 1).
        let mut scratch = Scratch::default();
        let lf = lazy_flags_in(&mut scratch, 100, &[], &[], |k| (41.5 - k as f64, (k % 7 + 1) as u8));
        let mut dense = vec![true; 3];
        lf.flags_into(&mut dense);
        assert_eq!(dense, lf.flags());
        assert_eq!(dense, full(100, |k| 41.5 - k as f64));
        for k in 0..100 {
            assert_eq!(lf.tag(k), lf.evaluated(k).then_some((k % 7 + 1) as u8), "at {k}");
        }
        let between: Vec<usize> = lf.evaluated_between(30, 50).collect();
        let expect: Vec<usize> = (31..50).filter(|&k| lf.evaluated(k)).collect();
        assert_eq!(between, expect);
        assert!(between.contains(&41) && between.contains(&42));
        assert_eq!(lf.evaluated_between(50, 30).count(), 0);
        assert_eq!(lf.evaluated_between(41, 42).count(), 0);
        // The scratch is left empty for the next call.
        assert!(scratch.values.iter().all(Option::is_none));
        // Dense flags: every point evaluated, with its tag.
        let d = LazyFlags::dense(&[(1.0, 3), (-1.0, 2), (0.0, 0)]);
        assert_eq!(d.flags(), vec![true, false, true]);
        assert_eq!(
            (d.tag(0), d.tag(1), d.tag(2), d.tag(3)),
            (Some(3), Some(2), Some(0), None)
        );
        assert_eq!(d.changes(), vec![1, 2]);
    }

    #[test]
    fn short_grids() {
        assert_eq!(lazy_flags(1, &[], |_| 1.0).flags(), vec![true]);
        assert_eq!(lazy_flags(3, &[5], |k| k as f64 - 1.0).flags(), vec![false, true, true]);
    }
}
