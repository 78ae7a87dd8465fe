//! Iteration and the mobility envelope (thesis §6.6, §7.1, MODEL-NOTES §7): per pitch the
//! strengths where both checks hold, the three limit curves, and the thesis's figures.
//!
//! Per pitch the strength axis is sampled on a grid and every sign change of a margin is
//! refined by bisection to [`EnvelopeOptions::tolerance`], so boundaries are within 0.1 kPa or
//! 0.1 % of the model's own (a root refinement, not the grid). The probability map, whose cells
//! are grid points, asks for the grid points' flags alone ([`Limits::OnGrid`]). Two ways to get
//! the grid's flags give the same envelope:
//!
//! * [`envelope_grid_scan`] evaluates both checks at every grid point of every pitch (the
//!   reference);
//! * [`envelope`] / [`envelope_with`] trace each boundary from the previous pitch and evaluate
//!   the grid only where a boundary can lie, behind a coarse safety scan every
//!   [`traced::COARSE`] grid points ([`traced`]), and refine each edge from the margins'
//!   values (false position with closing probes, about 2–3 evaluations instead of 6).
//!
//! What "the same" means: neither is exact for features narrower than its resolution. The grid
//! scan finds an interval or gap narrower than one grid step only where a grid point happens to
//! fall in it (the traction margin is a sawtooth: elements switch shear mode, and pockets of
//! 0.1–0.2 kPa occur); the traced method finds every feature at least W =
//! [`traced::resolution`] (COARSE grid steps) wide, and narrower ones where they are traced
//! from a neighbouring pitch. On every feature at least W wide the two agree: every edge with
//! an interval and a gap (or the axis end) of at least W either side within the tolerance
//! (both are within tol/2 of a sign change; within one grid step where the margins change sign
//! more than once in that step), the limit curves, which limit governs, the extreme pitches and
//! the area ratios within a bound computed from the narrow features
//! (tests/envelope_equality.rs states each rule).

use crate::model::at_pitch::AtPitch;
use crate::model::shear::SoilState;
use crate::model::stability::{Failure, Margins, Traction};
use crate::scenario::{Scenario, SoilKind, ValidationErrors};
use intervals::{bisect, changes, intersect, refine, refine_changes, Intervals};
use serde::Serialize;
use std::collections::BTreeMap;

pub(crate) mod intervals;
pub mod traced;

/// How finely to compute.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct EnvelopeOptions {
    pub pitch_min_deg: f64,
    pub pitch_max_deg: f64,
    /// Pitch grid step [°].
    pub pitch_step_deg: f64,
    /// Strength grid step for the scan [kPa or %].
    pub strength_step: f64,
    /// Bisection stops when a boundary is bracketed this tightly [kPa or %].
    pub tolerance: f64,
}

impl Default for EnvelopeOptions {
    fn default() -> Self {
        EnvelopeOptions {
            pitch_min_deg: -40.0,
            pitch_max_deg: 40.0,
            pitch_step_deg: 1.0,
            strength_step: 1.0,
            tolerance: 0.02,
        }
    }
}

/// Which limit bounds the mobile region from below at a pitch.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Governing {
    Vertical,
    Horizontal,
}

/// How far outside a limit the envelope probes for the failure mode beyond it [kPa or %]:
/// five times the boundaries' tolerance, so the probe is outside whatever the rounding.
pub const LIMIT_PROBE: f64 = 0.1;

/// The envelope and its figures, as printed by `mobility envelope --format json`.
#[derive(Clone, Debug, Serialize)]
pub struct Envelope {
    pub soil: SoilKind,
    /// "Su" or "RD".
    pub strength_name: &'static str,
    pub strength_unit: &'static str,
    pub strength_max: f64,
    pub pitch_deg: Vec<f64>,
    /// Lowest strength with enough bearing capacity; null where none (or a track lifts).
    pub vertical_lower: Vec<Option<f64>>,
    /// Lowest strength with enough traction in the main mobile region (the traction interval
    /// overlapping the bearing interval most); null where none.
    pub horizontal_lower: Vec<Option<f64>>,
    /// Highest strength with enough traction (the axis top where it never runs out); null where none.
    pub horizontal_upper: Vec<Option<f64>>,
    /// The failure just below the horizontal lower limit ([`LIMIT_PROBE`] under it), by the
    /// horizontal check alone: digging in or slipping on the surface. Null where the limit is
    /// at the axis bottom or absent. The chart colours each stretch of the limit by it.
    pub horizontal_lower_failure: Vec<Option<Failure>>,
    /// The failure just above the horizontal upper limit; null where the limit is the axis top
    /// (traction never runs out there: no limit on the chart) or absent.
    pub horizontal_upper_failure: Vec<Option<Failure>>,
    /// Which lower limit governs where the trencher is mobile.
    pub governing_lower: Vec<Option<Governing>>,
    /// Per pitch, the strength intervals [low, high] where both checks hold.
    pub mobile: Vec<Vec<[f64; 2]>>,
    /// Steepest uphill pitch with any mobile strength [°], refined between grid pitches.
    pub max_pitch_deg: Option<f64>,
    /// Steepest downhill pitch with any mobile strength [°].
    pub min_pitch_deg: Option<f64>,
    /// Mobile area / (80° × full strength range) [%].
    pub total_area_ratio_pct: f64,
    /// The same within pitch −15° … +15° [%].
    pub effective_area_ratio_pct: f64,
    /// Needed strength min–max at −5°, 0°, +5°; null where the trencher is not mobile.
    pub needed: BTreeMap<String, Option<[f64; 2]>>,
}

/// The envelope at one pitch.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct PitchSlice {
    pub vertical: Intervals,
    pub horizontal: Intervals,
    pub mobile: Intervals,
}

/// The strength grid and its soil states, built once and shared by all pitches.
///
/// [`StrengthGrid::new`] spaces it evenly from 0 to the scenario's strength maximum;
/// [`StrengthGrid::scaled`] is that grid with every strength times a factor (the probability
/// map's strength scatter), so that a sample's cells are its grid points.
pub struct StrengthGrid {
    pub strengths: Vec<f64>,
    pub soils: Vec<SoilState>,
    /// The soil at strength 1, which [`PitchCase::traction_knots_with`] reads its
    /// strength-free factors from.
    pub knot_soil: SoilState,
}

impl StrengthGrid {
    pub fn new(s: &Scenario, step: f64) -> StrengthGrid {
        let max = s.strength_max();
        StrengthGrid::on(s, even_strengths(max, step))
    }

    /// The grid of [`StrengthGrid::new`] with every strength times `factor`, cut at the
    /// strength maximum: the scaled points below it, then, where one reaches or passes it, the
    /// maximum itself. So for every k of the unscaled grid, grid point [`StrengthGrid::point_of`]`(k)`
    /// is min(x_k·factor, max). A factor of 1 gives [`StrengthGrid::new`]'s grid, a factor
    /// below 0 reads as 0 (every point at strength 0), one that is not finite as 1.
    pub fn scaled(s: &Scenario, step: f64, factor: f64) -> StrengthGrid {
        let max = s.strength_max();
        let plain = even_strengths(max, step);
        let factor = if factor.is_finite() { factor.max(0.0) } else { 1.0 };
        if factor == 1.0 {
            return StrengthGrid::on(s, plain);
        }
        let mut strengths: Vec<f64> = plain.iter().map(|&x| x * factor).take_while(|&x| x < max).collect();
        if strengths.len() < plain.len() {
            strengths.push(max);
        }
        StrengthGrid::on(s, strengths)
    }

    /// The grid of these strengths (ascending) with their soil states.
    fn on(s: &Scenario, strengths: Vec<f64>) -> StrengthGrid {
        let soils = strengths.iter().map(|&x| SoilState::new(s, x)).collect();
        StrengthGrid {
            strengths,
            soils,
            knot_soil: SoilState::new(s, 1.0),
        }
    }

    /// The grid point that stands for point `k` of the unscaled grid (see
    /// [`StrengthGrid::scaled`]): `k`, or the last point for the points cut at the maximum.
    pub fn point_of(&self, k: usize) -> usize {
        k.min(self.strengths.len().saturating_sub(1))
    }
}

/// Whether a slice's limits are refined between grid points.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Limits {
    /// Each change between grid points refined to [`EnvelopeOptions::tolerance`]: the
    /// envelope's intervals.
    Refined,
    /// The grid points' flags alone ([`GridBoundaries::vertical_flags`] and
    /// `horizontal_flags`), the slice's intervals left empty: what the probability map reads
    /// its cells from, where every cell is a grid point.
    OnGrid,
}

/// The strength grid of [`StrengthGrid::new`]: 0 to `max` in even steps of at most `step`.
fn even_strengths(max: f64, step: f64) -> Vec<f64> {
    let n = (max / step).ceil().clamp(2.0, 10_000.0) as usize;
    (0..=n).map(|k| max * k as f64 / n as f64).collect()
}

/// The soil state at a strength off the grid (a root refinement's probe).
fn soil_at(s: &Scenario, x: f64) -> SoilState {
    #[cfg(test)]
    counts::bump(&counts::OFF_GRID_SOILS);
    SoilState::new(s, x)
}

/// Evaluation counters for the tests: soil states built off the grid.
#[cfg(test)]
mod counts {
    use std::cell::Cell;

    thread_local! {
        pub static OFF_GRID_SOILS: Cell<usize> = const { Cell::new(0) };
    }

    pub fn bump(c: &'static std::thread::LocalKey<Cell<usize>>) {
        c.with(|c| c.set(c.get() + 1));
    }
}

/// How the grid flags of a pitch are found; both give the same envelope (within the
/// tolerance, see tests/envelope_equality.rs).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Method {
    /// Both checks at every grid point: the reference.
    GridScan,
    /// The boundaries traced from the neighbouring pitch, behind a coarse safety scan
    /// ([`traced`]); the vertical check with the bearing-only [`PitchCase::vertical_margin`].
    Traced,
}

impl Method {
    /// How the method's margins sum the traction: the grid scan, the reference, element by
    /// element as it always has; the traced method in closed form where it can (the same up to
    /// rounding; `PitchCase`'s test `summed_clay_traction_equals_the_elements_sum`). So the
    /// equality test also holds the closed form against the element-by-element sum.
    pub fn traction(self) -> Traction {
        match self {
            Method::GridScan => Traction::ByElement,
            Method::Traced => Traction::Summed,
        }
    }
}

/// Where a pitch's checks change on the strength grid: grid indices `k` with the change
/// between points `k − 1` and `k`. The traced method starts the next pitch from them.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct GridBoundaries {
    pub vertical: Vec<usize>,
    pub horizontal: Vec<usize>,
    /// The traced slice's flags and the margins it evaluated, per grid point and check; with
    /// [`Limits::OnGrid`] the grid scan's too, every point. Empty for the grid scan with its
    /// limits refined, and at a pitch where the trencher tips.
    pub vertical_flags: traced::LazyFlags,
    pub horizontal_flags: traced::LazyFlags,
}

impl GridBoundaries {
    fn union(&self, other: &GridBoundaries) -> GridBoundaries {
        let join = |a: &[usize], b: &[usize]| {
            let mut v: Vec<usize> = a.iter().chain(b).copied().collect();
            v.sort_unstable();
            v.dedup();
            v
        };
        GridBoundaries {
            vertical: join(&self.vertical, &other.vertical),
            horizontal: join(&self.horizontal, &other.horizontal),
            ..GridBoundaries::default()
        }
    }
}

/// Whether the traced slice with boundaries `here` already holds the boundaries `next` of a
/// neighbouring pitch: each of them lies in a coarse cell where (or beside which) `here` has a
/// boundary of its own, and the margins at both grid points of its bracket, evaluated now where
/// they were not, have the flags `here` gave them. Then tracing them again at this pitch finds
/// nothing new; otherwise the slice is redone with them as hints (a boundary that appeared at
/// the next pitch is followed back, where it may be narrower than a coarse cell).
fn holds_traced(pc: &AtPitch, grid: &StrengthGrid, here: &mut GridBoundaries, next: &GridBoundaries) -> bool {
    if pc.tips_everywhere() {
        return true;
    }
    let near = |own: &[usize], k: usize| {
        let c = traced::cell_of(k);
        own.iter().any(|&j| traced::cell_of(j).abs_diff(c) <= 1)
    };
    for &k in &next.vertical {
        if !near(&here.vertical, k)
            || !here
                .vertical_flags
                .confirm(k, |i| (pc.vertical_margin(&grid.soils[i]), 0))
        {
            return false;
        }
    }
    for &k in &next.horizontal {
        if !near(&here.horizontal, k)
            || !here
                .horizontal_flags
                .confirm(k, |i| horizontal_tagged(&pc.margins(&grid.soils[i])))
        {
            return false;
        }
    }
    true
}

/// The horizontal margin with its failure's [`Failure::code`] (0 where it holds) as the tag
/// the traced flags keep ([`traced::LazyFlags::tag`]): the probability map names a failing cell
/// from it without evaluating the margins again.
fn horizontal_tagged(m: &Margins) -> traced::Tagged {
    (m.horizontal_kn, m.horizontal_failure.code())
}

/// Scan one pitch on the full grid (the reference).
pub fn slice(s: &Scenario, pitch_deg: f64, grid: &StrengthGrid, tol: f64) -> PitchSlice {
    grid_slice(s, pitch_deg, grid, tol, Method::GridScan.traction())
}

/// Scan one pitch on the full grid with the traction summed as `traction` says.
pub fn grid_slice(s: &Scenario, pitch_deg: f64, grid: &StrengthGrid, tol: f64, traction: Traction) -> PitchSlice {
    let none = GridBoundaries::default();
    slice_with(s, pitch_deg, grid, tol, Method::GridScan, traction, &none).0
}

/// One pitch by `method`, its traction summed as `traction` says; `hints` are the neighbouring
/// pitches' boundaries (used by [`Method::Traced`] only). Also returns this pitch's boundaries
/// on the grid.
pub fn slice_with(
    s: &Scenario,
    pitch_deg: f64,
    grid: &StrengthGrid,
    tol: f64,
    method: Method,
    traction: Traction,
    hints: &GridBoundaries,
) -> (PitchSlice, GridBoundaries) {
    slice_in(
        &AtPitch::new(s, pitch_deg, traction),
        grid,
        tol,
        method,
        Limits::Refined,
        hints,
        &mut traced::Scratch::default(),
    )
}

/// [`slice_with`] on a pitch case already built, with the traced method's cache in `scratch`;
/// with [`Limits::OnGrid`] the grid's flags alone (the grid scan's too, kept as flags).
#[allow(clippy::too_many_arguments)]
fn slice_in(
    pc: &AtPitch,
    grid: &StrengthGrid,
    tol: f64,
    method: Method,
    limits: Limits,
    hints: &GridBoundaries,
    scratch: &mut traced::Scratch,
) -> (PitchSlice, GridBoundaries) {
    let s = pc.scenario;
    if pc.tips_everywhere() {
        let empty = PitchSlice {
            vertical: vec![],
            horizontal: vec![],
            mobile: vec![],
        };
        return (empty, GridBoundaries::default());
    }
    let (v, h, vertical, horizontal) = match method {
        Method::GridScan if limits == Limits::OnGrid => {
            let (v, h): (Vec<traced::Tagged>, Vec<traced::Tagged>) = grid
                .soils
                .iter()
                .map(|soil| {
                    let m = pc.margins(soil);
                    ((m.vertical_kn, 0), horizontal_tagged(&m))
                })
                .unzip();
            let holds = |ms: &[traced::Tagged]| ms.iter().map(|m| m.0 >= 0.0).collect::<Vec<_>>();
            let bounds = GridBoundaries {
                vertical: changes(&holds(&v)),
                horizontal: changes(&holds(&h)),
                vertical_flags: traced::LazyFlags::dense(&v),
                horizontal_flags: traced::LazyFlags::dense(&h),
            };
            return (PitchSlice::default(), bounds);
        }
        Method::GridScan => {
            let (v, h): (Vec<bool>, Vec<bool>) = grid
                .soils
                .iter()
                .map(|soil| {
                    let m = pc.margins(soil);
                    (m.vertical_kn >= 0.0, m.horizontal_kn >= 0.0)
                })
                .unzip();
            let vertical = refine(&grid.strengths, &v, tol, |x| pc.vertical_margin(&soil_at(s, x)) >= 0.0);
            let horizontal = refine(&grid.strengths, &h, tol, |x| {
                pc.margins(&soil_at(s, x)).horizontal_kn >= 0.0
            });
            (v, h, vertical, horizontal)
        }
        Method::Traced => {
            let n = grid.soils.len();
            // `lazy_flags` asks only for k < n, so the indexing cannot fail.
            let v = traced::lazy_flags_in(scratch, n, &hints.vertical, &[], |k| {
                (pc.vertical_margin(&grid.soils[k]), 0)
            });
            // Where an element's grouser enters or leaves the soil the traction jumps: probe the
            // grid brackets of those strengths, so a pocket beside a jump is not missed.
            let step = grid.strengths.get(1).copied().unwrap_or(1.0).max(f64::MIN_POSITIVE);
            let mut probes: Vec<usize> = pc
                .traction_knots_with(&grid.knot_soil)
                .into_iter()
                .map(|x| (x / step).ceil())
                .filter(|k| k.is_finite() && *k >= 1.0 && *k < n as f64)
                .map(|k| k as usize)
                .collect();
            probes.dedup();
            let h = traced::lazy_flags_in(scratch, n, &hints.horizontal, &probes, |k| {
                horizontal_tagged(&pc.margins(&grid.soils[k]))
            });
            let (vc, hc) = (v.changes(), h.changes());
            if limits == Limits::OnGrid {
                let bounds = GridBoundaries {
                    vertical: vc,
                    horizontal: hc,
                    vertical_flags: v,
                    horizontal_flags: h,
                };
                return (PitchSlice::default(), bounds);
            }
            let vertical = refine_changes(
                &grid.strengths,
                v.flag(0),
                &vc,
                |k| v.value(k),
                tol,
                |x| pc.vertical_margin(&soil_at(s, x)),
            );
            let horizontal = refine_changes(
                &grid.strengths,
                h.flag(0),
                &hc,
                |k| h.value(k),
                tol,
                |x| pc.margins(&soil_at(s, x)).horizontal_kn,
            );
            let mobile = intersect(&vertical, &horizontal);
            let bounds = GridBoundaries {
                vertical: vc,
                horizontal: hc,
                vertical_flags: v,
                horizontal_flags: h,
            };
            return (
                PitchSlice {
                    vertical,
                    horizontal,
                    mobile,
                },
                bounds,
            );
        }
    };
    let mobile = intersect(&vertical, &horizontal);
    let bounds = GridBoundaries {
        vertical: changes(&v),
        horizontal: changes(&h),
        ..GridBoundaries::default()
    };
    (
        PitchSlice {
            vertical,
            horizontal,
            mobile,
        },
        bounds,
    )
}

/// Whether any strength is mobile at `pitch_deg`: a mobile grid point answers at once, else
/// the full refined slice decides (a narrow interval between grid points still counts).
fn any_mobile(s: &Scenario, pitch_deg: f64, grid: &StrengthGrid, tol: f64, traction: Traction) -> bool {
    let pc = AtPitch::new(s, pitch_deg, traction);
    if pc.tips_everywhere() {
        return false;
    }
    let hit = grid.soils.iter().any(|soil| {
        let m = pc.margins(soil);
        m.vertical_kn >= 0.0 && m.horizontal_kn >= 0.0
    });
    hit || !grid_slice(s, pitch_deg, grid, tol, traction).mobile.is_empty()
}

/// The horizontal lower limit: the start of the traction interval that overlaps the
/// bearing-capacity interval most (the main mobile region), so that an isolated pocket of
/// traction at low strength does not pull the curve away from the region it bounds; the first
/// interval where none overlaps.
fn horizontal_lower_of(sl: &PitchSlice) -> Option<f64> {
    let overlap = |h: &[f64; 2]| -> f64 {
        sl.vertical
            .iter()
            .map(|v| (h[1].min(v[1]) - h[0].max(v[0])).max(0.0))
            .sum()
    };
    let mut best: Option<(&[f64; 2], f64)> = None;
    for h in &sl.horizontal {
        let o = overlap(h);
        if best.is_none_or(|(_, b)| o > b) {
            best = Some((h, o));
        }
    }
    best.map(|(h, _)| h[0])
}

fn mobile_length(iv: &Intervals) -> f64 {
    iv.iter().map(|[a, b]| b - a).sum()
}

/// Integral of the mobile length over pitch within [lo, hi] (trapezoid on the grid).
fn area_between(pitch: &[f64], len: &[f64], lo: f64, hi: f64) -> f64 {
    let mut a = 0.0;
    for k in 1..pitch.len() {
        let (p0, p1) = (pitch[k - 1], pitch[k]);
        if p0 >= lo - 1e-9 && p1 <= hi + 1e-9 {
            a += 0.5 * (len[k - 1] + len[k]) * (p1 - p0);
        }
    }
    a
}

/// The slices of every grid pitch of an envelope, before its figures: what the envelope and
/// each sample of the probability map ([`crate::model::probability`]) are built from.
pub struct Slices<'a> {
    pub pitch: Vec<f64>,
    pub slices: Vec<PitchSlice>,
    pub bounds: Vec<GridBoundaries>,
    /// The pitch cases, one per grid pitch (their per-force cases forgotten).
    pub cases: Vec<AtPitch<'a>>,
}

/// Every grid pitch's slice by `method` on `grid` (the scenario already validated): forward
/// from the lowest pitch, then with [`Method::Traced`] back again where a boundary appeared.
pub fn slices_on<'a>(
    s: &'a Scenario,
    o: &EnvelopeOptions,
    grid: &StrengthGrid,
    method: Method,
    traction: Traction,
    limits: Limits,
) -> Slices<'a> {
    let steps = ((o.pitch_max_deg - o.pitch_min_deg) / o.pitch_step_deg)
        .round()
        .clamp(1.0, 10_000.0) as usize;
    let pitch: Vec<f64> = (0..=steps)
        .map(|k| o.pitch_min_deg + k as f64 * o.pitch_step_deg)
        .collect();
    let tol = o.tolerance;
    let none = GridBoundaries::default();
    let (mut slices, mut bounds): (Vec<PitchSlice>, Vec<GridBoundaries>) = (Vec::new(), Vec::new());
    let mut scratch = traced::Scratch::default();
    let cases: Vec<AtPitch> = pitch.iter().map(|&p| AtPitch::new(s, p, traction)).collect();
    for pc in &cases {
        let hints = bounds.last().unwrap_or(&none);
        let (sl, b) = slice_in(pc, grid, tol, method, limits, hints, &mut scratch);
        slices.push(sl);
        bounds.push(b);
        pc.forget();
    }
    if method == Method::Traced {
        // Back again: a boundary that appeared at a pitch is traced to the pitches before it,
        // where it may be narrower than the safety scan sees. A pitch is redone only where its
        // slice does not already hold the next pitch's boundaries ([`holds_traced`]).
        for k in (0..pitch.len().saturating_sub(1)).rev() {
            let (head, tail) = bounds.split_at_mut(k + 1);
            // k < pitch.len() − 1, so both halves are non-empty.
            let (here, next) = (&mut head[k], &tail[0]);
            // k < pitch.len() = cases.len().
            if holds_traced(&cases[k], grid, here, next) {
                continue;
            }
            let before = if k > 0 { &bounds[k - 1] } else { &none };
            let hints = before.union(&bounds[k]).union(&bounds[k + 1]);
            let (sl, b) = slice_in(&cases[k], grid, tol, method, limits, &hints, &mut scratch);
            slices[k] = sl;
            bounds[k] = b;
            cases[k].forget();
        }
    }
    Slices {
        pitch,
        slices,
        bounds,
        cases,
    }
}

/// The envelope of a scenario (validated first).
pub fn envelope(s: &Scenario) -> Result<Envelope, ValidationErrors> {
    envelope_with(s, &EnvelopeOptions::default())
}

/// The envelope with explicit options, traced ([`Method::Traced`]).
pub fn envelope_with(s: &Scenario, o: &EnvelopeOptions) -> Result<Envelope, ValidationErrors> {
    envelope_by(s, o, Method::Traced)
}

/// The envelope by the full grid scan ([`Method::GridScan`]): the reference the traced
/// envelope is tested and timed against.
pub fn envelope_grid_scan(s: &Scenario, o: &EnvelopeOptions) -> Result<Envelope, ValidationErrors> {
    envelope_by(s, o, Method::GridScan)
}

/// The envelope by `method` (validated first).
pub fn envelope_by(s: &Scenario, o: &EnvelopeOptions, method: Method) -> Result<Envelope, ValidationErrors> {
    envelope_by_traction(s, o, method, method.traction())
}

/// [`envelope_by`] with the traction summed as `traction` says instead of as the method does
/// ([`Method::traction`]): the benchmark's grid scan with the closed-form traction, which shows
/// what the tracing gains apart from the cheaper margins.
pub fn envelope_by_traction(
    s: &Scenario,
    o: &EnvelopeOptions,
    method: Method,
    traction: Traction,
) -> Result<Envelope, ValidationErrors> {
    s.validate()?;
    let grid = StrengthGrid::new(s, o.strength_step);
    let Slices {
        pitch,
        slices,
        bounds,
        cases,
    } = slices_on(s, o, &grid, method, traction, Limits::Refined);
    let tol = o.tolerance;
    let mut scratch = traced::Scratch::default();
    let len: Vec<f64> = slices.iter().map(|sl| mobile_length(&sl.mobile)).collect();
    let range = s.strength_max();

    let vertical_lower = slices
        .iter()
        .map(|sl| sl.vertical.first().map(|iv| iv[0]))
        .collect::<Vec<_>>();
    let horizontal_lower = slices.iter().map(horizontal_lower_of).collect::<Vec<_>>();
    let horizontal_upper = slices
        .iter()
        .map(|sl| sl.horizontal.last().map(|iv| iv[1]))
        .collect::<Vec<_>>();
    // The failure just beyond each horizontal limit (issue 16 item 2): what `check` reports a
    // probe outside it, from the horizontal check alone, so that a stretch where the vertical
    // limit governs below is still named by what happens to the traction there.
    let beyond = |k: usize, v: Option<f64>, dir: f64| -> Option<Failure> {
        let x = v? + dir * LIMIT_PROBE;
        if !(0.0..=range).contains(&x) {
            return None;
        }
        let m = cases.get(k)?.margins(&SoilState::new(s, x));
        Some(m.horizontal_failure).filter(|f| *f != Failure::None)
    };
    let horizontal_lower_failure = horizontal_lower
        .iter()
        .enumerate()
        .map(|(k, v)| beyond(k, *v, -1.0))
        .collect::<Vec<_>>();
    let horizontal_upper_failure = horizontal_upper
        .iter()
        .enumerate()
        .map(|(k, v)| beyond(k, *v, 1.0))
        .collect::<Vec<_>>();
    let governing_lower = slices
        .iter()
        .map(|sl| {
            // The higher of the two lower limits bounds the mobile region from below.
            sl.mobile.first()?;
            let v = sl.vertical.first().map(|iv| iv[0]).unwrap_or(f64::NEG_INFINITY);
            let h = horizontal_lower_of(sl).unwrap_or(f64::NEG_INFINITY);
            Some(if v >= h {
                Governing::Vertical
            } else {
                Governing::Horizontal
            })
        })
        .collect();

    // Extreme pitches, refined by bisection between the last mobile and the first immobile grid pitch.
    // Between grid pitches k and j the traced slice starts from both of their boundaries.
    let mut any = |p: f64, k: usize, j: usize| match method {
        Method::GridScan => any_mobile(s, p, &grid, tol, traction),
        Method::Traced => {
            let hints = bounds[k].union(&bounds[j]);
            let pc = AtPitch::new(s, p, traction);
            // As the grid scan's `any_mobile`: a mobile grid point answers at once; here first
            // the grid point nearest the middle of each of the neighbouring pitches' mobile
            // intervals (where a shrinking region lasts longest), then the points beside their
            // boundaries, where a vanishing region is traced. Indices off the grid are skipped
            // by `get`.
            let middle = |iv: &[f64; 2]| {
                let x = 0.5 * (iv[0] + iv[1]);
                let i = grid.strengths.partition_point(|&g| g < x);
                match (
                    i.checked_sub(1).and_then(|h| grid.strengths.get(h)),
                    grid.strengths.get(i),
                ) {
                    (Some(&a), Some(&b)) if x - a < b - x => i - 1,
                    _ => i,
                }
            };
            let middles = [k, j]
                .into_iter()
                .filter_map(|q| slices.get(q))
                .flat_map(|sl| sl.mobile.iter().map(middle));
            let near = middles.chain(
                hints
                    .horizontal
                    .iter()
                    .chain(&hints.vertical)
                    .flat_map(|&i| [i.saturating_sub(1), i]),
            );
            let hit = !pc.tips_everywhere()
                && near.filter_map(|i| grid.soils.get(i)).any(|soil| {
                    let m = pc.margins(soil);
                    m.vertical_kn >= 0.0 && m.horizontal_kn >= 0.0
                });
            hit || !slice_in(&pc, &grid, tol, method, Limits::Refined, &hints, &mut scratch)
                .0
                .mobile
                .is_empty()
        }
    };
    let pitch_tol = 0.05;
    let max_pitch = len.iter().rposition(|&l| l > 0.0).map(|k| match pitch.get(k + 1) {
        Some(&next) => bisect(pitch[k], next, true, pitch_tol, &mut |p| any(p, k, k + 1)),
        None => pitch[k],
    });
    let min_pitch = len.iter().position(|&l| l > 0.0).map(|k| {
        if k > 0 {
            bisect(pitch[k], pitch[k - 1], true, pitch_tol, &mut |p| any(p, k - 1, k))
        } else {
            pitch[k]
        }
    });
    let total = area_between(&pitch, &len, o.pitch_min_deg, o.pitch_max_deg);
    let span = o.pitch_max_deg - o.pitch_min_deg;
    let eff = area_between(&pitch, &len, -15.0, 15.0);
    let mut needed = BTreeMap::new();
    for p in [-5.0, 0.0, 5.0] {
        // On the grid the slice is already there; elsewhere compute it.
        let own;
        let sl = match pitch.iter().position(|&q| (q - p).abs() < 1e-9) {
            Some(k) => &slices[k],
            None => {
                // Off the grid: traced from the grid pitches either side.
                let j = pitch.partition_point(|&q| q < p);
                let hints = match (j.checked_sub(1).and_then(|i| bounds.get(i)), bounds.get(j)) {
                    (Some(a), Some(b)) => a.union(b),
                    (Some(a), None) | (None, Some(a)) => a.clone(),
                    (None, None) => GridBoundaries::default(),
                };
                own = slice_with(s, p, &grid, tol, method, traction, &hints).0;
                &own
            }
        };
        let v = match (sl.mobile.first(), sl.mobile.last()) {
            (Some(a), Some(b)) => Some([a[0], b[1]]),
            _ => None,
        };
        needed.insert(format!("{p}"), v);
    }
    Ok(Envelope {
        soil: s.soil.kind,
        strength_name: s.soil.kind.strength_name(),
        strength_unit: s.soil.kind.strength_unit(),
        strength_max: range,
        pitch_deg: pitch,
        vertical_lower,
        horizontal_lower,
        horizontal_upper,
        horizontal_lower_failure,
        horizontal_upper_failure,
        governing_lower,
        mobile: slices.into_iter().map(|sl| sl.mobile).collect(),
        max_pitch_deg: max_pitch,
        min_pitch_deg: min_pitch,
        total_area_ratio_pct: 100.0 * total / (span * range),
        effective_area_ratio_pct: 100.0 * eff / (30.0 * range),
        needed,
    })
}

/// One point with its breakdown (validated first): the `mobility check` answer.
pub fn check(
    s: &Scenario,
    pitch_deg: f64,
    strength: f64,
) -> Result<crate::model::stability::PointReport, ValidationErrors> {
    s.validate()?;
    let mut errors = Vec::new();
    if !(pitch_deg.is_finite() && (-90.0..=90.0).contains(&pitch_deg)) {
        errors.push(crate::scenario::FieldError {
            field: "pitch".into(),
            message: format!("pitch = {pitch_deg} ° is out of range; allowed -90 … 90 °"),
        });
    }
    let max = s.strength_max();
    if !(strength.is_finite() && (0.0..=max).contains(&strength)) {
        errors.push(crate::scenario::FieldError {
            field: "strength".into(),
            message: format!(
                "{} = {strength} {} is out of range; allowed 0 … {max} {}",
                s.soil.kind.strength_name(),
                s.soil.kind.strength_unit(),
                s.soil.kind.strength_unit()
            ),
        });
    }
    if !errors.is_empty() {
        return Err(ValidationErrors(errors));
    }
    let at = AtPitch::new(s, pitch_deg, Traction::Summed);
    Ok(at.explain(&SoilState::new(s, strength)))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::stability::counts as sc;
    use crate::presets;

    #[test]
    fn a_scaled_grid_has_each_point_scaled_and_cut_at_the_maximum() {
        let s = presets::cohesive();
        let plain = StrengthGrid::new(&s, 1.0);
        let max = s.strength_max();
        for factor in [0.0, 0.5, 0.93, 1.0, 1.07, 1.3, 2.0, -0.5, f64::NAN] {
            let g = StrengthGrid::scaled(&s, 1.0, factor);
            let f = if factor.is_finite() { factor.max(0.0) } else { 1.0 };
            assert_eq!(g.strengths.len(), g.soils.len());
            assert!(g.strengths.windows(2).all(|w| w[0] <= w[1]), "{factor}: ascending");
            for (k, &x) in plain.strengths.iter().enumerate() {
                let at = g.strengths[g.point_of(k)];
                assert_eq!(at, (x * f).min(max), "{factor}: point {k}");
                assert_eq!(g.soils[g.point_of(k)].strength, at);
            }
            // The maximum is a point only where a scaled point reaches it.
            assert_eq!(g.strengths.last() == Some(&max), f >= 1.0, "{factor}");
        }
        let one = StrengthGrid::scaled(&s, 1.0, 1.0);
        assert_eq!(one.strengths, plain.strengths);
    }

    #[test]
    fn flags_on_the_grid_are_the_margins_at_its_points() {
        // Limits::OnGrid: the grid scan keeps every point's margins as flags, with the
        // horizontal failure's code as the tag; the traced flags agree with it at every point
        // (the presets have no pocket narrower than the tracing's resolution) and keep the same
        // tag wherever they evaluated; no limit is refined.
        for s in [presets::cohesive(), presets::granular()] {
            let o = EnvelopeOptions::default();
            let grid = StrengthGrid::new(&s, o.strength_step);
            let scan = slices_on(&s, &o, &grid, Method::GridScan, Traction::Summed, Limits::OnGrid);
            let traced = slices_on(&s, &o, &grid, Method::Traced, Traction::Summed, Limits::OnGrid);
            for (i, (a, b)) in scan.bounds.iter().zip(&traced.bounds).enumerate() {
                assert_eq!(scan.slices[i], PitchSlice::default());
                assert_eq!(traced.slices[i], PitchSlice::default());
                let case = &scan.cases[i];
                if case.tips_everywhere() {
                    continue;
                }
                assert_eq!(a.vertical_flags.flags(), b.vertical_flags.flags(), "pitch {i}");
                assert_eq!(a.horizontal_flags.flags(), b.horizontal_flags.flags(), "pitch {i}");
                for (k, soil) in grid.soils.iter().enumerate() {
                    let m = case.margins(soil);
                    assert_eq!(a.horizontal_flags.flag(k), m.horizontal_kn >= 0.0);
                    assert_eq!(a.vertical_flags.flag(k), m.vertical_kn >= 0.0);
                    assert_eq!(a.horizontal_flags.tag(k), Some(m.horizontal_failure.code()));
                    if let Some(t) = b.horizontal_flags.tag(k) {
                        assert_eq!(t, m.horizontal_failure.code(), "pitch {i}, point {k}");
                    }
                }
            }
        }
    }

    /// (pitch cases, full margins, vertical margins, traction knots, off-grid soil states) of
    /// one envelope by `method`.
    fn evaluations(s: &Scenario, method: Method) -> [usize; 5] {
        let before = sc::read();
        let off = counts::OFF_GRID_SOILS.with(std::cell::Cell::get);
        envelope_by(s, &EnvelopeOptions::default(), method).expect("a valid preset");
        let after = sc::read();
        let off = counts::OFF_GRID_SOILS.with(std::cell::Cell::get) - off;
        [
            after[0] - before[0],
            after[1] - before[1],
            after[2] - before[2],
            after[3] - before[3],
            off,
        ]
    }

    #[test]
    fn evaluation_counts() {
        // What the traced envelope saves, counted (not timed): full margin evaluations at most
        // a quarter of the grid scan's (measured: cohesive 2125 of 10575, granular 1310 of
        // 8994), no more pitch cases or off-grid soil states. `--nocapture` prints them.
        for p in presets::all() {
            let s = p.scenario();
            let g = evaluations(&s, Method::GridScan);
            let t = evaluations(&s, Method::Traced);
            println!(
                "{}: grid scan {g:?}, traced {t:?} (pitch cases, margins, vertical, knots, off-grid soils)",
                p.id
            );
            assert!(4 * t[1] <= g[1], "{}: margins {} vs {}", p.id, t[1], g[1]);
            assert!(t[0] <= g[0] && t[4] <= g[4], "{}: {t:?} vs {g:?}", p.id);
        }
    }
}
