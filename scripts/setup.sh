#!/usr/bin/env bash
# Idempotent installer for everything `npm start` / `npm test` need on a fresh Debian machine:
# rustfmt + clippy, the wasm32 target, wasm-bindgen-cli (same version as Cargo.lock), node_modules,
# and Debian's chromium (for the e2e tests). Each step is skipped when already satisfied.
# Safe to run without stdin (CI). Set NONOBTUSE_SKIP_CHROMIUM=1 to skip the browser install,
# NONOBTUSE_SKIP_PARALLEL=1 to skip GNU parallel (used by the cluster-recipe test).
set -euo pipefail
cd "$(dirname "$0")/.."

log() { printf '[setup] %s\n' "$*" >&2; }

if [ -f "$HOME/.cargo/env" ]; then
  # shellcheck disable=SC1091
  . "$HOME/.cargo/env"
fi
export PATH="$HOME/.cargo/bin:$PATH"

# --- Rust components and target -------------------------------------------------------------
if command -v rustup >/dev/null 2>&1; then
  installed_components="$(rustup component list --installed 2>/dev/null || true)"
  for comp in rustfmt clippy; do
    if ! grep -q "^${comp}" <<<"$installed_components"; then
      log "rustup component add $comp"
      rustup component add "$comp" >&2
    fi
  done
  if ! rustup target list --installed 2>/dev/null | grep -qx wasm32-unknown-unknown; then
    log "rustup target add wasm32-unknown-unknown"
    rustup target add wasm32-unknown-unknown >&2
  fi
else
  log "warning: rustup not found; assuming the wasm32-unknown-unknown target is available"
fi

# --- wasm-bindgen CLI, pinned to the crate version in Cargo.lock ---------------------------------
want="$(awk '/^name = "wasm-bindgen"$/ { getline; gsub(/version = |"/, ""); print; exit }' Cargo.lock)"
if [ -z "$want" ]; then
  log "error: wasm-bindgen not found in Cargo.lock"
  exit 1
fi
have="$(wasm-bindgen --version 2>/dev/null | awk '{print $2}' || true)"
if [ "$have" != "$want" ]; then
  log "cargo install wasm-bindgen-cli --version =$want (have: ${have:-none}; takes ~2 min)"
  # Not --locked: the CLI's own lock pins a crate version the registry does not serve.
  # --no-default-features drops rustls/aws-lc-sys (only used by the test runner's downloads).
  cargo install wasm-bindgen-cli --version "=$want" --no-default-features --quiet
fi

# --- node_modules --------------------------------------------------------------------------
if [ ! -d node_modules ] || [ package-lock.json -nt node_modules/.package-lock.json ] \
   || [ ! -f node_modules/.package-lock.json ]; then
  if [ -f package-lock.json ]; then
    log "npm ci"
    npm ci --no-audit --no-fund --loglevel=error >&2
  else
    log "npm install"
    npm install --no-audit --no-fund --loglevel=error >&2
  fi
fi

# --- Debian packages: Chromium for the e2e tests, GNU parallel for the cluster recipe test --------
# apt_install PACKAGE WHAT: installs PACKAGE with apt-get (sudo -n when not root), or warns.
apt_install() {
  if command -v apt-get >/dev/null 2>&1; then
    local sudo=""
    if [ "$(id -u)" != "0" ]; then sudo="sudo -n"; fi
    log "apt-get install $1 ($2)"
    export DEBIAN_FRONTEND=noninteractive
    $sudo apt-get update -qq </dev/null >/dev/null
    $sudo apt-get install -y -qq "$1" </dev/null >/dev/null
  else
    log "warning: $1 missing and no apt-get; $2 will fail"
  fi
}
chromium_path="${CHROMIUM_PATH:-/usr/bin/chromium}"
if [ "${NONOBTUSE_SKIP_CHROMIUM:-0}" != "1" ] && [ ! -x "$chromium_path" ]; then
  apt_install chromium "the e2e tests"
fi
if [ "${NONOBTUSE_SKIP_PARALLEL:-0}" != "1" ] && ! command -v parallel >/dev/null 2>&1; then
  apt_install parallel "the GNU parallel recipe test"
fi
log "ok"
