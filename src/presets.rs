//! The CBT2400-like base cases of the thesis's case study (§7.1, Tables 7.1 and 7.13).
//!
//! What the thesis fixes (MODEL-NOTES §8): tracks 6.0 m × 1.5 m, grouser length 0.13 m,
//! element 0.2 m, trench depth 3.3 m, progress speed 0.27 m/s, Cd = 2, and the inputs of
//! Tables 7.1 and 7.13. The rest is not published and is estimated here, then calibrated once
//! against Tables 7.2 and 7.14 (see `docs/validation.md` for the residuals, figure by figure).
//! The machine is the same in both presets; only the tool loads differ, as a jet sword loads
//! clay and sand very differently (§3.2).

use crate::scenario::fields::{FieldSpec, FIELDS};
use crate::scenario::{AdhesionModel, Environment, Scenario, Soil, SoilKind, Tool, Tracks, Trencher};

/// A named scenario.
#[derive(Clone, Copy, Debug)]
pub struct Preset {
    pub id: &'static str,
    pub title: &'static str,
    pub description: &'static str,
    make: fn() -> Scenario,
}

impl Preset {
    pub fn scenario(&self) -> Scenario {
        (self.make)()
    }
}

/// Every preset, the default first.
pub fn all() -> &'static [Preset] {
    &PRESETS
}

static PRESETS: [Preset; 2] = [
    Preset {
        id: "cbt2400-cohesive",
        title: "CBT2400, cohesive base case",
        description: "Thesis Table 7.1: clay, γ' 6.5 kN/m³, kc 500, S_t 1, jetting at 3.3 m, no roll, no current.",
        make: cohesive,
    },
    Preset {
        id: "cbt2400-granular",
        title: "CBT2400, granular base case",
        description: "Thesis Table 7.13: sand, γ' 8 kN/m³, d50 0.25 mm, d50/d10 1.5, E' 25 MPa, 0.27 m/s.",
        make: granular,
    },
];

/// Look a preset up by id.
pub fn find(id: &str) -> Option<&'static Preset> {
    PRESETS.iter().find(|p| p.id == id)
}

/// The trencher itself: one machine for both soils.
fn cbt2400() -> (Trencher, Tracks) {
    (
        Trencher {
            // Estimate, calibrated (examples/calibrate.rs). The clay "on ice" limits of Table 7.2
            // (Su 70 at +5°, 95 at −5°) fix it: with CS4 traction α·Su·L_g·B on every element,
            // 2·W·sin 5° equals the traction difference between Su 70 and 95, W ≈ 85 t.
            submerged_weight_t: 88.2,
            // Estimate, calibrated: the load sits well behind the middle on level ground, so that
            // the sand needs RD ≈ 23 % at 0° and 20 % at −5° (Table 7.14) on a reduced L'.
            cog_x_m: -1.90,
            cog_y_m: 0.0,
            // Estimate, calibrated within 1.5–3.5 m (a body about 4.5 m tall on its tracks).
            cog_z_m: 2.15,
            // Estimates of the body seen by the current (not used in the base cases).
            body_length_m: 8.0,
            body_width_m: 5.0,
            body_height_m: 4.5,
            drag_coefficient: 2.0, // Table 7.1
        },
        Tracks {
            track_length_m: 6.0, // §7.2.1
            track_width_m: 1.5,  // §7.2.1
            // Estimate: tracks close under a 5 m wide body.
            track_spacing_m: 3.5,
            flat_track: false,
            grouser_length_m: 0.13, // §7.2.2
            // Estimate, calibrated within 3–20 cm: where clay grousers stop penetrating.
            grouser_height_m: 0.117,
            element_length_m: 0.2, // MODEL-NOTES §4 (from eq. 2.10 and the case study)
        },
    )
}

fn environment() -> Environment {
    Environment {
        roll_deg: 0.0,
        current_speed_ms: 0.0,
        current_angle_deg: 0.0,
        slip_ratio: 0.2,                 // Tables 7.1 and 7.13
        progress_speed_ms: 0.27,         // Table 7.13, the maximum progress speed (§7.1.2)
        water_density_tm3: 1.025,        // sea water
        kinematic_viscosity_m2s: 1.3e-6, // sea water at about 10 °C
    }
}

fn soil(kind: SoilKind) -> Soil {
    Soil {
        kind,
        unit_weight_knm3: match kind {
            SoilKind::Cohesive => 6.5, // Table 7.1
            SoilKind::Granular => 8.0, // Table 7.13
        },
        poisson: 0.3,                  // Tables 7.1 and 7.13
        kc: 500.0,                     // Table 7.1
        e_modulus_kpa: 25_000.0,       // Table 7.13
        sensitivity: 1.0,              // Table 7.1
        residual_displacement_m: 0.02, // Table 7.1
        residual_element: 0,           // eq. 2.10 → 1, as Table 7.1
        adhesion: AdhesionModel::ChenLinear,
        d50_m: 0.00025,          // Table 7.13
        d10_m: 0.00025 / 1.5,    // Table 7.13: d50/d10 = 1.5
        e_min: 0.35,             // §2.2.2
        e_max: 0.9,              // §2.2.2
        critical_porosity: 0.39, // §2.2.2
    }
}

/// Table 7.1, the cohesive base case.
pub fn cohesive() -> Scenario {
    let (trencher, tracks) = cbt2400();
    Scenario {
        name: "CBT2400 cohesive base case".into(),
        soil: soil(SoilKind::Cohesive),
        trencher,
        tracks,
        environment: environment(),
        tool: Tool {
            active: true,
            trench_depth_m: 3.3, // Table 7.1
            // Estimate, calibrated: in clay the sword acts like a knife (§3.2); with the weight
            // this puts the "on ice" limit at 0° near Table 7.2's 85 kPa.
            cutting_force_kn: 121.8,
            cutting_vertical_factor: 0.0,
            extra_force_kn: 0.0,
            // Estimate, calibrated within 3–6 m behind the contact centre (matters only with f_vert ≠ 0).
            tool_x_m: -5.53,
        },
    }
}

/// Table 7.13, the granular base case.
pub fn granular() -> Scenario {
    let (trencher, tracks) = cbt2400();
    Scenario {
        name: "CBT2400 granular base case".into(),
        soil: soil(SoilKind::Granular),
        trencher,
        tracks,
        environment: environment(),
        tool: Tool {
            active: true,
            trench_depth_m: 3.3, // Table 7.13
            // Estimate, calibrated, and bounded by the clay force: jetting forces are limited in
            // sand (§3.2). It sets the maximum pitch of 25° (Table 7.14).
            cutting_force_kn: 7.4,
            cutting_vertical_factor: 0.0,
            extra_force_kn: 0.0,
            tool_x_m: -5.53,
        },
    }
}

/// One input whose value differs between the presets.
#[derive(Clone)]
pub struct Difference {
    pub field: &'static FieldSpec,
    /// The value in each preset, in the order of [`all`].
    pub values: Vec<f64>,
}

/// The inputs (machine estimates and soil) whose values differ between the presets: what a
/// user should know before comparing the two soils on one machine (MODEL-NOTES §8).
pub fn differences() -> Vec<Difference> {
    let scenarios: Vec<Scenario> = PRESETS.iter().map(Preset::scenario).collect();
    FIELDS
        .iter()
        .filter_map(|f| {
            let values: Vec<f64> = scenarios.iter().map(|s| (f.get)(s)).collect();
            let first = *values.first()?;
            values.iter().any(|v| *v != first).then_some(Difference { field: f, values })
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn presets_are_found_and_share_the_machine() {
        assert_eq!(
            find("cbt2400-cohesive").unwrap().scenario().soil.kind,
            SoilKind::Cohesive
        );
        assert_eq!(
            find("cbt2400-granular").unwrap().scenario().soil.kind,
            SoilKind::Granular
        );
        assert!(find("nope").is_none());
        assert_eq!(cohesive().trencher, granular().trencher);
        assert_eq!(cohesive().tracks, granular().tracks);
    }
}
