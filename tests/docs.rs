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
