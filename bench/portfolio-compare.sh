#!/usr/bin/env bash
# Quick set, same wall time per instance and the same number of threads (2):
# one seed per instance (two instances at a time) vs a 2-seed portfolio (one at a time),
# with and without crossover. Prints each run's totals. Usage: bench/portfolio-compare.sh [SECONDS]
# Uses target/release/nonobtuse (override with NONOBTUSE=path). Prints tables; asserts nothing.
set -euo pipefail
cd "$(dirname "$0")/.."
T="${1:-10}"
BIN="${NONOBTUSE:-target/release/nonobtuse}"
OUT="$(mktemp -d)"
run() {
  local name="$1"; shift
  "$BIN" bench --set bench/quick-set.txt --time "$T" --curve "$OUT/$name.csv" "$@" > "$OUT/$name.txt" 2>/dev/null || true
  echo "== $name ($*)"
  grep -E '^all |^  t=' "$OUT/$name.txt"
}
run one-seed --jobs 2
run portfolio --seeds 2
run portfolio-no-crossover --seeds 2 --no-crossover
echo "tables and curves in $OUT"
