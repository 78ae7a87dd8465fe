#![cfg(not(target_arch = "wasm32"))]
//! The traced envelope (`envelope_with`) equals the grid-scan envelope (`envelope_grid_scan`)
//! on every feature wider than the traced method's guaranteed resolution W =
//! `traced::resolution(strength_step)` (COARSE grid steps): the grid scan finds a feature
//! narrower than one grid step only where a grid point happens to fall in it, the traced one a
//! feature narrower than W only where it is traced from a neighbouring pitch, so neither is
//! exact below W. Equal means, on both presets and on generated scenarios (roll, side current,
//! sensitivity with a residual element, flat track, no current, tool off, granular and
//! cohesive, and each tool-force model: the constant force, eq. 4.1 and a table):
//!
//! * every resolved edge of a mobile interval (the interval and the gap or axis end beside the
//!   edge both at least W wide) in either envelope has an edge of the same sense in the other
//!   within the tolerance (each is within tol/2 of a sign change), or within one grid step
//!   where the model's margins show more than one sign change in the grid brackets that hold
//!   the two (a feature narrower than a grid step, which bisection and the traced false
//!   position resolve to different roots);
//! * the three limit curves within the tolerance, or, where a feature narrower than W decides
//!   which edge is the first or the last, within W; present in both or in neither, except a
//!   traction curve at a pitch where the envelope that has it spans less than W with it or has
//!   only mobile intervals narrower than W (the traction intervals themselves are not in the envelope); the traction limits may also
//!   move to another interval's edge where the margins show a pocket or gap between the two;
//! * which lower limit governs, except where the two limits are within 2·tol, where a lower
//!   limit moved (as allowed above), or where one is
//!   mobile only in intervals narrower than W;
//! * the extreme pitches within 0.05°, or where every grid pitch between them has only mobile
//!   intervals narrower than W in both (the region vanishing in narrow pockets);
//! * the area ratios within the bound the narrow features explain, computed per pitch from
//!   both envelopes: the widths of their intervals and gaps narrower than W, plus tol per edge;
//! * the needed strengths as the curves, except an end set by an interval narrower than W.

use proptest::prelude::*;
use trencher_mobility::model::at_pitch::AtPitch;
use trencher_mobility::model::envelope::{envelope_grid_scan, traced, Envelope};
use trencher_mobility::model::shear::SoilState;
use trencher_mobility::model::stability::{Margins, Traction};
use trencher_mobility::scenario::{ForceTable, SoilKind, ToolForceModel};
use trencher_mobility::{envelope_with, presets, EnvelopeOptions, Scenario};

/// Two edges may differ by the tolerance (each is within half of it of the model's root),
/// plus rounding.
fn close(a: f64, b: f64, tol: f64) -> bool {
    (a - b).abs() <= tol + 1e-9
}

/// Edges of an interval list on [0, max]: (position, rising, resolved at resolution `w`).
fn edges(iv: &[[f64; 2]], max: f64, w: f64) -> Vec<(f64, bool, bool)> {
    let mut out = Vec::new();
    for (i, &[a, b]) in iv.iter().enumerate() {
        let wide = b - a >= w;
        let before = if i == 0 { a } else { a - iv[i - 1][1] };
        let after = iv.get(i + 1).map_or(max - b, |n| n[0] - b);
        if a > 1e-9 {
            out.push((a, true, wide && before >= w));
        }
        if b < max - 1e-9 {
            out.push((b, false, wide && after >= w));
        }
    }
    out
}

/// Per pitch, what narrow features can change the mobile length by: the widths of the
/// intervals and inner gaps narrower than `w`, plus `tol` per edge.
fn narrow_length(iv: &[[f64; 2]], w: f64, tol: f64) -> f64 {
    let mut l = 0.0;
    for (i, &[a, b]) in iv.iter().enumerate() {
        if b - a < w {
            l += b - a;
        }
        if let Some(n) = iv.get(i + 1) {
            if n[0] - b < w {
                l += n[0] - b;
            }
        }
        l += 2.0 * tol;
    }
    l
}

/// Every difference between the two envelopes beyond what features narrower than `w` explain
/// (see the module doc); empty when they agree.
fn differences(
    grid: &Envelope,
    traced: &Envelope,
    tol: f64,
    w: f64,
    sub_step: &dyn Fn(f64, f64, f64) -> bool,
) -> Vec<String> {
    let mut d = Vec::new();
    if grid.pitch_deg != traced.pitch_deg {
        d.push("pitch grids differ".into());
        return d;
    }
    let max = grid.strength_max;
    // The strength grid step (w is COARSE of them).
    let step_s = w / traced::COARSE as f64;
    let curve_ok = |a: Option<f64>, b: Option<f64>| match (a, b) {
        (Some(x), Some(y)) => close(x, y, tol) || (x - y).abs() < w,
        (None, None) => true,
        _ => false,
    };
    // One side without the curve: only where the other's traction (or mobile) interval there
    // is a single one narrower than w.
    // (The envelope does not carry the traction intervals: their span from the lower limit to
    // the upper one narrower than w, or no mobile strength of w there, is what can be told.)
    let narrow_only = |e: &Envelope, k: usize| {
        let span = match (e.horizontal_lower[k], e.horizontal_upper[k]) {
            (Some(a), Some(b)) => b - a < w,
            _ => true,
        };
        span || e.mobile[k].iter().all(|iv| iv[1] - iv[0] < w)
    };
    let mobile_narrow = |e: &Envelope, k: usize| e.mobile[k].iter().all(|iv| iv[1] - iv[0] < w);
    let mut bound = Vec::new();
    for (k, p) in grid.pitch_deg.iter().enumerate() {
        let (g, t) = (&grid.mobile[k], &traced.mobile[k]);
        for (this, other, name) in [(g, t, "grid"), (t, g, "traced")] {
            let theirs = edges(other, max, w);
            for (x, rising, resolved) in edges(this, max, w) {
                // Matched within tol; or, within one grid step, where the model itself shows
                // more than one change between the two edges (a sub-step feature, which the
                // two root refinements resolve differently).
                let matched = theirs.iter().any(|&(y, r, _)| {
                    r == rising && (close(x, y, tol) || ((x - y).abs() < step_s && sub_step(*p, x.min(y), x.max(y))))
                });
                if resolved && !matched {
                    d.push(format!("pitch {p}: {name}'s edge {x} unmatched: {g:?} vs {t:?}"));
                }
            }
        }
        bound.push(narrow_length(g, w, tol) + narrow_length(t, w, tol));
        let curves = [
            ("vertical_lower", &grid.vertical_lower, &traced.vertical_lower),
            ("horizontal_lower", &grid.horizontal_lower, &traced.horizontal_lower),
            ("horizontal_upper", &grid.horizontal_upper, &traced.horizontal_upper),
        ];
        for (name, a, b) in curves {
            let one_sided = match (a[k], b[k]) {
                (Some(_), None) => name != "vertical_lower" && narrow_only(grid, k),
                (None, Some(_)) => name != "vertical_lower" && narrow_only(traced, k),
                _ => false,
            };
            // Which traction interval overlaps the bearing interval most, or is the last one,
            // can turn on a pocket or gap narrower than w: where the margins show it (more than one
            // change between the two).
            let gap = name != "vertical_lower"
                && match (a[k], b[k]) {
                    (Some(x), Some(y)) => sub_step(*p, x.min(y), x.max(y)),
                    _ => false,
                };
            if !curve_ok(a[k], b[k]) && !one_sided && !gap {
                d.push(format!("pitch {p}: {name} {:?} vs {:?}", a[k], b[k]));
            }
        }
        if grid.governing_lower[k] != traced.governing_lower[k] {
            // Which lower limit governs may only differ where the two are within the tolerance.
            let tie = match (grid.vertical_lower[k], grid.horizontal_lower[k]) {
                (Some(v), Some(h)) => close(v, h, 2.0 * tol),
                _ => false,
            };
            // A lower limit that moved (judged above) may change which governs.
            let moved = |a: Option<f64>, b: Option<f64>| match (a, b) {
                (Some(x), Some(y)) => !close(x, y, tol),
                (x, y) => x.is_some() != y.is_some(),
            };
            let tie = tie
                || moved(grid.horizontal_lower[k], traced.horizontal_lower[k])
                || moved(grid.vertical_lower[k], traced.vertical_lower[k]);
            // Mobile in one only: a mobile set narrower than w.
            let tie = tie
                || match (grid.governing_lower[k], traced.governing_lower[k]) {
                    (Some(_), None) => mobile_narrow(grid, k),
                    (None, Some(_)) => mobile_narrow(traced, k),
                    _ => false,
                };
            if !tie {
                d.push(format!(
                    "pitch {p}: governing {:?} vs {:?}",
                    grid.governing_lower[k], traced.governing_lower[k]
                ));
            }
        }
    }
    // Or where every grid pitch between the two has only mobile intervals narrower than w in
    // both (the region vanishes there in pockets narrower than w).
    let mobile_narrow_all = |x: f64, y: f64| {
        grid.pitch_deg
            .iter()
            .enumerate()
            .filter(|(_, &q)| q >= x.min(y) - 1e-9 && q <= x.max(y) + 1e-9)
            .all(|(k, _)| mobile_narrow(grid, k) && mobile_narrow(traced, k))
    };
    for (name, a, b) in [
        ("max_pitch_deg", grid.max_pitch_deg, traced.max_pitch_deg),
        ("min_pitch_deg", grid.min_pitch_deg, traced.min_pitch_deg),
    ] {
        let ok = match (a, b) {
            (Some(x), Some(y)) => close(x, y, 0.05) || (mobile_narrow_all(x, y)),
            (None, None) => true,
            _ => false,
        };
        if !ok {
            d.push(format!("{name} {a:?} vs {b:?}"));
        }
    }
    // Areas: the trapezoid of the per-pitch bound, as the envelope integrates the lengths.
    let area = |lo: f64, hi: f64| {
        let mut s = 0.0;
        for k in 1..grid.pitch_deg.len() {
            let (p0, p1) = (grid.pitch_deg[k - 1], grid.pitch_deg[k]);
            if p0 >= lo - 1e-9 && p1 <= hi + 1e-9 {
                s += 0.5 * (bound[k - 1] + bound[k]) * (p1 - p0);
            }
        }
        s
    };
    let (p_lo, p_hi) = (grid.pitch_deg[0], grid.pitch_deg[grid.pitch_deg.len() - 1]);
    let total_bound = 100.0 * area(p_lo, p_hi) / ((p_hi - p_lo) * max);
    let eff_bound = 100.0 * area(-15.0, 15.0) / (30.0 * max);
    for (name, a, b, bnd) in [
        (
            "total_area_ratio_pct",
            grid.total_area_ratio_pct,
            traced.total_area_ratio_pct,
            total_bound,
        ),
        (
            "effective_area_ratio_pct",
            grid.effective_area_ratio_pct,
            traced.effective_area_ratio_pct,
            eff_bound,
        ),
    ] {
        if (a - b).abs() > bnd + 1e-9 {
            d.push(format!("{name} {a} vs {b} (bound {bnd})"));
        }
    }
    if grid.needed.keys().ne(traced.needed.keys()) {
        d.push("needed keys differ".into());
    }
    for (key, a) in &grid.needed {
        let b = traced.needed.get(key).copied().flatten();
        // The needed range runs from the first mobile interval's start to the last one's end:
        // where that interval is narrower than w in the envelope that has it, it may be missed.
        let k = key
            .parse::<f64>()
            .ok()
            .and_then(|p| grid.pitch_deg.iter().position(|&q| (q - p).abs() < 1e-9));
        let narrow_end = |e: &Envelope, first: bool| {
            k.and_then(|k| if first { e.mobile[k].first() } else { e.mobile[k].last() })
                .is_some_and(|iv| iv[1] - iv[0] < w)
        };
        let end_ok = |x: Option<f64>, y: Option<f64>, first: bool| {
            curve_ok(x, y) || narrow_end(grid, first) || narrow_end(traced, first)
        };
        let ok = end_ok(a.map(|x| x[0]), b.map(|x| x[0]), true) && end_ok(a.map(|x| x[1]), b.map(|x| x[1]), false);
        if !ok {
            d.push(format!("needed {key}: {a:?} vs {b:?}"));
        }
    }
    d
}

fn compare(s: &Scenario, o: &EnvelopeOptions) -> Vec<String> {
    let grid = envelope_grid_scan(s, o).expect("a valid scenario");
    let traced = envelope_with(s, o).expect("a valid scenario");
    // More than one sign change of the bearing or the traction margin in the grid brackets
    // that hold lo and hi (sampled tol/4 apart): a feature narrower than a grid step. Also
    // more than one change of the mobile verdict between lo and hi.
    let tol = o.tolerance;
    let step = o.strength_step;
    let sub_step = |pitch: f64, lo: f64, hi: f64| {
        let pc = AtPitch::new(s, pitch, Traction::Summed);
        let (a, b) = (
            ((lo / step).floor() * step).max(0.0),
            ((hi / step).ceil() * step).min(s.strength_max()),
        );
        let n = ((b - a) / (0.25 * tol)).ceil().max(1.0) as usize;
        let m: Vec<Margins> = (0..=n)
            .map(|i| pc.margins(&SoilState::new(s, a + (b - a) * i as f64 / n as f64)))
            .collect();
        let count = |f: &dyn Fn(&Margins) -> bool| m.windows(2).filter(|w| f(&w[0]) != f(&w[1])).count();
        count(&|m| m.vertical_kn >= 0.0) > 1
            || count(&|m| m.horizontal_kn >= 0.0) > 1
            || count(&|m| m.vertical_kn >= 0.0 && m.horizontal_kn >= 0.0) > 1
    };
    differences(&grid, &traced, tol, traced::resolution(o.strength_step), &sub_step)
}

#[test]
fn presets_traced_equal_the_grid_scan() {
    for p in presets::all() {
        let d = compare(&p.scenario(), &EnvelopeOptions::default());
        assert!(d.is_empty(), "{}: {d:#?}", p.id);
    }
}

/// A tool-force table with a curve for each soil: a force that rises with the strength, past
/// the presets' caps (160 kN in clay, 500 kN in sand) on the axis.
fn rising_table() -> ForceTable {
    ForceTable {
        cohesive: vec![[0.0, 20.0], [15.0, 60.0], [40.0, 150.0], [80.0, 260.0]],
        granular: vec![[0.0, 30.0], [30.0, 120.0], [60.0, 350.0], [90.0, 600.0]],
    }
}

#[test]
fn presets_with_a_force_that_follows_the_soil_traced_equal_the_grid_scan() {
    for p in presets::all() {
        for model in [ToolForceModel::Eq41, ToolForceModel::Table] {
            let mut s = p.scenario();
            s.tool.force_model = model;
            s.tool.force_table = rising_table();
            let d = compare(&s, &EnvelopeOptions::default());
            assert!(d.is_empty(), "{} {}: {d:#?}", p.id, model.as_str());
        }
    }
}

#[test]
fn the_comparison_can_fail() {
    // A shifted resolved edge, a missing wide interval, another extreme pitch, a missing curve
    // and an area off by more than the narrow features explain are all reported.
    let s = presets::cohesive();
    let o = EnvelopeOptions::default();
    let w = traced::resolution(o.strength_step);
    let diff = |a: &Envelope, b: &Envelope| differences(a, b, o.tolerance, w, &|_, _, _| false);
    let grid = envelope_grid_scan(&s, &o).expect("valid");
    let k = grid
        .mobile
        .iter()
        .position(|m| m.len() == 1 && m[0][0] > w && m[0][1] - m[0][0] > 2.0 * w)
        .expect("a pitch with one wide mobile interval");
    let mut t = grid.clone();
    t.mobile[k][0][0] += 1.5 * o.tolerance;
    assert!(!diff(&grid, &t).is_empty());
    let mut t = grid.clone();
    t.mobile[k].clear();
    assert!(!diff(&grid, &t).is_empty());
    let mut t = grid.clone();
    // Back to a pitch with a wide interval.
    t.max_pitch_deg = Some(t.pitch_deg[k]);
    assert!(!diff(&grid, &t).is_empty());
    let mut t = grid.clone();
    t.horizontal_upper[k] = None;
    assert!(!diff(&grid, &t).is_empty());
    let mut t = grid.clone();
    t.total_area_ratio_pct += 2.0;
    assert!(!diff(&grid, &t).is_empty());
    // A narrow pocket in one envelope only is no difference.
    let mut t = grid.clone();
    let top = t.mobile[k][0][1];
    if top + 0.5 * w < t.strength_max - 0.1 {
        t.mobile[k].push([top + 0.5 * w, top + 0.5 * w + 0.1]);
        assert!(diff(&grid, &t).is_empty(), "{:?}", diff(&grid, &t));
    }
    assert!(diff(&grid, &grid).is_empty());
}

/// A preset with the asymmetric and edge cases the tracing must follow.
#[derive(Clone, Debug)]
struct Variant {
    granular: bool,
    roll_deg: f64,
    current_ms: f64,
    current_dir_deg: f64,
    sensitivity: f64,
    residual_element: u32,
    flat: bool,
    tool: bool,
    grouser_scale: f64,
    weight_scale: f64,
    force_model: ToolForceModel,
}

fn arb_variant() -> impl Strategy<Value = Variant> {
    (
        any::<bool>(),
        prop_oneof![Just(0.0), -15.0f64..=15.0],
        prop_oneof![Just(0.0), 0.0f64..=1.5],
        prop_oneof![Just(0.0), Just(90.0), 0.0f64..=180.0],
        1.0f64..=6.0,
        prop_oneof![Just(0u32), 1u32..=20],
        prop::bool::weighted(0.2),
        any::<bool>(),
        0.5f64..=1.5,
        0.7f64..=1.3,
        prop::sample::select(ToolForceModel::ALL.to_vec()),
    )
        .prop_map(
            |(
                granular,
                roll_deg,
                current_ms,
                current_dir_deg,
                sensitivity,
                residual_element,
                flat,
                tool,
                gs,
                ws,
                fm,
            )| {
                Variant {
                    granular,
                    roll_deg,
                    current_ms,
                    current_dir_deg,
                    sensitivity,
                    residual_element,
                    flat,
                    tool,
                    grouser_scale: gs,
                    weight_scale: ws,
                    force_model: fm,
                }
            },
        )
}

/// The variant set through the field table (each value clamped to its field's range).
fn scenario_of(v: &Variant) -> Scenario {
    use trencher_mobility::scenario::fields::find;
    let mut s = if v.granular {
        presets::granular()
    } else {
        presets::cohesive()
    };
    let mut set = |key: &str, value: &dyn Fn(f64) -> f64| {
        let f = find(key).unwrap_or_else(|| panic!("no field {key}"));
        let x = value((f.get)(&s)).clamp(f.min, f.max);
        (f.set)(&mut s, x);
    };
    set("roll_deg", &|_| v.roll_deg);
    set("current_speed_ms", &|_| v.current_ms);
    set("current_angle_deg", &|_| v.current_dir_deg);
    set("sensitivity", &|_| v.sensitivity);
    set("residual_element", &|_| v.residual_element as f64);
    set("grouser_height_m", &|g| g * v.grouser_scale);
    set("submerged_weight_t", &|w| w * v.weight_scale);
    s.tracks.flat_track = v.flat;
    s.tool.active = v.tool;
    s.tool.force_model = v.force_model;
    s.tool.force_table = rising_table();
    assert_eq!(s.soil.kind == SoilKind::Granular, v.granular);
    s
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 48, ..ProptestConfig::default() })]

    #[test]
    fn generated_scenarios_traced_equal_the_grid_scan(v in arb_variant()) {
        let s = scenario_of(&v);
        prop_assume!(s.validate().is_ok());
        let d = compare(&s, &EnvelopeOptions::default());
        prop_assert!(d.is_empty(), "{v:?}: {d:#?}");
    }
}
