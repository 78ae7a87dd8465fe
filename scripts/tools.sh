# Shared helpers: install what the project needs, skipping what is already there.
# Sourced by scripts/test.sh and scripts/run.sh. Versions are pinned: trunk 0.21.14 (0.22 needs
# a newer rustc) and wasm-bindgen-cli 0.2.130, the same version as the wasm-bindgen crate
# pinned in Cargo.toml.

TRUNK_VERSION=0.21.14
WASM_BINDGEN_VERSION=0.2.130

export PATH="$HOME/.cargo/bin:$PATH"

log() { printf '== %s\n' "$*"; }

as_root() {
    if [ "$(id -u)" = 0 ]; then "$@"; else sudo "$@"; fi
}

ensure_rust_components() {
    for c in rustfmt clippy; do
        if ! rustup component list --installed 2>/dev/null | grep -q "^$c"; then
            log "installing rustup component $c"
            rustup component add "$c"
        fi
    done
}

ensure_wasm_toolchain() {
    if ! rustup target list --installed 2>/dev/null | grep -q '^wasm32-unknown-unknown$'; then
        log "installing the wasm32-unknown-unknown target"
        rustup target add wasm32-unknown-unknown
    fi
    if ! trunk --version 2>/dev/null | grep -q "$TRUNK_VERSION"; then
        log "installing trunk $TRUNK_VERSION (several minutes)"
        cargo install trunk --version "$TRUNK_VERSION" --locked
    fi
    if ! wasm-bindgen --version 2>/dev/null | grep -q "$WASM_BINDGEN_VERSION"; then
        log "installing wasm-bindgen-cli $WASM_BINDGEN_VERSION (several minutes)"
        # Without --locked: with it the install fails on this toolchain.
        cargo install wasm-bindgen-cli --version "$WASM_BINDGEN_VERSION"
    fi
}

apt_updated=""
apt_install() {
    if [ -z "$apt_updated" ]; then
        as_root apt-get update -qq
        apt_updated=1
    fi
    as_root env DEBIAN_FRONTEND=noninteractive apt-get install -y -qq "$@"
}

ensure_browser() {
    if [ ! -x /usr/bin/chromium ] || [ ! -x /usr/bin/chromedriver ]; then
        log "installing Debian's chromium and chromium-driver"
        apt_install chromium chromium-driver
    fi
    if ! command -v pdftotext >/dev/null 2>&1; then
        log "installing Debian's poppler-utils (pdftotext, for the printed report's check)"
        apt_install poppler-utils
    fi
    if ! command -v node >/dev/null 2>&1 || ! command -v npm >/dev/null 2>&1; then
        log "installing Node.js and npm"
        apt_install nodejs npm
    fi
}

ensure_wasm_opt() {
    if ! command -v node >/dev/null 2>&1 || ! command -v npm >/dev/null 2>&1; then
        log "installing Node.js and npm"
        apt_install nodejs npm
    fi
    if [ ! -x scripts/binaryen/node_modules/.bin/wasm-opt ]; then
        log "installing binaryen's wasm-opt 132 from the npm registry (scripts/binaryen)"
        (cd scripts/binaryen && npm ci --no-audit --no-fund --silent)
    fi
}

build_app() {
    log "building the browser app (trunk build --release --offline, then wasm-opt -Oz)"
    cargo fetch --locked
    trunk build --release --offline
    ensure_wasm_opt
    node scripts/wasm-opt.mjs dist
    # The service worker for offline use: sw.js with the build's file list and version.
    node scripts/sw-manifest.mjs dist
}
