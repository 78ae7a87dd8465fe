# Shared helpers: install what the project needs, skipping what is already there.
# Sourced by scripts/test.sh and scripts/run.sh.

ensure_rust_components() {
    for c in rustfmt clippy; do
        if ! rustup component list --installed 2>/dev/null | grep -q "^$c"; then
            rustup component add "$c"
        fi
    done
}
