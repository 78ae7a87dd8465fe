//! The model at each station (thesis §8.3 step four; §5.7, §6.5 for the check itself).
//!
//! A station's verdict and margins come from
//! [`PitchCase::new`]`(scenario, pitch)` and [`PitchCase::margins`]`(&SoilState::new(scenario,
//! strength))`, the code `mobility check` runs, on a copy of the scenario with the station's
//! soil, sensitivity, roll and current. Consecutive stations with the same inputs and the
//! same pitch (to the bit) share one `PitchCase`, so the answers are exactly `check`'s.
//!
//! The needed-strength window is the envelope's grid-scan slice ([`grid_slice`]: both checks
//! at every grid point, eq. 5.38 per strength, refined by
//! bisection; the traction summed as `PitchCase::margins` sums it, so the window and the
//! verdict rest on the same margins) at the station's pitch and roll rounded to 0.1° (and a
//! route-given sensitivity to 0.01, current to 0.01 m/s and 1°), so that stations share it; it
//! is what the chart shows, the verdict does not use it.
//!
//! A station on a seabed steeper than the model's pitch range ([`StationPoint::steep`]) is not
//! run through the model: it is [`Verdict::NotAssessed`], without margins (NaN: `null` in JSON,
//! empty in the CSV) or window, a question about the file rather than a verdict.

use super::stations::StationPoint;
use super::RouteError;
use crate::model::envelope::{grid_slice, EnvelopeOptions, StrengthGrid};
use crate::model::shear::SoilState;
use crate::model::stability::{Failure, Margins, PitchCase, Traction};
use crate::scenario::{Scenario, SoilKind};
use serde::Serialize;
use std::collections::HashMap;

/// What happens at a station.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Verdict {
    Mobile,
    Sinking,
    DiggingIn,
    SlippingOnSurface,
    Tipping,
    /// No verdict: the seabed at the station is steeper than the model's pitch range (a slope
    /// between two soundings beyond ±40°, see [`super::seabed`]); the file is to be checked.
    NotAssessed,
}

impl Verdict {
    /// Every verdict, mobile first, not assessed last.
    pub const ALL: [Verdict; 6] = [
        Verdict::Mobile,
        Verdict::Sinking,
        Verdict::DiggingIn,
        Verdict::SlippingOnSurface,
        Verdict::Tipping,
        Verdict::NotAssessed,
    ];

    pub fn as_str(self) -> &'static str {
        match self {
            Verdict::Mobile => "mobile",
            Verdict::Sinking => "sinking",
            Verdict::DiggingIn => "digging_in",
            Verdict::SlippingOnSurface => "slipping_on_surface",
            Verdict::Tipping => "tipping",
            Verdict::NotAssessed => "not_assessed",
        }
    }

    /// The chart's words for a verdict ([`Failure::label`], issue 16 item 2): the strip chart's
    /// legend, the Route view and the envelope chart say the same; "not assessed" for a station
    /// on a seabed beyond the model's pitch range.
    pub fn label(self) -> &'static str {
        match self {
            Verdict::Mobile => Failure::None.label(),
            Verdict::Sinking => Failure::Sinking.label(),
            Verdict::DiggingIn => Failure::DiggingIn.label(),
            Verdict::SlippingOnSurface => Failure::SlippingOnSurface.label(),
            Verdict::Tipping => Failure::Tipping.label(),
            Verdict::NotAssessed => "not assessed",
        }
    }

    /// A verdict at risk: the model says the trencher fails (not mobile, and assessed).
    pub fn at_risk(self) -> bool {
        !matches!(self, Verdict::Mobile | Verdict::NotAssessed)
    }

    /// The margin that fails in this mode [kN]: vertical for sinking, horizontal for digging
    /// in and slipping, the smaller for tipping and mobile; NaN where not assessed.
    pub fn governing_margin(self, vertical_kn: f64, horizontal_kn: f64) -> f64 {
        match self {
            Verdict::Sinking => vertical_kn,
            Verdict::DiggingIn | Verdict::SlippingOnSurface => horizontal_kn,
            Verdict::Tipping | Verdict::Mobile => vertical_kn.min(horizontal_kn),
            Verdict::NotAssessed => f64::NAN,
        }
    }
}

impl From<Failure> for Verdict {
    fn from(f: Failure) -> Verdict {
        match f {
            Failure::None => Verdict::Mobile,
            Failure::Sinking => Verdict::Sinking,
            Failure::DiggingIn => Verdict::DiggingIn,
            Failure::SlippingOnSurface => Verdict::SlippingOnSurface,
            Failure::Tipping => Verdict::Tipping,
        }
    }
}

/// The check at one end of a strength range.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct EndResult {
    pub strength: f64,
    pub verdict: Verdict,
    pub vertical_margin_kn: f64,
    pub horizontal_margin_kn: f64,
}

/// One evaluated station.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Station {
    pub kp_km: f64,
    /// The stretch of route this station stands for: half-way to its neighbours [km].
    pub from_kp_km: f64,
    pub to_kp_km: f64,
    pub depth_m: f64,
    /// > 0 uphill in the direction of travel [°].
    pub pitch_deg: f64,
    /// Roll used [°] (> 0 starboard track lower).
    pub roll_deg: f64,
    pub soil: SoilKind,
    /// Su [kPa] or RD [%].
    pub strength: f64,
    pub strength_low: Option<f64>,
    pub strength_high: Option<f64>,
    /// Sensitivity, current speed [m/s] and angle [°] used.
    pub sensitivity: f64,
    pub current_speed_ms: f64,
    pub current_angle_deg: f64,
    pub verdict: Verdict,
    pub vertical_margin_kn: f64,
    pub horizontal_margin_kn: f64,
    /// At the range's low and high end (the strength itself where only one end is given).
    pub low: Option<EndResult>,
    pub high: Option<EndResult>,
    /// Mobile at both ends of the range; `None` without a range.
    pub mobile_over_range: Option<bool>,
    /// Lowest and highest mobile strength at this pitch; `None` where nothing is mobile.
    pub needed: Option<[f64; 2]>,
    /// The mobile strength intervals at this pitch (more than one where the envelope splits).
    pub needed_intervals: Vec<[f64; 2]>,
    /// The pitch the window was computed at (the station's, to 0.1°).
    pub window_pitch_deg: f64,
    /// The strength lies above the chart's axis (Su > 110 kPa): evaluated as it is (a real,
    /// stiff clay), but beyond what the envelope chart shows.
    pub above_chart: bool,
    /// Line of the nearest row of the route file, and its note.
    pub line: usize,
    pub note: String,
}

/// The inputs a station changes in the scenario, as bits (equal keys → equal scenarios).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
struct Key {
    /// 0 cohesive, 1 granular (`SoilKind` is not `Hash`).
    soil: u8,
    sensitivity: u64,
    roll: u64,
    speed: u64,
    angle: u64,
}

struct Inputs {
    soil: SoilKind,
    sensitivity: f64,
    roll: f64,
    speed: f64,
    angle: f64,
}

impl Inputs {
    fn key(&self) -> Key {
        Key {
            soil: self.soil as u8,
            sensitivity: self.sensitivity.to_bits(),
            roll: self.roll.to_bits(),
            speed: self.speed.to_bits(),
            angle: self.angle.to_bits(),
        }
    }
    fn apply(&self, base: &Scenario) -> Scenario {
        let mut s = base.clone();
        s.soil.kind = self.soil;
        s.soil.sensitivity = self.sensitivity;
        s.environment.roll_deg = self.roll;
        s.environment.current_speed_ms = self.speed;
        s.environment.current_angle_deg = self.angle;
        s
    }
}

impl Station {
    /// Route length this station stands for [km].
    pub fn length_km(&self) -> f64 {
        self.to_kp_km - self.from_kp_km
    }
}

fn round_to(x: f64, step: f64) -> f64 {
    (x / step).round() * step
}

fn inputs(base: &Scenario, p: &StationPoint, rounded: bool) -> Inputs {
    let r = |x: Option<f64>, step: f64, own: f64| match x {
        Some(v) if rounded => round_to(v, step),
        Some(v) => v,
        None => own,
    };
    let e = &base.environment;
    Inputs {
        soil: p.soil,
        // Rounding never leaves the field's range: its ends are multiples of the steps.
        sensitivity: r(p.sensitivity, 0.01, base.soil.sensitivity),
        roll: r(p.roll_deg, 0.1, e.roll_deg),
        speed: r(p.current_speed_ms, 0.01, e.current_speed_ms),
        angle: r(p.current_angle_deg, 1.0, e.current_angle_deg),
    }
}

fn end(pc: &PitchCase<'_>, s: &Scenario, x: f64) -> EndResult {
    let m = pc.margins(&SoilState::new(s, x));
    EndResult {
        strength: x,
        verdict: m.failure.into(),
        vertical_margin_kn: m.vertical_kn,
        horizontal_margin_kn: m.horizontal_kn,
    }
}

fn invalid(p: &StationPoint, e: crate::scenario::ValidationErrors) -> RouteError {
    RouteError {
        line: Some(p.line),
        column: e.0.first().map(|f| f.field.clone()),
        message: format!("the scenario with this row's values is not valid: {e}"),
    }
}

/// A station on a seabed beyond the model's pitch range: its inputs, no verdict, no margins.
fn not_assessed(p: &StationPoint, inp: &Inputs) -> Station {
    Station {
        verdict: Verdict::NotAssessed,
        vertical_margin_kn: f64::NAN,
        horizontal_margin_kn: f64::NAN,
        ..station_inputs(p, inp)
    }
}

/// A station's own inputs, as the file and its interpolation give them, with no assessment yet
/// (the verdict, margins, range ends and windows are filled in by the caller).
fn station_inputs(p: &StationPoint, inp: &Inputs) -> Station {
    Station {
        kp_km: p.kp_km,
        from_kp_km: p.from_kp_km,
        to_kp_km: p.to_kp_km,
        depth_m: p.depth_m,
        pitch_deg: p.pitch_deg,
        roll_deg: inp.roll,
        soil: p.soil,
        strength: p.strength,
        strength_low: p.strength_low,
        strength_high: p.strength_high,
        sensitivity: inp.sensitivity,
        current_speed_ms: inp.speed,
        current_angle_deg: inp.angle,
        verdict: Verdict::NotAssessed,
        vertical_margin_kn: f64::NAN,
        horizontal_margin_kn: f64::NAN,
        low: None,
        high: None,
        mobile_over_range: None,
        needed: None,
        needed_intervals: Vec::new(),
        window_pitch_deg: p.pitch_deg,
        above_chart: [Some(p.strength), p.strength_high]
            .iter()
            .flatten()
            .any(|&x| x > p.soil.strength_max()),
        line: p.line,
        note: p.note.clone(),
    }
}

/// Windows computed so far, per rounded inputs and pitch in tenths of a degree.
#[derive(Default)]
struct Windows {
    grids: HashMap<Key, (Scenario, StrengthGrid)>,
    slices: HashMap<(Key, i64), Vec<[f64; 2]>>,
}

impl Windows {
    fn get(&mut self, base: &Scenario, p: &StationPoint) -> (f64, Vec<[f64; 2]>) {
        let o = EnvelopeOptions::default();
        let inp = inputs(base, p, true);
        let key = inp.key();
        let tenths = (p.pitch_deg * 10.0).round() as i64;
        let pitch = tenths as f64 / 10.0;
        if let Some(v) = self.slices.get(&(key, tenths)) {
            return (pitch, v.clone());
        }
        let (s, grid) = self.grids.entry(key).or_insert_with(|| {
            let s = inp.apply(base);
            let g = StrengthGrid::new(&s, o.strength_step);
            (s, g)
        });
        let mobile = grid_slice(s, pitch, grid, o.tolerance, Traction::Summed).mobile;
        self.slices.insert((key, tenths), mobile.clone());
        (pitch, mobile)
    }
}

/// The needed-strength windows of one scenario computed so far, kept from one call of
/// [`evaluate_with`] to the next: the app assesses a route in parts, a few per animation frame,
/// and the windows (one pitch slice per rounded inputs and pitch) are most of the work. A call
/// with another scenario starts afresh.
#[derive(Default)]
pub struct RouteCache {
    base: Option<Scenario>,
    windows: Windows,
}

/// Evaluate every station (the scenario is validated first, and each station's copy of it).
pub fn evaluate(base: &Scenario, points: &[StationPoint]) -> Result<Vec<Station>, RouteError> {
    evaluate_with(&mut RouteCache::default(), base, points)
}

/// [`evaluate`] on a part of a route, reusing the windows that `cache` holds for `base`: the
/// parts of a route evaluated in turn give the stations `evaluate` gives for the whole.
pub fn evaluate_with(
    cache: &mut RouteCache,
    base: &Scenario,
    points: &[StationPoint],
) -> Result<Vec<Station>, RouteError> {
    base.validate()
        .map_err(|e| RouteError::whole(format!("the scenario is not valid: {e}")))?;
    if cache.base.as_ref() != Some(base) {
        *cache = RouteCache {
            base: Some(base.clone()),
            windows: Windows::default(),
        };
    }
    let windows = &mut cache.windows;
    let mut out = Vec::with_capacity(points.len());
    let mut k = 0;
    while k < points.len() {
        // A run of stations with the same inputs shares one scenario copy.
        let inp = inputs(base, &points[k], false);
        let key = inp.key();
        let mut end_run = k + 1;
        while end_run < points.len() && inputs(base, &points[end_run], false).key() == key {
            end_run += 1;
        }
        let s = inp.apply(base);
        s.validate().map_err(|e| invalid(&points[k], e))?;
        let mut cached: Option<PitchCase<'_>> = None;
        for p in &points[k..end_run] {
            if p.steep {
                out.push(not_assessed(p, &inp));
                continue;
            }
            let pc = match cached.take() {
                Some(pc) if pc.pitch_deg.to_bits() == p.pitch_deg.to_bits() => pc,
                _ => PitchCase::new(&s, p.pitch_deg),
            };
            let m: Margins = pc.margins(&SoilState::new(&s, p.strength));
            let ranged = p.strength_low.is_some() || p.strength_high.is_some();
            let (low, high) = if ranged {
                (
                    Some(end(&pc, &s, p.strength_low.unwrap_or(p.strength))),
                    Some(end(&pc, &s, p.strength_high.unwrap_or(p.strength))),
                )
            } else {
                (None, None)
            };
            let (window_pitch_deg, needed_intervals) = windows.get(base, p);
            let needed = match (needed_intervals.first(), needed_intervals.last()) {
                (Some(a), Some(b)) => Some([a[0], b[1]]),
                _ => None,
            };
            out.push(Station {
                verdict: m.failure.into(),
                vertical_margin_kn: m.vertical_kn,
                horizontal_margin_kn: m.horizontal_kn,
                mobile_over_range: match (low, high) {
                    (Some(l), Some(h)) => Some(l.verdict == Verdict::Mobile && h.verdict == Verdict::Mobile),
                    _ => None,
                },
                low,
                high,
                needed,
                needed_intervals,
                window_pitch_deg,
                ..station_inputs(p, &inp)
            });
            cached = Some(pc);
        }
        k = end_run;
    }
    Ok(out)
}
