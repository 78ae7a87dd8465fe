//! One full envelope per preset at the MODEL-NOTES §7 accuracy (boundaries within 0.1 kPa / 0.1 %).
//! Run with `cargo bench --bench envelope`; medians go into docs/performance.md.

use criterion::{criterion_group, criterion_main, Criterion};
use std::hint::black_box;
use trencher_mobility::presets;

fn envelopes(c: &mut Criterion) {
    for p in presets::all() {
        let s = p.scenario();
        c.bench_function(&format!("envelope/{}", p.id), |b| {
            b.iter(|| trencher_mobility::envelope(black_box(&s)))
        });
    }
}

criterion_group!(benches, envelopes);
criterion_main!(benches);
