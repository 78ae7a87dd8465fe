//! Iteration and the mobility envelope (thesis §6.6, §7.1, MODEL-NOTES §7): per pitch the
//! strengths where both checks hold, the three limit curves, and the thesis's figures.
//!
//! Per pitch the strength axis is scanned on a grid and every sign change of a margin is
//! refined by bisection to [`EnvelopeOptions::tolerance`], so boundaries are within 0.1 kPa or
//! 0.1 % of the model's own (a root refinement, not the grid).

use crate::model::shear::SoilState;
use crate::model::stability::PitchCase;
use crate::scenario::{Scenario, SoilKind, ValidationErrors};
use serde::Serialize;
use std::collections::BTreeMap;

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

/// Sorted, disjoint closed intervals.
type Intervals = Vec<[f64; 2]>;

/// Bisect the boundary between `lo` (state `ok_lo`) and `hi` (the other state) of `ok`;
/// `lo` may lie above `hi`.
fn bisect(mut lo: f64, mut hi: f64, ok_lo: bool, tol: f64, ok: &mut impl FnMut(f64) -> bool) -> f64 {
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
fn refine(grid: &[f64], flags: &[bool], tol: f64, mut ok: impl FnMut(f64) -> bool) -> Intervals {
    let mut out = Vec::new();
    let mut start: Option<f64> = None;
    for k in 0..grid.len() {
        let here = flags[k];
        if k == 0 {
            if here {
                start = Some(grid[0]);
            }
            continue;
        }
        if here != flags[k - 1] {
            let edge = bisect(grid[k - 1], grid[k], flags[k - 1], tol, &mut ok);
            if here {
                start = Some(edge);
            } else if let Some(s0) = start.take() {
                out.push([s0, edge]);
            }
        }
    }
    if let (Some(s0), Some(&last)) = (start, grid.last()) {
        out.push([s0, last]);
    }
    out
}

fn intersect(a: &Intervals, b: &Intervals) -> Intervals {
    let mut out = Vec::new();
    let (mut i, mut j) = (0, 0);
    while i < a.len() && j < b.len() {
        let lo = a[i][0].max(b[j][0]);
        let hi = a[i][1].min(b[j][1]);
        if hi > lo {
            out.push([lo, hi]);
        }
        if a[i][1] < b[j][1] {
            i += 1;
        } else {
            j += 1;
        }
    }
    out
}

/// The envelope at one pitch.
#[derive(Clone, Debug, PartialEq)]
pub struct PitchSlice {
    pub vertical: Intervals,
    pub horizontal: Intervals,
    pub mobile: Intervals,
}

/// The strength grid and its soil states, built once and shared by all pitches.
pub struct StrengthGrid {
    pub strengths: Vec<f64>,
    pub soils: Vec<SoilState>,
}

impl StrengthGrid {
    pub fn new(s: &Scenario, step: f64) -> StrengthGrid {
        let max = s.strength_max();
        let n = (max / step).ceil().clamp(2.0, 10_000.0) as usize;
        let strengths: Vec<f64> = (0..=n).map(|k| max * k as f64 / n as f64).collect();
        let soils = strengths.iter().map(|&x| SoilState::new(s, x)).collect();
        StrengthGrid { strengths, soils }
    }
}

/// Scan one pitch.
pub fn slice(s: &Scenario, pitch_deg: f64, grid: &StrengthGrid, tol: f64) -> PitchSlice {
    let pc = PitchCase::new(s, pitch_deg);
    if pc.tipping {
        return PitchSlice {
            vertical: vec![],
            horizontal: vec![],
            mobile: vec![],
        };
    }
    let margins: Vec<_> = grid.soils.iter().map(|soil| pc.margins(soil)).collect();
    let v: Vec<bool> = margins.iter().map(|m| m.vertical_kn >= 0.0).collect();
    let h: Vec<bool> = margins.iter().map(|m| m.horizontal_kn >= 0.0).collect();
    let vertical = refine(&grid.strengths, &v, tol, |x| {
        pc.vertical_margin(&SoilState::new(s, x)) >= 0.0
    });
    let horizontal = refine(&grid.strengths, &h, tol, |x| {
        pc.margins(&SoilState::new(s, x)).horizontal_kn >= 0.0
    });
    let mobile = intersect(&vertical, &horizontal);
    PitchSlice {
        vertical,
        horizontal,
        mobile,
    }
}

/// Whether any strength is mobile at `pitch_deg`: a mobile grid point answers at once, else
/// the full refined slice decides (a narrow interval between grid points still counts).
fn any_mobile(s: &Scenario, pitch_deg: f64, grid: &StrengthGrid, tol: f64) -> bool {
    let pc = PitchCase::new(s, pitch_deg);
    if pc.tipping {
        return false;
    }
    let hit = grid.soils.iter().any(|soil| {
        let m = pc.margins(soil);
        m.vertical_kn >= 0.0 && m.horizontal_kn >= 0.0
    });
    hit || !slice(s, pitch_deg, grid, tol).mobile.is_empty()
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

/// The envelope of a scenario (validated first).
pub fn envelope(s: &Scenario) -> Result<Envelope, ValidationErrors> {
    envelope_with(s, &EnvelopeOptions::default())
}

/// The envelope with explicit options.
pub fn envelope_with(s: &Scenario, o: &EnvelopeOptions) -> Result<Envelope, ValidationErrors> {
    s.validate()?;
    let grid = StrengthGrid::new(s, o.strength_step);
    let steps = ((o.pitch_max_deg - o.pitch_min_deg) / o.pitch_step_deg)
        .round()
        .clamp(1.0, 10_000.0) as usize;
    let pitch: Vec<f64> = (0..=steps)
        .map(|k| o.pitch_min_deg + k as f64 * o.pitch_step_deg)
        .collect();
    let slices: Vec<PitchSlice> = pitch.iter().map(|&p| slice(s, p, &grid, o.tolerance)).collect();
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
    let any = |p: f64| any_mobile(s, p, &grid, o.tolerance);
    let pitch_tol = 0.05;
    let max_pitch = len.iter().rposition(|&l| l > 0.0).map(|k| match pitch.get(k + 1) {
        Some(&next) => bisect(pitch[k], next, true, pitch_tol, &mut |p| any(p)),
        None => pitch[k],
    });
    let min_pitch = len.iter().position(|&l| l > 0.0).map(|k| {
        if k > 0 {
            bisect(pitch[k], pitch[k - 1], true, pitch_tol, &mut |p| any(p))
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
                own = slice(s, p, &grid, o.tolerance);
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
    let pc = PitchCase::new(s, pitch_deg);
    Ok(pc.explain(&SoilState::new(s, strength)))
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
    fn intersect_intervals() {
        let a = vec![[0.0, 5.0], [7.0, 10.0]];
        let b = vec![[3.0, 8.0]];
        assert_eq!(intersect(&a, &b), vec![[3.0, 5.0], [7.0, 8.0]]);
    }

    #[test]
    fn trapezoid_area() {
        let p = [-1.0, 0.0, 1.0];
        let l = [0.0, 2.0, 0.0];
        assert!((area_between(&p, &l, -1.0, 1.0) - 2.0).abs() < 1e-12);
        assert!((area_between(&p, &l, 0.0, 1.0) - 1.0).abs() < 1e-12);
    }
}
