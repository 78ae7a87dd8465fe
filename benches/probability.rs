//! The probability map's timings (criterion, issue 18). Run with
//! `cargo bench --bench probability`.
//!
//! Per preset, side by side in one run:
//! * `envelope`: one deterministic envelope (`trencher_mobility::envelope`), as the app
//!   computes it on every slider step;
//! * `map_1000`: the probability map of 1,000 samples of the usual spreads
//!   (`scenario::spread::usual`), Latin hypercube.
//!
//! * `envelopes_of_the_1000_samples`: the deterministic envelopes of the same 1,000 sampled
//!   scenarios, one after the other: the map less its sampling.
//!
//! * `route/<stations>_stations_x_<samples>_samples`: the route's P(fail) on the first
//!   stations of the 10,000-station test route, with the usual spreads.
//!
//! After the run the per-sample cost (`map_1000` / 1,000) against one envelope, and the map
//! against the envelopes of its own samples (the sampling overhead the issue bounds at 20 %),
//! are written to `target/criterion/probability-summary.txt`.

use criterion::{criterion_group, Criterion};

#[path = "support/criterion_files.rs"]
mod criterion_files;
use criterion_files::{criterion_dir, median_ns};
use std::hint::black_box;
use std::time::Duration;
use trencher_mobility::model::probability::sampling::BATCH;
use trencher_mobility::model::probability::{batch_samples, probability_map, ProbabilityOptions};
use trencher_mobility::presets;
use trencher_mobility::scenario::spread::usual;
use trencher_mobility::Scenario;

fn maps(c: &mut Criterion) {
    for p in presets::all() {
        let base = p.scenario();
        let mut spread = base.clone();
        spread.spreads = usual(&base);
        let mut g = c.benchmark_group(format!("probability/{}", p.id));
        g.sample_size(10).measurement_time(Duration::from_secs(10));
        g.bench_function("envelope", |b| b.iter(|| trencher_mobility::envelope(black_box(&base))));
        let o = ProbabilityOptions {
            samples: 1000,
            ..ProbabilityOptions::default()
        };
        g.bench_function("map_1000", |b| b.iter(|| probability_map(black_box(&spread), &o)));
        // The same 1,000 sampled scenarios, each as a deterministic envelope: what the map costs
        // beyond the envelopes it is made of.
        let samples: Vec<Scenario> = (0..1000usize.div_ceil(BATCH))
            .flat_map(|b| batch_samples(&spread, o.design, o.seed, b))
            .take(1000)
            .map(|s| s.scenario)
            .collect();
        g.bench_function("envelopes_of_the_1000_samples", |b| {
            b.iter(|| {
                samples
                    .iter()
                    .filter_map(|s| trencher_mobility::envelope(black_box(s)).ok())
                    .count()
            })
        });
        g.finish();
    }
}

fn write_summary() {
    let dir = criterion_dir();
    let mut out = String::from(
        "Probability map, medians of one criterion run (cargo bench --bench probability)\n\n\
         preset             envelope   1000 samples   per sample   per sample / envelope   envelopes of the samples   map / those\n",
    );
    for p in presets::all() {
        let group = format!("probability/{}", p.id);
        let m = |n| median_ns(&dir, &group, n);
        if let (Some(e), Some(m), Some(es)) = (m("envelope"), m("map_1000"), m("envelopes_of_the_1000_samples")) {
            out.push_str(&format!(
                "{:<18} {:>6.3} ms {:>11.1} ms {:>9.3} ms {:>22.2}× {:>23.1} ms {:>12.2}×\n",
                p.id,
                e / 1e6,
                m / 1e6,
                m / 1e9,
                m / 1000.0 / e,
                es / 1e6,
                m / es
            ));
        }
    }
    let path = dir.join("probability-summary.txt");
    if std::fs::write(&path, &out).is_ok() {
        println!("\n{out}\n(written to {})", path.display());
    }
}

#[path = "../tests/support/routes.rs"]
#[allow(dead_code)]
mod routes;

/// The route's P(fail): stations × samples, side by side in one run, to show how it scales.
fn route_risk(c: &mut Criterion) {
    use trencher_mobility::route::{self, probability::route_risk, RouteOptions};
    let mut base = presets::cohesive();
    base.spreads = usual(&base);
    let mut g = c.benchmark_group("probability/route");
    g.sample_size(10).measurement_time(Duration::from_secs(8));
    for (stations, samples) in [(500u32, 200usize), (1000, 100), (1000, 200), (2000, 200)] {
        let r = route::read(routes::sines_csv_of(stations).as_bytes()).expect("a route");
        let o = ProbabilityOptions {
            samples,
            ..ProbabilityOptions::default()
        };
        g.bench_function(format!("{stations}_stations_x_{samples}_samples"), |b| {
            b.iter(|| route_risk(black_box(&base), &r, &RouteOptions::default(), &o))
        });
    }
    g.finish();
}

criterion_group!(benches, maps, route_risk);

fn main() {
    benches();
    Criterion::default().configure_from_args().final_summary();
    write_summary();
}
