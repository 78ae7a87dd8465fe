#![cfg(not(target_arch = "wasm32"))]
//! The committed documents hold what the code computes now.

#[test]
fn docs_validation_md_is_the_output_of_mobility_validate() {
    let now = trencher_mobility::validation::report().expect("report");
    let committed = std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/docs/validation.md"))
        .expect("docs/validation.md");
    assert!(
        now == committed,
        "docs/validation.md is stale: run `cargo run --release --bin mobility -- validate > docs/validation.md`"
    );
}

/// The README's "Before you rely on it" states each preset's weight and tool force and the
/// validation totals: they must be the presets' and `mobility validate`'s own.
#[test]
fn readme_states_the_presets_and_the_tallies_as_they_are() {
    use trencher_mobility::{presets, validation};
    let readme = std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/README.md")).expect("README.md");
    for s in [presets::cohesive(), presets::granular()] {
        let w = format!("{:.1} t", s.trencher.submerged_weight_t);
        let f = format!("{:.0} kN", s.tool.cutting_force_kn);
        assert!(readme.contains(&w), "README.md does not state the weight {w}");
        assert!(readme.contains(&f), "README.md does not state the tool force {f}");
    }
    let results = validation::evaluate_all().expect("validation");
    let t = validation::Tally::of(&results);
    let figures = format!("{} of {} figures", t.figures_within, t.figures);
    let responses = format!("{}\nof {} responses", t.responses_right, t.responses);
    let flat = readme.replace('\n', " ");
    assert!(flat.contains(&figures), "README.md does not state {figures}");
    assert!(
        flat.contains(&responses.replace('\n', " ")),
        "README.md does not state {responses}"
    );
}
