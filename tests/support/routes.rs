//! Generated routes shared by the route tests and the route bench.

/// The e2e's 10,000-station route (`tenThousandRoute` in `tests/e2e/harness.mjs`): a seabed of
/// two sines, clay and sand in blocks of 2,500 stations, strengths with a ±20 % range.
pub fn sines_csv() -> String {
    sines_csv_of(10_000)
}

/// The first `n` stations of [`sines_csv`].
pub fn sines_csv_of(n: u32) -> String {
    let mut csv = String::from("kp_km,depth_m,soil,strength,strength_low,strength_high\n");
    for i in 0..n {
        let f = f64::from(i);
        let depth = 40.0 + 3.0 * (f / 40.0).sin() + 0.5 * (f / 7.0).sin();
        let granular = (i / 2500) % 2 == 1;
        let x = if granular {
            30.0 + 25.0 * (f / 300.0).sin()
        } else {
            35.0 + 20.0 * (f / 200.0).sin()
        };
        let soil = if granular { "granular" } else { "cohesive" };
        csv += &format!(
            "{:.4},{depth:.3},{soil},{x:.1},{:.1},{:.1}\n",
            f * 0.002,
            x * 0.8,
            x * 1.2
        );
    }
    csv
}
