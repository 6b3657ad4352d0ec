#!/usr/bin/env bash
# Builds crates/wasm (nonobtuse-wasm) for wasm32 and generates the JS glue into web/src/wasm/
# (git-ignored). Uses $CARGO_TARGET_DIR when set (helpers use target-web/), else the default target/.
#   WASM_PROFILE=release (default) | dev
#   WASM_OPT=auto (default: release builds run binaryen's wasm-opt -O3 when the npm devDependency
#            is installed, else say so and go on) | 1 (required: fail without it) | 0 (skip)
# The release build turns on wasm SIMD (simd128; Chrome 91+, Firefox 89+, Safari 16.4+): with
# wasm-opt it runs the same steps in about 7% less CPU (docs/performance.md).
set -euo pipefail
cd "$(dirname "$0")/.."
export PATH="$HOME/.cargo/bin:$PATH"

profile="${WASM_PROFILE:-release}"
target_dir="${CARGO_TARGET_DIR:-target}"
out_dir="web/src/wasm"
opt="${WASM_OPT:-auto}"

if [ "$profile" = "release" ]; then
  # Only for this target, so host builds and their caches are untouched.
  CARGO_TARGET_WASM32_UNKNOWN_UNKNOWN_RUSTFLAGS="${CARGO_TARGET_WASM32_UNKNOWN_UNKNOWN_RUSTFLAGS:--C target-feature=+simd128}" \
    cargo build --quiet --target wasm32-unknown-unknown --release -p nonobtuse-wasm
  wasm="$target_dir/wasm32-unknown-unknown/release/nonobtuse_wasm.wasm"
else
  cargo build --quiet --target wasm32-unknown-unknown -p nonobtuse-wasm
  wasm="$target_dir/wasm32-unknown-unknown/debug/nonobtuse_wasm.wasm"
  if [ "$opt" = "auto" ]; then opt=0; fi
fi

mkdir -p "$out_dir"
wasm-bindgen --target web --out-dir "$out_dir" "$wasm"

if [ "$opt" != "0" ]; then
  # npm binaryen 132 (package.json devDependency); Debian's 108 breaks the externref table at run time.
  wasm_opt="node_modules/.bin/wasm-opt"
  if [ -x "$wasm_opt" ]; then
    # -g keeps the function names (readable stack traces in crash reports, profiles).
    "$wasm_opt" -O3 -g \
      --enable-simd --enable-bulk-memory --enable-nontrapping-float-to-int --enable-sign-ext \
      --enable-reference-types --enable-multivalue --enable-mutable-globals \
      "$out_dir/nonobtuse_wasm_bg.wasm" -o "$out_dir/nonobtuse_wasm_bg.wasm"
  elif [ "$opt" = "1" ]; then
    echo "[build-wasm] WASM_OPT=1 but $wasm_opt is missing: run npm ci" >&2
    exit 1
  else
    echo "[build-wasm] $wasm_opt not installed (npm ci): module left unoptimised, ~3% slower" >&2
  fi
fi
printf '[build-wasm] %s (%s bytes)\n' "$out_dir/nonobtuse_wasm_bg.wasm" \
  "$(wc -c <"$out_dir/nonobtuse_wasm_bg.wasm")" >&2
