#!/usr/bin/env bash
# How solving time and Steiner count grow with n: generates synthetic instances shaped like
# the challenge types (gen_instance, seeds 1..SEEDS) at each size, runs `nonobtuse bench` on
# them, and prints the bench table plus the time to the first non-obtuse state per type and n.
# Usage: bench/scaling.sh [SECONDS] [SIZES] [SEEDS] [KINDS]
#   defaults: 30 "250 500 1000" 1 "point-set ortho simple-polygon exterior exterior-20"
# Prints tables; asserts nothing. Runs two instances at a time (--jobs 2).
set -euo pipefail
cd "$(dirname "$0")/.."
T="${1:-30}"
SIZES="${2:-250 500 1000}"
SEEDS="${3:-1}"
KINDS="${4:-point-set ortho simple-polygon exterior exterior-20}"
# Two builds: with --example, cargo builds only the example, not the CLI binary.
cargo build --release -q -p nonobtuse-cli
cargo build --release -q -p nonobtuse-solver --example gen_instance
OUT="$(mktemp -d)"
for k in $KINDS; do
  for n in $SIZES; do
    for s in $(seq 1 "$SEEDS"); do
      target/release/examples/gen_instance "$k" "$n" "$s" > "$OUT/$k-$n-$s.instance.json"
    done
  done
done
target/release/nonobtuse bench "$OUT" --time "$T" --jobs 2 | tee "$OUT/bench.txt" || true
echo
echo "time to the first non-obtuse state (s), median over seeds; '-' = none within ${T} s"
awk -v sizes="$SIZES" -v kinds="$KINDS" '
  $2 ~ /^synthetic-/ && NF >= 9 {
    k = $1; n = $3; key = k SUBSEP n
    cnt[key]++; v[key, cnt[key]] = ($7 == "-" ? 1e18 : $7 + 0)
  }
  END {
    ns = split(sizes, sz, " "); nk = split(kinds, kk, " ")
    printf "%-28s", "type"; for (i = 1; i <= ns; i++) printf " %9s", "n=" sz[i]; print ""
    for (j = 1; j <= nk; j++) {
      k = "synthetic-" kk[j]
      printf "%-28s", k
      for (i = 1; i <= ns; i++) {
        key = k SUBSEP sz[i]; m = cnt[key]
        if (m == 0) { printf " %9s", "?"; continue }
        for (a = 1; a <= m; a++) w[a] = v[key, a]
        for (a = 1; a <= m; a++) for (b = a + 1; b <= m; b++) if (w[b] < w[a]) { t = w[a]; w[a] = w[b]; w[b] = t }
        med = w[int((m + 1) / 2)]
        if (med >= 1e18) printf " %9s", "-"; else printf " %9.2f", med
      }
      print ""
    }
  }' "$OUT/bench.txt"
echo "instances and table in $OUT"
