#![cfg(not(target_arch = "wasm32"))]
//! The traced envelope (`envelope_with`) equals the grid-scan envelope (`envelope_grid_scan`)
//! within the tolerance: every interval edge, the three limit curves, which limit governs, the
//! extreme pitches, the area ratios and the needed strengths; on both presets and on generated
//! scenarios (roll, side current, sensitivity with a residual element, flat track, no current,
//! tool off, granular and cohesive).

use proptest::prelude::*;
use trencher_mobility::model::envelope::{envelope_grid_scan, Envelope};
use trencher_mobility::scenario::SoilKind;
use trencher_mobility::{envelope_with, presets, EnvelopeOptions, Scenario};

/// Two edges may differ by the tolerance (each is within half of it of the model's root),
/// plus rounding.
fn close(a: f64, b: f64, tol: f64) -> bool {
    (a - b).abs() <= tol + 1e-9
}

fn close_opt(a: Option<f64>, b: Option<f64>, tol: f64) -> bool {
    match (a, b) {
        (Some(x), Some(y)) => close(x, y, tol),
        (None, None) => true,
        _ => false,
    }
}

/// Every difference between the two envelopes beyond `tol` (strength) and the pitch
/// tolerance of the extreme pitches (0.05°); empty when they agree.
fn differences(grid: &Envelope, traced: &Envelope, tol: f64) -> Vec<String> {
    let mut d = Vec::new();
    if grid.pitch_deg != traced.pitch_deg {
        d.push("pitch grids differ".into());
        return d;
    }
    for (k, p) in grid.pitch_deg.iter().enumerate() {
        let (g, t) = (&grid.mobile[k], &traced.mobile[k]);
        if g.len() != t.len()
            || g.iter()
                .zip(t)
                .any(|(a, b)| !close(a[0], b[0], tol) || !close(a[1], b[1], tol))
        {
            d.push(format!("pitch {p}: mobile {g:?} vs {t:?}"));
        }
        let curves = [
            ("vertical_lower", &grid.vertical_lower, &traced.vertical_lower),
            ("horizontal_lower", &grid.horizontal_lower, &traced.horizontal_lower),
            ("horizontal_upper", &grid.horizontal_upper, &traced.horizontal_upper),
        ];
        for (name, a, b) in curves {
            if !close_opt(a[k], b[k], tol) {
                d.push(format!("pitch {p}: {name} {:?} vs {:?}", a[k], b[k]));
            }
        }
        if grid.governing_lower[k] != traced.governing_lower[k] {
            // Which lower limit governs may only differ where the two are within the tolerance.
            let tie = match (grid.vertical_lower[k], grid.horizontal_lower[k]) {
                (Some(v), Some(h)) => close(v, h, 2.0 * tol),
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
    for (name, a, b) in [
        ("max_pitch_deg", grid.max_pitch_deg, traced.max_pitch_deg),
        ("min_pitch_deg", grid.min_pitch_deg, traced.min_pitch_deg),
    ] {
        if !close_opt(a, b, 0.05) {
            d.push(format!("{name} {a:?} vs {b:?}"));
        }
    }
    // Areas: every length differs by at most 2·tol per interval.
    let n_iv = grid.mobile.iter().map(Vec::len).max().unwrap_or(0).max(1) as f64;
    let area_tol = 100.0 * 2.0 * tol * n_iv / grid.strength_max;
    for (name, a, b) in [
        (
            "total_area_ratio_pct",
            grid.total_area_ratio_pct,
            traced.total_area_ratio_pct,
        ),
        (
            "effective_area_ratio_pct",
            grid.effective_area_ratio_pct,
            traced.effective_area_ratio_pct,
        ),
    ] {
        if !close(a, b, area_tol) {
            d.push(format!("{name} {a} vs {b}"));
        }
    }
    if grid.needed.keys().ne(traced.needed.keys()) {
        d.push("needed keys differ".into());
    }
    for (key, a) in &grid.needed {
        let b = traced.needed.get(key).copied().flatten();
        let ok = match (a, b) {
            (Some(x), Some(y)) => close(x[0], y[0], tol) && close(x[1], y[1], tol),
            (None, None) => true,
            _ => false,
        };
        if !ok {
            d.push(format!("needed {key}: {a:?} vs {b:?}"));
        }
    }
    d
}

fn compare(s: &Scenario, o: &EnvelopeOptions) -> Vec<String> {
    let grid = envelope_grid_scan(s, o).expect("a valid scenario");
    let traced = envelope_with(s, o).expect("a valid scenario");
    differences(&grid, &traced, o.tolerance)
}

#[test]
fn presets_traced_equal_the_grid_scan() {
    for p in presets::all() {
        let d = compare(&p.scenario(), &EnvelopeOptions::default());
        assert!(d.is_empty(), "{}: {d:#?}", p.id);
    }
}

#[test]
fn the_comparison_can_fail() {
    // A shifted edge, a missing interval and another extreme pitch are all reported.
    let s = presets::cohesive();
    let o = EnvelopeOptions::default();
    let grid = envelope_grid_scan(&s, &o).expect("valid");
    let mut t = grid.clone();
    let k = t.mobile.iter().position(|m| !m.is_empty()).expect("a mobile pitch");
    t.mobile[k][0][0] += 1.5 * o.tolerance;
    assert!(!differences(&grid, &t, o.tolerance).is_empty());
    let mut t = grid.clone();
    t.mobile[k].clear();
    assert!(!differences(&grid, &t, o.tolerance).is_empty());
    let mut t = grid.clone();
    t.max_pitch_deg = t.max_pitch_deg.map(|p| p + 0.1);
    assert!(!differences(&grid, &t, o.tolerance).is_empty());
    let mut t = grid.clone();
    t.horizontal_upper[k] = None;
    assert!(!differences(&grid, &t, o.tolerance).is_empty());
    assert!(differences(&grid, &grid, o.tolerance).is_empty());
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
    )
        .prop_map(
            |(granular, roll_deg, current_ms, current_dir_deg, sensitivity, residual_element, flat, tool, gs, ws)| {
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
