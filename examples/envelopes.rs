//! Computes N envelopes of one case, for a profiler or an instruction count: `valgrind
//! --tool=callgrind` counts the same instructions on every run of the same binary, whatever
//! else the machine does, so two builds compare exactly where their timings scatter.
//!
//! `cargo build --release --example envelopes`, then
//! `valgrind --tool=callgrind target/release/examples/envelopes 20 asym` (or `perf record`).
//!
//! Cases: `base` (the cohesive preset), `asym` (the e2e's asymmetric case: roll 10°, current
//! 1 m/s from the side, 90°), `granular` (the granular preset), or a scenario JSON file. Prints the mean wall time per
//! envelope, which is only a rough figure (benches/envelope.rs times it properly).

use std::time::Instant;
use trencher_mobility::{envelope, presets, Scenario};

fn case(name: &str) -> Option<Scenario> {
    match name {
        "base" => Some(presets::cohesive()),
        "granular" => Some(presets::granular()),
        "asym" => {
            let mut s = presets::cohesive();
            s.environment.roll_deg = 10.0;
            s.environment.current_speed_ms = 1.0;
            s.environment.current_angle_deg = 90.0;
            Some(s)
        }
        _ => None,
    }
}

fn main() {
    let mut args = std::env::args().skip(1);
    let n: usize = args.next().and_then(|a| a.parse().ok()).unwrap_or(200);
    let name = args.next().unwrap_or_else(|| "base".into());
    // A scenario JSON file stands in for a case: two builds then time the same inputs (their
    // presets may differ).
    let from_file = || {
        let text = std::fs::read_to_string(&name).ok()?;
        serde_json::from_str::<trencher_mobility::Scenario>(&text).ok()
    };
    let Some(s) = case(&name).or_else(from_file) else {
        eprintln!("usage: envelopes [N] [base|asym|granular|SCENARIO.json]");
        std::process::exit(2);
    };
    let t = Instant::now();
    for _ in 0..n {
        if let Err(e) = envelope(std::hint::black_box(&s)) {
            eprintln!("{e}");
            std::process::exit(2);
        }
    }
    let ms = t.elapsed().as_secs_f64() * 1000.0 / n.max(1) as f64;
    println!("{name}: {n} envelopes, {ms:.3} ms each");
}
