//! `mobility route` on 100,000 stations: the synthetic example route (20 km) resampled every
//! 0.2 m, on the granular preset (thesis §8.3; goal under 1 s natively). Also the parts: the
//! file read, the stations (interpolation and pitch), and the assessment.

use criterion::{criterion_group, criterion_main, Criterion};
use std::hint::black_box;
use trencher_mobility::presets;
use trencher_mobility::route::{self, RouteOptions};

fn bench(c: &mut Criterion) {
    let text = include_bytes!("../assets/example-route.csv");
    let scenario = presets::granular();
    let options = RouteOptions {
        step_m: Some(0.2),
        ..Default::default()
    };
    let r = route::read(text).expect("example route");
    let n = r
        .stations(scenario.tracks.track_length_m, &options)
        .expect("stations")
        .len();
    assert_eq!(n, 100_001, "stations");
    let mut g = c.benchmark_group("route_100k");
    g.sample_size(10);
    g.bench_function("read_and_assess", |b| {
        b.iter(|| {
            let r = route::read(black_box(text)).expect("route");
            route::assess(&scenario, &r, &options).expect("assess")
        })
    });
    g.bench_function("stations_only", |b| {
        b.iter(|| {
            r.stations(scenario.tracks.track_length_m, black_box(&options))
                .expect("stations")
        })
    });
    g.bench_function("read_only", |b| b.iter(|| route::read(black_box(text)).expect("route")));
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
