#!/usr/bin/env bash
# The main job: the mobility envelope of the default preset (CBT2400, cohesive base case).
set -euo pipefail
cd "$(dirname "$0")/.."
cargo run --locked --release --quiet --bin mobility -- envelope --preset cbt2400-cohesive --format table "$@"
