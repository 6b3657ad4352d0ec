#!/usr/bin/env bash
# Does the solver lose quality as instances grow, or do larger instances differ? On orthogonal
# polygons of the official generator, Steiner points per vertex at equal budget per point are
# higher at 1,000-10,000 vertices than at 250 (README, "Scaling on the official generators").
# This separates the two causes: it solves PARTS official 250-vertex polygons (seeds 1..PARTS)
# one by one, joins the same polygons side by side into one polygon (bench/compose_ortho.py:
# corridors of four vertices between neighbours, the parts' geometry unchanged) and solves that
# at the same budget per input point. If the composite needs about the sum of its parts, the
# solver holds its quality at that size and the per-vertex gap comes from the instances.
# Usage: bench/scaling-composite.sh [PARTS...] [PER_POINT]
#   defaults: "4 40" 0.02 (CPU seconds per input point: 5 s per part, 20 s and 203 s for the
#   composites of 4 and 40). Each solve: `nonobtuse solve --time T --clock cpu --seed 1`.
# Env: VERIFY_VENV, SCALING_CACHE, NONOBTUSE as in bench/scaling-official.sh (the parts are the
#      same cached files, ortho-250-SEED). Needs the official generators' venv. Prints a table;
#      asserts nothing.
set -euo pipefail
cd "$(dirname "$0")/.."
PARTS="${1:-4 40}"
PER="${2:-0.02}"
VENV="${VERIFY_VENV:-$HOME/.cache/cgshop2025-verify-venv}"
CACHE="${SCALING_CACHE:-$HOME/.cache/nonobtuse-scaling}/official"
if ! "$VENV/bin/python" -c 'import cgshop2025_pyutils.generators' 2>/dev/null; then
  echo "needs the official generators: run ../shared/tools/setup_official_verifier.sh" >&2
  exit 2
fi
if [ -z "${NONOBTUSE:-}" ]; then
  cargo build --release -q -p nonobtuse-cli
  NONOBTUSE=target/release/nonobtuse
fi
OUT="$(mktemp -d)"
trap 'rm -rf "$OUT"' EXIT
mkdir -p "$CACHE"
# Steiner count of `solve FILE` at PER * n CPU seconds (the result line's steiner=K). A run
# that ends with obtuse triangles left (status OBTUSE) has no solution: it stops the benchmark
# rather than enter a sum.
steiner_of() {
  local n t line
  n=$(python3 -c 'import json,sys; print(json.load(open(sys.argv[1]))["num_points"])' "$1")
  t=$(awk -v p="$PER" -v n="$n" 'BEGIN { printf "%g", p * n }')
  line=$("$NONOBTUSE" solve "$1" --time "$t" --clock cpu --seed 1 -o "$OUT/sol" 2>/dev/null | tail -1)
  if [[ "$line" != *" OK "* ]]; then
    echo "$1: no non-obtuse state within ${t} s: $line" >&2
    exit 1
  fi
  grep -o 'steiner=[0-9]*' <<<"$line" | cut -d= -f2
}
max=0
for k in $PARTS; do [ "$k" -gt "$max" ] && max=$k; done
declare -a part
for s in $(seq 1 "$max"); do
  f="$CACHE/ortho-250-$s.instance.json"
  [ -s "$f" ] || "$VENV/bin/python" bench/scaling_gen.py ortho 250 "$s" "$f"
  part[$s]=$(steiner_of "$f")
  echo "part $s: ${part[$s]} Steiner points" >&2
done
printf '| parts | vertices | Σ parts (250 each) | composite | composite / Σ | per vertex: parts, composite |\n'
printf '|---|---|---|---|---|---|\n'
for k in $PARTS; do
  files=()
  sum=0
  for s in $(seq 1 "$k"); do
    files+=("$CACHE/ortho-250-$s.instance.json")
    sum=$((sum + part[s]))
  done
  comp="$OUT/composite-$k.instance.json"
  python3 bench/compose_ortho.py "composite-ortho-${k}x250" "${files[@]}" > "$comp"
  n=$(python3 -c 'import json,sys; print(json.load(open(sys.argv[1]))["num_points"])' "$comp")
  c=$(steiner_of "$comp")
  awk -v k="$k" -v n="$n" -v s="$sum" -v c="$c" 'BEGIN {
    printf "| %d | %d | %d | %d | %.3f | %.3f, %.3f |\n", k, n, s, c, c / s, s / (250 * k), c / n }'
done
