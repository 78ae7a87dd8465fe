#!/usr/bin/env bash
# Every test of the project, on a fresh machine: installs what it needs first, then
# formatting, lints (warnings are errors) and the test suites.
set -euo pipefail
cd "$(dirname "$0")/.."
source scripts/tools.sh

ensure_rust_components
echo "== cargo fmt --check"
cargo fmt --all -- --check
echo "== cargo clippy (warnings are errors)"
cargo clippy --locked --release --all-targets -- -D warnings
echo "== cargo test"
cargo test --locked --release
