//! Where criterion keeps its results, and a benchmark's median read back from them: for the
//! summaries the benches write after their run (`target/criterion/*-summary.txt`).

use std::path::{Path, PathBuf};

/// `target/criterion` (or under `CARGO_TARGET_DIR`).
pub fn criterion_dir() -> PathBuf {
    let target = std::env::var_os("CARGO_TARGET_DIR")
        .map(PathBuf::from)
        .unwrap_or_else(|| Path::new(env!("CARGO_MANIFEST_DIR")).join("target"));
    target.join("criterion")
}

/// The median [ns] criterion stored for one benchmark, if it ran.
pub fn median_ns(dir: &Path, group: &str, name: &str) -> Option<f64> {
    let file = dir
        .join(group.replace('/', "_"))
        .join(name)
        .join("new")
        .join("estimates.json");
    let text = std::fs::read_to_string(file).ok()?;
    let v: serde_json::Value = serde_json::from_str(&text).ok()?;
    v.get("median")?.get("point_estimate")?.as_f64()
}
