//! The route's summary: length and share per verdict, and the contiguous stretches at risk
//! (thesis §8.3: "find the risky locations before the trencher gets there"), for the
//! interpreted strength and for the ends of the CPT range; and what the file's seabed says
//! (the column read, the gaps between soundings, the slopes beyond the model's pitch range).

use super::seabed::SeabedReport;
use super::verdicts::{Station, Verdict};
use serde::Serialize;

/// Route length with one verdict.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct VerdictShare {
    pub verdict: Verdict,
    pub length_km: f64,
    pub share_pct: f64,
    pub stations: usize,
}

/// A contiguous stretch of stations with the same failure mode.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Stretch {
    /// From the start of its first station's length to the end of its last's [km].
    pub start_kp_km: f64,
    pub end_kp_km: f64,
    pub mode: Verdict,
    /// The most negative margin of the failing check in the stretch [kN].
    pub worst_margin_kn: f64,
    /// Where that margin is.
    pub worst_kp_km: f64,
    pub stations: usize,
}

/// Shares and stretches for one strength (interpreted, low end or high end).
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct RangeSummary {
    pub by_verdict: Vec<VerdictShare>,
    pub stretches: Vec<Stretch>,
}

/// The whole summary.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Summary {
    pub start_kp_km: f64,
    pub end_kp_km: f64,
    pub length_km: f64,
    pub stations: usize,
    /// At the interpreted strength.
    pub nominal: RangeSummary,
    /// At the low and high ends of the range (stations without a range count with their
    /// strength); `None` when no station has a range.
    pub low: Option<RangeSummary>,
    pub high: Option<RangeSummary>,
    /// Stations with a range that are mobile at one end and not at the other.
    pub range_changes_verdict: usize,
    /// The seabed column read, the gaps between soundings and the steep slopes (whose
    /// stations are [`Verdict::NotAssessed`]).
    pub seabed: SeabedReport,
}

fn range_summary(stations: &[Station], at: impl Fn(&Station) -> (Verdict, f64, f64)) -> RangeSummary {
    let total: f64 = stations.iter().map(|s| s.length_km()).sum();
    let by_verdict = Verdict::ALL
        .iter()
        .map(|&v| {
            let (len, n) = stations
                .iter()
                .filter(|s| at(s).0 == v)
                .fold((0.0, 0), |(l, n), s| (l + s.length_km(), n + 1));
            VerdictShare {
                verdict: v,
                length_km: len,
                share_pct: if total > 0.0 { 100.0 * len / total } else { 0.0 },
                stations: n,
            }
        })
        .collect();
    let mut stretches: Vec<Stretch> = Vec::new();
    let mut prev: Option<Verdict> = None;
    for s in stations {
        let (v, vm, hm) = at(s);
        let margin = v.governing_margin(vm, hm);
        let (lo, hi) = (s.from_kp_km, s.to_kp_km);
        if !v.at_risk() {
            prev = None;
            continue;
        }
        match stretches.last_mut() {
            Some(st) if prev == Some(v) => {
                st.end_kp_km = hi;
                st.stations += 1;
                if margin < st.worst_margin_kn {
                    st.worst_margin_kn = margin;
                    st.worst_kp_km = s.kp_km;
                }
            }
            _ => stretches.push(Stretch {
                start_kp_km: lo,
                end_kp_km: hi,
                mode: v,
                worst_margin_kn: margin,
                worst_kp_km: s.kp_km,
                stations: 1,
            }),
        }
        prev = Some(v);
    }
    RangeSummary { by_verdict, stretches }
}

/// Summarise evaluated stations (in KP order), with the route's seabed report
/// ([`Route::seabed_report`](super::Route::seabed_report)).
pub fn summarise(stations: &[Station], seabed: SeabedReport) -> Summary {
    let nominal = range_summary(stations, |s| (s.verdict, s.vertical_margin_kn, s.horizontal_margin_kn));
    let ranged = stations.iter().any(|s| s.low.is_some());
    let end_of = |pick: fn(&Station) -> Option<super::EndResult>| {
        move |s: &Station| match pick(s) {
            Some(e) => (e.verdict, e.vertical_margin_kn, e.horizontal_margin_kn),
            None => (s.verdict, s.vertical_margin_kn, s.horizontal_margin_kn),
        }
    };
    let (start, end) = match (stations.first(), stations.last()) {
        (Some(a), Some(b)) => (a.kp_km, b.kp_km),
        _ => (0.0, 0.0),
    };
    Summary {
        start_kp_km: start,
        end_kp_km: end,
        length_km: end - start,
        stations: stations.len(),
        nominal,
        low: ranged.then(|| range_summary(stations, end_of(|s| s.low))),
        high: ranged.then(|| range_summary(stations, end_of(|s| s.high))),
        range_changes_verdict: stations
            .iter()
            .filter(|s| {
                matches!((s.low, s.high), (Some(l), Some(h)) if (l.verdict == Verdict::Mobile) != (h.verdict == Verdict::Mobile))
            })
            .count(),
        seabed,
    }
}
