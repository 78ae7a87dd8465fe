//! How the CBT2400 presets' estimated inputs were calibrated (MODEL-NOTES §8): a seeded random
//! search, then a coordinate refinement, over the inputs the thesis does not print — one
//! machine (weight, centre of gravity, grouser height, tool position) for both soils, tool
//! forces per soil — minimising the summed |model − thesis|/aim over the 20 figures of
//! Tables 7.2 and 7.14. Run: `cargo run --release --example calibrate [iterations] [seed] [both|cohesive|granular]`.
//! It prints the best set; the presets carry it, rounded, with their reasons.

use trencher_mobility::{presets, validation, Scenario};

const NAMES: [&str; 8] = [
    "weight_t",
    "cog_x_m",
    "cog_z_m",
    "grouser_h_m",
    "tool_x_m",
    "clay_F_kn",
    "clay_fvert",
    "sand_F_share",
];
// Bounds are the plausible ones, not the widest valid: a centre of gravity 1.5–3.5 m up on a
// machine about 4.5 m tall, the sword 3–6 m behind the contact centre, grousers 3–20 cm, and
// a jetting force in sand no larger than in clay (§3.2: "limited in sand"), given as a share.
const LO: [f64; 8] = [20.0, -2.5, 1.5, 0.03, -6.0, 0.0, -0.5, 0.0];
const HI: [f64; 8] = [250.0, 1.5, 3.5, 0.20, -3.0, 500.0, 0.5, 1.0];
const SAND_FVERT: f64 = 0.0;

fn apply(x: &[f64; 8]) -> (Scenario, Scenario) {
    let mut c = presets::cohesive();
    let mut g = presets::granular();
    for s in [&mut c, &mut g] {
        s.trencher.submerged_weight_t = x[0];
        s.trencher.cog_x_m = x[1];
        s.trencher.cog_z_m = x[2];
        s.tracks.grouser_height_m = x[3];
        s.tool.tool_x_m = x[4];
    }
    c.tool.cutting_force_kn = x[5];
    c.tool.cutting_vertical_factor = x[6];
    g.tool.cutting_force_kn = x[7] * x[5];
    g.tool.cutting_vertical_factor = SAND_FVERT;
    (c, g)
}

/// Which base cases count: "both" (the presets), or "cohesive"/"granular" alone, to show what
/// one soil would take if the other did not constrain the machine.
fn only() -> String {
    std::env::args().nth(3).unwrap_or_else(|| "both".into())
}

fn cost(x: &[f64; 8]) -> f64 {
    let (c, g) = apply(x);
    let mut total = 0.0;
    let which = only();
    for (t, s) in validation::THESIS.iter().zip([c, g]) {
        if which != "both" && !t.preset.ends_with(which.as_str()) {
            continue;
        }
        let Ok(env) = trencher_mobility::envelope(&s) else {
            return f64::INFINITY;
        };
        for r in validation::compare(t, &env) {
            total += match r.difference() {
                Some(d) => d.abs() / r.aim,
                None => 20.0,
            };
        }
    }
    total
}

/// xorshift64*, seeded: the search is repeatable.
struct Rng(u64);
impl Rng {
    fn next(&mut self) -> f64 {
        self.0 ^= self.0 >> 12;
        self.0 ^= self.0 << 25;
        self.0 ^= self.0 >> 27;
        (self.0.wrapping_mul(0x2545F4914F6CDD1D) >> 11) as f64 / (1u64 << 53) as f64
    }
}

fn main() {
    let iterations: usize = std::env::args().nth(1).and_then(|a| a.parse().ok()).unwrap_or(3000);
    let seed = std::env::args()
        .nth(2)
        .and_then(|a| a.parse().ok())
        .unwrap_or(0x9E37_79B9_7F4A_7C15u64);
    let mut rng = Rng(seed | 1);
    let s0 = (presets::cohesive(), presets::granular());
    let mut best = [
        s0.0.trencher.submerged_weight_t,
        s0.0.trencher.cog_x_m,
        s0.0.trencher.cog_z_m,
        s0.0.tracks.grouser_height_m,
        s0.0.tool.tool_x_m,
        s0.0.tool.cutting_force_kn,
        s0.0.tool.cutting_vertical_factor,
        (s0.1.tool.cutting_force_kn / s0.0.tool.cutting_force_kn.max(1.0)).min(1.0),
    ];
    let mut best_cost = cost(&best);
    println!("start: cost {best_cost:.2}");
    for it in 0..iterations {
        // Half global samples, half local perturbations of the best.
        let mut x = best;
        let global = it % 2 == 0 && it < iterations / 2;
        for k in 0..8 {
            let span = HI[k] - LO[k];
            x[k] = if global {
                LO[k] + rng.next() * span
            } else {
                (x[k] + (rng.next() - 0.5) * span * 0.1).clamp(LO[k], HI[k])
            };
        }
        let c = cost(&x);
        if c < best_cost {
            best_cost = c;
            best = x;
            println!("{it:>6}: cost {c:.2}  {}", fmt(&best));
        }
    }
    // Coordinate refinement.
    let mut step: Vec<f64> = (0..8).map(|k| (HI[k] - LO[k]) * 0.02).collect();
    for _round in 0..6 {
        for k in 0..8 {
            for dir in [-1.0, 1.0] {
                let mut x = best;
                x[k] = (x[k] + dir * step[k]).clamp(LO[k], HI[k]);
                let c = cost(&x);
                if c < best_cost {
                    best_cost = c;
                    best = x;
                }
            }
            step[k] *= 0.6;
        }
    }
    println!("best: cost {best_cost:.2}\n{}", fmt(&best));
}

fn fmt(x: &[f64; 8]) -> String {
    NAMES
        .iter()
        .zip(x)
        .map(|(n, v)| format!("{n}={v:.3}"))
        .collect::<Vec<_>>()
        .join(" ")
}
