//! The probability of failing along a route (issue 18 item 3).
//!
//! Each sample is a scenario drawn from the spreads ([`crate::model::probability`]) and, per
//! station, a strength: a station with `strength_low` and `strength_high` reads them as the
//! bounds of a **uniform** distribution (not a confidence interval), a station with one of
//! them as the bounds with its strength at the other end, and a station with neither its
//! strength times the sample's strength factor (the `strength` spread, 1 without one). The
//! stations are then assessed as `mobility route` assesses them ([`super::verdicts::evaluate`],
//! the look-up included), with a station's own columns (sensitivity, cross slope, current) in
//! place of the sampled values where the file gives them.
//!
//! Per station, P(fail) is the share of samples in which it is not mobile (a station on a
//! slope beyond the pitch range is not assessed in any sample) and the main failure the most
//! frequent among them. The summary gives the expected length at risk, Σ P(fail) × the
//! station's length, and the stretches where P(fail) ≥ [`RISK_LEVEL`].
//!
//! The station quantile is one more dimension of the design, the same for every station of a
//! sample (a soil weaker or stronger than interpreted all along); P(fail) per station and the
//! expected length do not depend on that choice, only joint statements would.

use super::stations::StationPoint;
use super::verdicts::{evaluate, Verdict};
use super::{Route, RouteError, RouteOptions};
use crate::model::probability::sampling::batch_points;
use crate::model::probability::{batch_samples, ProbabilityOptions};
use crate::scenario::Scenario;
use serde::Serialize;

/// The P(fail) from which a stretch is listed.
pub const RISK_LEVEL: f64 = 0.1;

/// The failure modes counted per station, in this order.
const MODES: [Verdict; 4] = [
    Verdict::Sinking,
    Verdict::DiggingIn,
    Verdict::SlippingOnSurface,
    Verdict::Tipping,
];

/// One station's risk.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct StationRisk {
    pub kp_km: f64,
    /// Share of the samples in which the station fails; null where it is not assessed.
    pub p_fail: Option<f64>,
    /// The most frequent failure among them; null where no sample fails.
    pub main_failure: Option<Verdict>,
}

/// A stretch with P(fail) ≥ [`RISK_LEVEL`].
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct RiskStretch {
    pub start_kp_km: f64,
    pub end_kp_km: f64,
    /// The length of its stations with P(fail) ≥ the level (runs less than
    /// [`MERGE_GAP_M`](super::MERGE_GAP_M) apart are one stretch) [km].
    pub length_km: f64,
    pub max_p_fail: f64,
    pub max_kp_km: f64,
    /// The most frequent failure over the stretch's failing samples.
    pub main_failure: Option<Verdict>,
}

/// The route's risk under the spreads.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct RouteRisk {
    pub samples: usize,
    pub rejected: usize,
    pub seed: u64,
    /// How `strength_low`/`strength_high` are read.
    pub strength_range: &'static str,
    pub stations: Vec<StationRisk>,
    /// Σ P(fail) × station length [km].
    pub expected_km_at_risk: f64,
    pub risk_level: f64,
    pub stretches: Vec<RiskStretch>,
}

/// The sampled strength of a station at quantile `u`, with the strength factor `f`.
fn sampled_strength(p: &StationPoint, u: f64, f: f64) -> f64 {
    match (p.strength_low, p.strength_high) {
        (None, None) => (p.strength * f).max(0.0),
        (lo, hi) => {
            let (a, b) = (lo.unwrap_or(p.strength), hi.unwrap_or(p.strength));
            let (a, b) = (a.min(b), a.max(b));
            a + u * (b - a)
        }
    }
}

/// P(fail) per station over `o.samples` samples of `base`'s spreads.
pub fn route_risk(
    base: &Scenario,
    route: &Route,
    options: &RouteOptions,
    o: &ProbabilityOptions,
) -> Result<RouteRisk, RouteError> {
    base.validate().map_err(|e| RouteError::whole(e.to_string()))?;
    if !(1..=crate::model::probability::MAX_SAMPLES).contains(&o.samples) {
        return Err(RouteError::whole(format!(
            "samples = {} is out of range; allowed 1 … {}",
            o.samples,
            crate::model::probability::MAX_SAMPLES
        )));
    }
    let base_points = route.stations(base.tracks.track_length_m, options)?;
    let n = base_points.len();
    let mut fails = vec![0u32; n];
    let mut modes = vec![[0u32; 4]; n];
    let mut assessed = vec![true; n];
    let (mut kept, mut rejected) = (0usize, 0usize);
    let mut taken = 0;
    let mut batch = 0;
    while taken < o.samples {
        let samples = batch_samples(base, o.design, o.seed, batch);
        // The station quantile: one more dimension, its own Latin hypercube.
        let quantiles = batch_points(o.design, o.seed ^ 0x5354_4154_494f_4e53, batch, 1);
        for (sample, u) in samples.iter().zip(&quantiles).take(o.samples - taken) {
            taken += 1;
            let s = &sample.scenario;
            if s.validate().is_err() {
                rejected += 1;
                continue;
            }
            let points = if s.tracks.track_length_m == base.tracks.track_length_m {
                None
            } else {
                Some(route.stations(s.tracks.track_length_m, options)?)
            };
            let mut points = points.unwrap_or_else(|| base_points.clone());
            for p in &mut points {
                p.strength = sampled_strength(p, u[0], sample.strength_factor);
                p.strength_low = None;
                p.strength_high = None;
            }
            let stations = match evaluate(s, &points) {
                Ok(st) => st,
                Err(_) => {
                    rejected += 1;
                    continue;
                }
            };
            kept += 1;
            for (k, st) in stations.iter().enumerate().take(n) {
                match st.verdict {
                    Verdict::NotAssessed => assessed[k] = false,
                    Verdict::Mobile => {}
                    v => {
                        fails[k] += 1;
                        if let Some(m) = MODES.iter().position(|&x| x == v) {
                            modes[k][m] += 1;
                        }
                    }
                }
            }
        }
        batch += 1;
    }
    let main = |m: &[u32; 4]| -> Option<Verdict> {
        let (k, c) = m
            .iter()
            .enumerate()
            .fold((0, 0), |best, (k, &c)| if c > best.1 { (k, c) } else { best });
        (c > 0).then_some(MODES[k])
    };
    let denom = kept.max(1) as f64;
    let stations: Vec<StationRisk> = base_points
        .iter()
        .enumerate()
        .map(|(k, p)| StationRisk {
            kp_km: p.kp_km,
            p_fail: (assessed[k] && kept > 0).then(|| f64::from(fails[k]) / denom),
            main_failure: main(&modes[k]),
        })
        .collect();
    let length = |p: &StationPoint| (p.to_kp_km - p.from_kp_km).abs();
    let expected_km_at_risk = stations
        .iter()
        .zip(&base_points)
        .map(|(s, p)| s.p_fail.unwrap_or(0.0) * length(p))
        .sum();
    // The stretches: runs of stations at or above the level, in KP order.
    let mut stretches: Vec<RiskStretch> = Vec::new();
    let mut run: Option<(usize, usize)> = None;
    let close = |a: usize, b: usize, out: &mut Vec<RiskStretch>| {
        let mut m = [0u32; 4];
        let (mut max_p, mut max_kp) = (0.0, base_points[a].kp_km);
        for k in a..=b {
            for i in 0..4 {
                m[i] += modes[k][i];
            }
            let p = stations[k].p_fail.unwrap_or(0.0);
            if p > max_p {
                max_p = p;
                max_kp = stations[k].kp_km;
            }
        }
        let (s0, s1) = (&base_points[a], &base_points[b]);
        let (start, end) = (s0.from_kp_km.min(s1.to_kp_km), s0.from_kp_km.max(s1.to_kp_km));
        out.push(RiskStretch {
            start_kp_km: start,
            end_kp_km: end,
            length_km: (a..=b)
                .filter(|&k| stations[k].p_fail.is_some_and(|p| p >= RISK_LEVEL))
                .map(|k| length(&base_points[k]))
                .sum(),
            max_p_fail: max_p,
            max_kp_km: max_kp,
            main_failure: main(&m),
        });
    };
    // Runs of stations at or above the level, then runs less than MERGE_GAP_M apart joined.
    let mut runs: Vec<(usize, usize)> = Vec::new();
    for (k, s) in stations.iter().enumerate() {
        let hit = s.p_fail.is_some_and(|p| p >= RISK_LEVEL);
        run = match (run, hit) {
            (None, true) => Some((k, k)),
            (Some((a, _)), true) => Some((a, k)),
            (Some(r), false) => {
                runs.push(r);
                None
            }
            (None, false) => None,
        };
    }
    runs.extend(run);
    let mut joined: Vec<(usize, usize)> = Vec::new();
    for r in runs {
        match joined.last_mut() {
            Some(last)
                if (base_points[r.0].kp_km - base_points[last.1].kp_km).abs() * 1000.0
                    < super::MERGE_GAP_M + length(&base_points[r.0]) * 1000.0 =>
            {
                last.1 = r.1
            }
            _ => joined.push(r),
        }
    }
    for (a, b) in joined {
        close(a, b, &mut stretches);
    }
    Ok(RouteRisk {
        samples: kept,
        rejected,
        seed: o.seed,
        strength_range: "uniform between strength_low and strength_high",
        stations,
        expected_km_at_risk,
        risk_level: RISK_LEVEL,
        stretches,
    })
}

/// The risk as text, after the route's own table.
pub fn table(r: &RouteRisk) -> String {
    use std::fmt::Write;
    let mut out = String::new();
    let _ = writeln!(
        out,
        "\nProbability of failing, {} samples (seed {}; strength_low … strength_high read as a uniform){}",
        r.samples,
        r.seed,
        if r.rejected > 0 {
            format!(", {} refused", r.rejected)
        } else {
            String::new()
        }
    );
    let _ = writeln!(out, "  expected length at risk {:.3} km", r.expected_km_at_risk);
    if r.stretches.is_empty() {
        let _ = writeln!(out, "  no stretch with P(fail) ≥ {:.0} %", 100.0 * r.risk_level);
        return out;
    }
    let _ = writeln!(
        out,
        "  stretches with P(fail) ≥ {:.0} %:\n  {:>10} {:>10} {:>10} {:>10} {:>10}  main failure",
        100.0 * r.risk_level,
        "from km",
        "to km",
        "km",
        "max P",
        "at km"
    );
    for s in &r.stretches {
        let _ = writeln!(
            out,
            "  {:>10.3} {:>10.3} {:>10.3} {:>9.0} % {:>10.3}  {}",
            s.start_kp_km,
            s.end_kp_km,
            s.length_km,
            100.0 * s.max_p_fail,
            s.max_kp_km,
            s.main_failure.map(|v| v.label()).unwrap_or("—")
        );
    }
    out
}

/// The route's CSV ([`super::output::csv`]) with two more columns per station: `p_fail` and
/// `main_failure_p` (the most frequent failure among the failing samples).
pub fn csv(a: &super::Assessment, r: &RouteRisk) -> Result<String, String> {
    let text = super::output::csv(a)?;
    let e = |e: csv::Error| format!("CSV: {e}");
    let mut rd = csv::ReaderBuilder::new()
        .has_headers(false)
        .from_reader(text.as_bytes());
    let mut w = csv::Writer::from_writer(Vec::new());
    for (k, rec) in rd.records().enumerate() {
        let mut rec = rec.map_err(e)?;
        if k == 0 {
            rec.push_field("p_fail");
            rec.push_field("main_failure_p");
        } else {
            let s = r.stations.get(k - 1);
            rec.push_field(&s.and_then(|s| s.p_fail).map(|p| format!("{p:.4}")).unwrap_or_default());
            rec.push_field(s.and_then(|s| s.main_failure).map(|v| v.as_str()).unwrap_or(""));
        }
        w.write_record(&rec).map_err(e)?;
    }
    let bytes = w.into_inner().map_err(|e| format!("CSV: {e}"))?;
    String::from_utf8(bytes).map_err(|e| format!("CSV: {e}"))
}

/// The route's JSON with the risk as `probability`.
pub fn json(a: &super::Assessment, r: &RouteRisk) -> Result<String, String> {
    let mut v = serde_json::to_value(a).map_err(|e| format!("JSON: {e}"))?;
    if let Some(o) = v.as_object_mut() {
        o.insert(
            "probability".into(),
            serde_json::to_value(r).map_err(|e| format!("JSON: {e}"))?,
        );
    }
    serde_json::to_string_pretty(&v)
        .map(|s| s + "\n")
        .map_err(|e| format!("JSON: {e}"))
}
