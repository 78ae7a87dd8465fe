//! The browser app's entry point. Built for wasm32 by trunk (`index.html`); natively it only
//! says where to look.

#[cfg(target_arch = "wasm32")]
fn main() {
    // The same wasm runs the probability map's worker (src/app/worker.rs).
    if trencher_mobility::app::worker::in_worker() {
        trencher_mobility::app::worker::serve();
    } else {
        trencher_mobility::app::start();
    }
}

#[cfg(not(target_arch = "wasm32"))]
fn main() -> std::process::ExitCode {
    eprintln!(
        "trencher-mobility is the browser app: `bash scripts/run.sh` builds and serves it. \
         The command line is `cargo run --release --bin mobility -- --help`."
    );
    std::process::ExitCode::from(2)
}
