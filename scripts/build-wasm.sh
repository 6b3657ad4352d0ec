#!/usr/bin/env bash
# Builds crates/wasm (nonobtuse-wasm) for wasm32 and generates the JS glue into web/src/wasm/
# (git-ignored). Uses $CARGO_TARGET_DIR when set (helpers use target-web/), else the default target/.
#   WASM_PROFILE=release (default) | dev     WASM_OPT=1 runs npm binaryen's wasm-opt (optional, slow)
set -euo pipefail
cd "$(dirname "$0")/.."
export PATH="$HOME/.cargo/bin:$PATH"

profile="${WASM_PROFILE:-release}"
target_dir="${CARGO_TARGET_DIR:-target}"
out_dir="web/src/wasm"

if [ "$profile" = "release" ]; then
  cargo build --quiet --target wasm32-unknown-unknown --release -p nonobtuse-wasm
  wasm="$target_dir/wasm32-unknown-unknown/release/nonobtuse_wasm.wasm"
else
  cargo build --quiet --target wasm32-unknown-unknown -p nonobtuse-wasm
  wasm="$target_dir/wasm32-unknown-unknown/debug/nonobtuse_wasm.wasm"
fi

mkdir -p "$out_dir"
wasm-bindgen --target web --out-dir "$out_dir" "$wasm"

if [ "${WASM_OPT:-0}" = "1" ]; then
  # Only npm binaryen 132 is safe (Debian's 108 breaks the externref table at run time).
  npx --yes -p binaryen@132.0.0 wasm-opt -O3 \
    --enable-bulk-memory --enable-nontrapping-float-to-int --enable-sign-ext \
    --enable-reference-types --enable-multivalue --enable-mutable-globals \
    "$out_dir/nonobtuse_wasm_bg.wasm" -o "$out_dir/nonobtuse_wasm_bg.wasm"
fi
printf '[build-wasm] %s (%s bytes)\n' "$out_dir/nonobtuse_wasm_bg.wasm" \
  "$(wc -c <"$out_dir/nonobtuse_wasm_bg.wasm")" >&2
