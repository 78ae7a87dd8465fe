#!/usr/bin/env bash
# The main job: build the browser app and serve it on 127.0.0.1 (installs the wasm target,
# trunk and wasm-bindgen-cli first if they are missing). PORT=8080 by default.
set -euo pipefail
cd "$(dirname "$0")/.."
source scripts/tools.sh

ensure_wasm_toolchain
build_app
port="${PORT:-8080}"
echo
echo "Trencher mobility is served at http://127.0.0.1:${port}/ (Ctrl-C stops it)."
echo "The command line: cargo run --release --bin mobility -- --help"
exec python3 -m http.server "$port" --bind 127.0.0.1 --directory dist
