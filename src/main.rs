//! The browser app's entry point. Built for wasm32 by trunk (`index.html`); natively it only
//! says where to look. The probability map's worker is its own wasm (`src/map_worker.rs`).

#[cfg(target_arch = "wasm32")]
fn main() {
    trencher_mobility::app::start();
}

#[cfg(not(target_arch = "wasm32"))]
fn main() -> std::process::ExitCode {
    eprintln!(
        "trencher-mobility is the browser app: `bash scripts/run.sh` builds and serves it. \
         The command line is `cargo run --release --bin mobility -- --help`."
    );
    std::process::ExitCode::from(2)
}
