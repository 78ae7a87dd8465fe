//! Spreads on inputs (issue 18, thesis §8.2: "the more insightful ground parameters and
//! external factors are, the more reliable the risk analysis will be").
//!
//! Any numeric input of [`FIELDS`](super::FIELDS) can carry a spread beside its value, in the
//! field's own unit:
//!
//! * a normal distribution, `{"sd": SD}`: the mean is the field's value, truncated to the
//!   field's valid range (`--spread KEY=SD`);
//! * a uniform distribution, `{"low": LOW, "high": HIGH}`, within the field's valid range; the
//!   field's value is then not used by the samples (`--spread KEY=LOW..HIGH`).
//!
//! One more key, [`STRENGTH`], is the scatter of the soil strength on the chart's y axis, in
//! per cent of the strength: `{"sd": 10}` is a normal factor 1 ± 10 % (truncated to 0 … 2),
//! `{"low": -20, "high": 20}` a uniform factor 0.8 … 1.2. A station of a route reads its own
//! `strength_low`/`strength_high` instead (`route::probability`).
//!
//! A scenario without spreads behaves exactly as before: the map is empty, it is not written
//! to JSON, and no deterministic result reads it.

use super::{fields, FieldError, Scenario};
use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;

/// The key of the strength scatter [% of the strength].
pub const STRENGTH: &str = "strength";

/// The spreads of a scenario, by field key (the keys of `--set`, and [`STRENGTH`]).
pub type Spreads = BTreeMap<String, Spread>;

/// A normal distribution about the field's value: its standard deviation, in the field's unit.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Normal {
    pub sd: f64,
}

/// A uniform distribution between two values, in the field's unit.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Uniform {
    pub low: f64,
    pub high: f64,
}

/// The spread of one input: `{"sd": …}` or `{"low": …, "high": …}` in JSON.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(untagged)]
#[serde(try_from = "RawSpread")]
pub enum Spread {
    Normal(Normal),
    Uniform(Uniform),
}

/// What a spread reads from JSON before it is one or the other: the three possible fields
/// read once, and a clear message for any other combination (serde's untagged enums buffer
/// their input and say only "did not match any variant").
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawSpread {
    sd: Option<f64>,
    low: Option<f64>,
    high: Option<f64>,
}

impl TryFrom<RawSpread> for Spread {
    type Error = &'static str;

    fn try_from(r: RawSpread) -> Result<Spread, Self::Error> {
        match (r.sd, r.low, r.high) {
            (Some(sd), None, None) => Ok(Spread::normal(sd)),
            (None, Some(low), Some(high)) => Ok(Spread::uniform(low, high)),
            _ => Err("a spread is {\"sd\": SD} (a normal) or {\"low\": LOW, \"high\": HIGH} (a uniform)"),
        }
    }
}

impl Spread {
    /// A normal spread of standard deviation `sd`.
    pub fn normal(sd: f64) -> Spread {
        Spread::Normal(Normal { sd })
    }

    /// A uniform spread between `low` and `high`.
    pub fn uniform(low: f64, high: f64) -> Spread {
        Spread::Uniform(Uniform { low, high })
    }

    /// Read `SD` or `LOW..HIGH` (the text of `--spread KEY=…` and of the app's "±" box).
    pub fn parse(text: &str) -> Result<Spread, String> {
        let t = text.trim();
        let num = |s: &str| -> Result<f64, String> {
            s.trim()
                .parse::<f64>()
                .ok()
                .filter(|v| v.is_finite())
                .ok_or_else(|| format!("`{}` is not a number", s.trim()))
        };
        match t.split_once("..") {
            Some((a, b)) => Ok(Spread::uniform(num(a)?, num(b)?)),
            None => Ok(Spread::normal(num(t)?)),
        }
    }

    /// As [`Spread::parse`] reads it: `SD` or `LOW..HIGH`.
    pub fn text(&self) -> String {
        match self {
            Spread::Normal(n) => fields::fmt_num(n.sd),
            Spread::Uniform(u) => format!("{}..{}", fields::fmt_num(u.low), fields::fmt_num(u.high)),
        }
    }

    /// Zero width: the sample is always the value (a normal of SD 0, or low = high).
    pub fn is_zero(&self) -> bool {
        match self {
            Spread::Normal(n) => n.sd == 0.0,
            Spread::Uniform(u) => u.low == u.high,
        }
    }
}

/// What a spread's key names: a field of the table, or the strength scatter.
#[derive(Clone, Copy)]
pub enum Target {
    Field(&'static fields::FieldSpec),
    Strength,
}

impl Target {
    /// The target of `key`, if there is one.
    pub fn of(key: &str) -> Option<Target> {
        if key == STRENGTH {
            Some(Target::Strength)
        } else {
            fields::find(key).map(Target::Field)
        }
    }

    /// The unit of the spread's numbers.
    pub fn unit(&self) -> &'static str {
        match self {
            Target::Field(f) => f.unit,
            Target::Strength => "%",
        }
    }

    /// The range the samples stay in (the field's valid range; the strength factor's
    /// −100 … 100 %).
    pub fn range(&self) -> (f64, f64) {
        match self {
            Target::Field(f) => (f.min, f.max),
            Target::Strength => (-100.0, 100.0),
        }
    }
}

fn range_text(lo: f64, hi: f64, unit: &str) -> String {
    let unit = if unit == "-" { String::new() } else { format!(" {unit}") };
    format!("{} … {}{}", fields::fmt_num(lo), fields::fmt_num(hi), unit)
}

/// The usual spreads (issue 18 item 1), about the scenario's values: submerged weight ± 2 %,
/// tool force ± 10 %, current 0 … 0.5 m/s from −30 … 30°, roll ± 2°, unit weight ± 5 %, the
/// strength ± 10 %; in clay the sensitivity ± 0.5 and kc ± 10 %, in sand E′ ± 10 %. The
/// benchmark's and the app's "usual spreads" button's set.
pub fn usual(s: &Scenario) -> Spreads {
    let mut out = Spreads::new();
    let mut put = |k: &str, sp: Spread| {
        out.insert(k.into(), sp);
    };
    put(
        "submerged_weight_t",
        Spread::normal(0.02 * s.trencher.submerged_weight_t),
    );
    put("cutting_force_kn", Spread::normal(0.1 * s.tool.cutting_force_kn));
    put("current_speed_ms", Spread::uniform(0.0, 0.5));
    put("current_angle_deg", Spread::uniform(-30.0, 30.0));
    put("roll_deg", Spread::normal(2.0));
    put("unit_weight_knm3", Spread::normal(0.05 * s.soil.unit_weight_knm3));
    put(STRENGTH, Spread::normal(10.0));
    match s.soil.kind {
        super::SoilKind::Cohesive => {
            put("sensitivity", Spread::normal(0.5));
            put("kc", Spread::normal(0.1 * s.soil.kc));
        }
        super::SoilKind::Granular => put("e_modulus_kpa", Spread::normal(0.1 * s.soil.e_modulus_kpa)),
    }
    out
}

/// Every problem of the scenario's spreads, each naming the key, its unit and the allowed range.
pub fn check(s: &Scenario) -> Vec<FieldError> {
    let mut errors = Vec::new();
    for (key, spread) in &s.spreads {
        let field = format!("spread.{key}");
        let Some(target) = Target::of(key) else {
            errors.push(FieldError {
                field,
                message: format!(
                    "no input `{key}` to spread; a spread goes on a numeric input (the keys of --set) or on `{STRENGTH}` (the strength scatter, %)"
                ),
            });
            continue;
        };
        let (lo, hi) = target.range();
        let unit = target.unit();
        let shown = |v: f64| {
            if unit == "-" {
                fields::fmt_num(v)
            } else {
                format!("{} {unit}", fields::fmt_num(v))
            }
        };
        match spread {
            Spread::Normal(n) => {
                let max_sd = match target {
                    Target::Field(_) => hi - lo,
                    Target::Strength => 100.0,
                };
                if !(n.sd.is_finite() && (0.0..=max_sd).contains(&n.sd)) {
                    errors.push(FieldError {
                        field,
                        message: format!(
                            "the standard deviation {} is out of range; allowed {}",
                            shown(n.sd),
                            range_text(0.0, max_sd, unit)
                        ),
                    });
                }
            }
            Spread::Uniform(u) => {
                let inside = |v: f64| v.is_finite() && (lo..=hi).contains(&v);
                if !(inside(u.low) && inside(u.high)) {
                    errors.push(FieldError {
                        field,
                        message: format!(
                            "the uniform {} … {} leaves the allowed range {}",
                            shown(u.low),
                            shown(u.high),
                            range_text(lo, hi, unit)
                        ),
                    });
                } else if u.low > u.high {
                    errors.push(FieldError {
                        field,
                        message: format!(
                            "the uniform's low {} is above its high {}; allowed {} with low ≤ high",
                            shown(u.low),
                            shown(u.high),
                            range_text(lo, hi, unit)
                        ),
                    });
                }
            }
        }
    }
    errors
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::presets;

    #[test]
    fn parse_and_text_round_trip() {
        assert_eq!(Spread::parse("0.5"), Ok(Spread::normal(0.5)));
        assert_eq!(Spread::parse(" 2 .. 6 "), Ok(Spread::uniform(2.0, 6.0)));
        assert_eq!(Spread::parse("-20..20"), Ok(Spread::uniform(-20.0, 20.0)));
        assert!(Spread::parse("x").is_err());
        assert!(Spread::parse("1..").is_err());
        for s in [Spread::normal(0.25), Spread::uniform(-1.5, 3.0)] {
            assert_eq!(Spread::parse(&s.text()), Ok(s));
        }
    }

    #[test]
    fn json_is_sd_or_low_high() {
        let n: Spread = serde_json::from_str(r#"{"sd": 1.5}"#).expect("a normal");
        assert_eq!(n, Spread::normal(1.5));
        let u: Spread = serde_json::from_str(r#"{"low": 1, "high": 2}"#).expect("a uniform");
        assert_eq!(u, Spread::uniform(1.0, 2.0));
        assert!(serde_json::from_str::<Spread>(r#"{"sd": 1, "low": 2}"#).is_err());
        assert!(serde_json::from_str::<Spread>(r#"{"mean": 1}"#).is_err());
    }

    #[test]
    fn bad_spreads_name_key_unit_and_range() {
        let mut s = presets::cohesive();
        s.spreads.insert("sensitivity".into(), Spread::normal(-1.0));
        s.spreads.insert("current_speed_ms".into(), Spread::uniform(0.5, 9.0));
        s.spreads.insert("roll_deg".into(), Spread::uniform(3.0, 1.0));
        s.spreads.insert("nonsense".into(), Spread::normal(1.0));
        s.spreads.insert(STRENGTH.into(), Spread::normal(150.0));
        let e = check(&s);
        let find = |k: &str| {
            e.iter()
                .find(|e| e.field == format!("spread.{k}"))
                .map(|e| e.message.clone())
                .unwrap_or_default()
        };
        assert!(find("sensitivity").contains("standard deviation -1"), "{e:?}");
        assert!(find("current_speed_ms").contains("m/s"), "{e:?}");
        assert!(find("roll_deg").contains("low ≤ high"), "{e:?}");
        assert!(find("nonsense").contains("no input"), "{e:?}");
        assert!(find(STRENGTH).contains("0 … 100 %"), "{e:?}");
        assert_eq!(e.len(), 5);
        assert!(s.validate().is_err());
    }

    #[test]
    fn the_usual_spreads_are_valid_on_both_presets() {
        for mut s in [presets::cohesive(), presets::granular()] {
            s.spreads = usual(&s);
            assert!(check(&s).is_empty(), "{:?}", check(&s));
        }
    }
}
