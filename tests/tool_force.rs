#![cfg(not(target_arch = "wasm32"))]
//! The tool-force models (issue 17 item 1; thesis eq. 4.1, 4.2, §8.1, §8.3).
//!
//! The first test is the fence the issue asks for: with the `constant` model (the default,
//! every thesis case's) the envelopes are bit for bit those of the build before the models
//! existed. `tests/golden/envelopes.txt` holds the SHA-256 of each envelope's JSON (serde's
//! shortest round-trip numbers, so equal text is equal `f64`s), written by the build before the
//! change; `UPDATE_GOLDEN=1 cargo test --test tool_force` rewrites it after a deliberate
//! change of the model (say which in the commit).

use sha2::{Digest, Sha256};
use trencher_mobility::model::envelope::envelope;
use trencher_mobility::{presets, thesis};

const GOLDEN: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/tests/golden/envelopes.txt");

/// Every preset and thesis case with the SHA-256 of its envelope's JSON, one line each.
fn digests() -> String {
    let mut named: Vec<(String, trencher_mobility::scenario::Scenario)> =
        presets::all().iter().map(|p| (p.id.to_string(), p.scenario())).collect();
    named.extend(thesis::case_scenarios().iter().map(|(c, s)| (c.id(), s.clone())));
    let mut out = String::new();
    for (id, s) in named {
        let e = envelope(&s).expect("a valid case");
        let json = serde_json::to_string(&e).expect("serialises");
        let hash = Sha256::digest(json.as_bytes());
        let hex: String = hash.iter().map(|b| format!("{b:02x}")).collect();
        out.push_str(&format!("{id} {hex}\n"));
    }
    out
}

#[test]
fn the_constant_model_keeps_every_envelope_bit_for_bit() {
    let now = digests();
    if std::env::var_os("UPDATE_GOLDEN").is_some() {
        std::fs::write(GOLDEN, &now).expect("write the golden file");
        return;
    }
    let before = std::fs::read_to_string(GOLDEN).expect("tests/golden/envelopes.txt");
    let changed: Vec<&str> = now
        .lines()
        .zip(before.lines())
        .filter(|(a, b)| a != b)
        .map(|(a, _)| a)
        .collect();
    assert_eq!(now.lines().count(), before.lines().count(), "the cases changed");
    assert!(changed.is_empty(), "envelopes changed: {changed:?}");
}
