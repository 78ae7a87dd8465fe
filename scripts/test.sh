#!/usr/bin/env bash
# Every test of the project, on a fresh machine: installs what it needs first (Rust components,
# the wasm target, trunk, wasm-bindgen-cli, Chromium and its driver, the e2e test's npm
# package), then formatting, lints (warnings are errors), the native tests, the component tests
# in headless Chromium, the release build, and the end-to-end test against it. It leaves the
# tree clean: measurements go to target/; `bash scripts/performance.sh` refreshes the docs.
set -euo pipefail
cd "$(dirname "$0")/.."
source scripts/tools.sh

ensure_rust_components
ensure_wasm_toolchain
ensure_browser

log "cargo fmt --check"
cargo fmt --all -- --check
log "cargo clippy, native and wasm32 (warnings are errors)"
cargo clippy --locked --release --all-targets -- -D warnings
cargo clippy --locked --release --target wasm32-unknown-unknown --lib --bins --tests -- -D warnings

log "native tests"
cargo test --locked --release

log "component tests in headless Chromium (wasm-bindgen-test)"
CHROMEDRIVER=/usr/bin/chromedriver \
CARGO_TARGET_WASM32_UNKNOWN_UNKNOWN_RUNNER=wasm-bindgen-test-runner \
    cargo test --locked --release --target wasm32-unknown-unknown --test web --test web_route --test probability

build_app

log "end-to-end test in headless Chromium against the release build on 127.0.0.1 (writes target/e2e/)"
(cd tests/e2e && npm ci --no-audit --no-fund --silent)
node tests/e2e/e2e.mjs dist
node tests/e2e/route.mjs dist
node tests/e2e/offline.mjs dist
node tests/e2e/tool-force.mjs dist
node tests/e2e/setups.mjs dist
node tests/e2e/stop.mjs dist
node tests/e2e/probability.mjs dist
