#!/usr/bin/env bash
# All tests of the project: Rust (fmt, clippy, tests), wasm build, TypeScript typecheck, bundle,
# TS unit tests (vitest) and the browser end-to-end tests (node:test + playwright-core + chromium).
# Runs every stage even after a failure, prints a summary, exits non-zero if any stage failed.
set -uo pipefail
cd "$(dirname "$0")/.."
export PATH="$HOME/.cargo/bin:$PATH"

bash scripts/setup.sh || { echo "setup failed" >&2; exit 1; }

failed=()
passed=()
log="$(mktemp)"
trap 'rm -f "$log"' EXIT
run() {
  local name="$1"; shift
  printf '\n=== %s: %s\n' "$name" "$*"
  local t0=$SECONDS
  if "$@" 2>&1 | tee -a "$log"; then
    passed+=("$name")
    printf '=== %s ok (%ss)\n' "$name" "$((SECONDS - t0))"
  else
    failed+=("$name")
    printf '=== %s FAILED (%ss)\n' "$name" "$((SECONDS - t0))"
  fi
}

run fmt cargo fmt --all --check
run clippy cargo clippy --quiet --workspace --all-targets -- -D warnings
run cargo-test cargo test --workspace
# The e2e tests check downloaded files with the native verifier CLI (same profile as the tests).
run cli-build cargo build --quiet --profile test -p nonobtuse-cli
run wasm bash scripts/build-wasm.sh
run tsc npx tsc --noEmit
run vite-build npx vite build --logLevel warn
run unit npx vitest run
if [[ " ${failed[*]} " == *" wasm "* || " ${failed[*]} " == *" vite-build "* ]]; then
  failed+=("e2e (skipped: build failed)")
else
  target_dir="${CARGO_TARGET_DIR:-target}"
  export NONOBTUSE_CLI="${NONOBTUSE_CLI:-$target_dir/debug/nonobtuse}"
  run e2e node --test --test-concurrency=1 tests/e2e/
fi

# One closing line over all runners: cargo test, vitest and node:test.
clean="$(sed 's/\x1b\[[0-9;]*m//g' "$log")"
# count LINE_REGEX WORD: adds up "<n> WORD" on the lines matching LINE_REGEX.
count() { grep -E "$1" <<<"$clean" | grep -oE "[0-9]+ $2" | awk '{s+=$1} END {print s+0}'; }
node_count() { grep -oE "^# $1 [0-9]+" <<<"$clean" | awk '{s+=$3} END {print s+0}'; }
n_pass=$(( $(count '^test result:' passed) + $(count '^ *Tests +[0-9]' passed) + $(node_count pass) ))
n_fail=$(( $(count '^test result:' failed) + $(count '^ *Tests +[0-9]' failed) + $(node_count fail) ))

printf '\n=== stages passed: %s\n' "${passed[*]}"
if [ ${#failed[@]} -gt 0 ]; then
  printf '=== stages FAILED: %s\n' "${failed[*]}"
  echo "tests: ${n_pass} passed, $(( n_fail > 0 ? n_fail : 1 )) failed"
  exit 1
fi
echo "=== all stages passed"
echo "tests: ${n_pass} passed, ${n_fail} failed"
