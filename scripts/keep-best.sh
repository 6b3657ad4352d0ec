#!/usr/bin/env bash
# Keeps our verified solutions that are strictly below the best known in solutions/best/:
#   scripts/keep-best.sh RUN_DIR...   (folders/zips of solutions, e.g. from `bench --out`)
# Every run goes through `nonobtuse best` (our exact verifier, fewest points per uid) into a
# scratch folder; a winner below the best known (../shared/reference/best_known.csv) is
# checked by the official CG:SHOP verifier (../shared/tools/verify_official.py) and only then
# copied into solutions/best/ with its instance and its best_known.csv row. Needs the
# official verifier's venv (../shared/tools/setup_official_verifier.sh).
set -euo pipefail
cd "$(dirname "$0")/.."
BIN="${NONOBTUSE:-target/release/nonobtuse}"
INST="${INSTANCES:-../shared/instances/challenge}"
CSV="${BEST_CSV:-../shared/reference/best_known.csv}"
OUT=solutions/best
mkdir -p "$OUT/instances"
tmp="$(mktemp -d)"
trap 'rm -rf "$tmp"' EXIT
# Our current kept ones take part, first, so a worse run never replaces a better file and a
# tie keeps the file we have (nonobtuse best keeps the first of equal counts).
kept=()
compgen -G "$OUT/*.solution.json" > /dev/null && kept=("$OUT")
"$BIN" best "${kept[@]}" "$@" --instances "$INST" -o "$tmp/merged" > "$tmp/table" || true
[[ -f "$OUT/best_known.csv" ]] || head -1 "$CSV" > "$OUT/best_known.csv"
for f in "$tmp"/merged/*.solution.json; do
  uid="$(python3 -c 'import json,sys; print(json.load(open(sys.argv[1]))["instance_uid"])' "$f")"
  k="$(python3 -c 'import json,sys; print(len(json.load(open(sys.argv[1]))["steiner_points_x"]))' "$f")"
  row="$(grep -m1 "^$uid," "$CSV" || true)"
  [[ -n "$row" ]] || continue
  known="$(cut -d, -f5 <<<"$row")"
  (( k < known )) || continue
  off="$(python3 ../shared/tools/verify_official.py "$INST/$uid.instance.json" "$f")"
  if ! grep -q "^$uid OK steiner=$k\$" <<<"$off"; then
    echo "official verifier rejects $f: $off" >&2
    continue
  fi
  cp "$f" "$OUT/$uid.solution.json"
  cp "$INST/$uid.instance.json" "$OUT/instances/"
  grep -q "^$uid," "$OUT/best_known.csv" || echo "$row" >> "$OUT/best_known.csv"
  echo "$uid $k (best known $known) official OK"
done
