#!/usr/bin/env bash
# How solving time, Steiner count and memory grow with n, on instances from the official
# CG:SHOP 2025 generators (bench/scaling_gen.py, fixed seeds 1..SEEDS). Each instance is
# solved alone (`nonobtuse solve --time SECONDS --clock cpu --seed 1`, one thread: the budget
# is CPU seconds, so a loaded machine does not shorten it) under /usr/bin/time.
# Prints per type and n: time to the first non-obtuse state (wall, and the solver's CPU time),
# the steps it took and CPU milliseconds per step (both mean something on a loaded machine),
# Steiner points per input point at the end of the budget, peak resident memory; then per type
# the exponents e of t ~ n^e fitted by least squares on log t against log n for the CPU time
# and for the steps (over the runs that reached a non-obtuse state).
# Usage: bench/scaling-official.sh [SECONDS] [SIZES] [SEEDS] [KINDS]
#   defaults: 20 "250 500 1000 2000" 1 "point-set simple-polygon exterior exterior-20 ortho"
#   e.g. bench/scaling-official.sh 60 "250 1000 2000 5000 10000" 1 ortho
#   SECONDS may be a budget per input point, written with a trailing n: 0.04n gives each
#   instance 0.04 * n CPU seconds (10 s at 250 points, 400 s at 10,000), so that Steiner
#   points per input point compare at the same budget per point (the quality target).
# Env: VERIFY_VENV   the official verifier's venv (default ~/.cache/cgshop2025-verify-venv, made
#                    by ../shared/tools/setup_official_verifier.sh). Without it the instances
#                    come from the project's gen_instance instead, and the table says so.
#      SCALING_CACHE generated instances are kept here between runs (default
#                    ~/.cache/nonobtuse-scaling; the orthogonal generator is quadratic: minutes at
#                    10,000 vertices). Nothing is written into the repository.
#      NONOBTUSE     the binary (default: target/release/nonobtuse, built first).
#      GEN_TIMEOUT   seconds one instance may take to generate (default 600); a type and size
#                    that takes longer is left out of the table (the orthogonal generator is
#                    quadratic: 10,000 vertices take longer).
# Wall times need an otherwise idle machine; CPU times and steps do not. Prints tables;
# asserts nothing.
set -euo pipefail
cd "$(dirname "$0")/.."
T="${1:-20}"
SIZES="${2:-250 500 1000 2000}"
SEEDS="${3:-1}"
KINDS="${4:-point-set simple-polygon exterior exterior-20 ortho}"
VENV="${VERIFY_VENV:-$HOME/.cache/cgshop2025-verify-venv}"
CACHE="${SCALING_CACHE:-$HOME/.cache/nonobtuse-scaling}"
GEN_TIMEOUT="${GEN_TIMEOUT:-600}"
# Seconds of CPU for an instance of $1 points: SECONDS, or SECONDS without its n times $1.
budget_for() {
  case "$T" in
    *n) awk -v per="${T%n}" -v n="$1" 'BEGIN { printf "%g", per * n }' ;;
    *) echo "$T" ;;
  esac
}
if [ -z "${NONOBTUSE:-}" ]; then
  cargo build --release -q -p nonobtuse-cli
  NONOBTUSE=target/release/nonobtuse
fi
if "$VENV/bin/python" -c 'import cgshop2025_pyutils.generators' 2>/dev/null; then
  SOURCE=official
else
  SOURCE=gen_instance
  echo "note: no official generators in $VENV (run ../shared/tools/setup_official_verifier.sh);" >&2
  echo "      using the project's gen_instance instead (its own polygons, not the official ones)" >&2
  cargo build --release -q -p nonobtuse-solver --example gen_instance
fi
TIME_BIN=/usr/bin/time
[ -x "$TIME_BIN" ] || { TIME_BIN=""; echo "note: no /usr/bin/time: peak memory not measured" >&2; }
mkdir -p "$CACHE/$SOURCE"
OUT="$(mktemp -d)"
ROWS="$OUT/rows.txt"
: > "$ROWS"
for k in $KINDS; do
  for n in $SIZES; do
    for s in $(seq 1 "$SEEDS"); do
      inst="$CACHE/$SOURCE/$k-$n-$s.instance.json"
      if [ ! -s "$inst" ]; then
        echo "generating $k n=$n seed=$s ($SOURCE)" >&2
        ok=1
        if [ "$SOURCE" = official ]; then
          timeout "$GEN_TIMEOUT" "$VENV/bin/python" bench/scaling_gen.py "$k" "$n" "$s" "$inst.tmp" || ok=0
        else
          timeout "$GEN_TIMEOUT" target/release/examples/gen_instance "$k" "$n" "$s" > "$inst.tmp" || ok=0
        fi
        if [ "$ok" = 0 ]; then
          echo "  $k n=$n seed=$s: not generated within ${GEN_TIMEOUT}s; left out" >&2
          rm -f "$inst.tmp"
          continue
        fi
        mv "$inst.tmp" "$inst"
      fi
      log="$OUT/$k-$n-$s.log"
      budget=$(budget_for "$n")
      if [ -n "$TIME_BIN" ]; then
        "$TIME_BIN" -f '%M' -o "$OUT/rss" "$NONOBTUSE" solve "$inst" -o "$OUT/$k-$n-$s.solution.json" \
          --time "$budget" --clock cpu --seed 1 > "$log" 2>&1 || true
        rss=$(tail -n 1 "$OUT/rss")
      else
        "$NONOBTUSE" solve "$inst" -o "$OUT/$k-$n-$s.solution.json" --time "$budget" --clock cpu --seed 1 > "$log" 2>&1 || true
        rss=-
      fi
      # The result line: `<uid> OK|OBTUSE ... steiner=K first_non_obtuse=Xs|- time=...`
      line=$(grep -E ' (OK|OBTUSE|FAIL) ' "$log" | tail -n 1 || true)
      steiner=$(sed -n 's/.* steiner=\([0-9]*\).*/\1/p' <<< "$line")
      first=$(sed -n 's/.* first_non_obtuse=\([0-9.]*\)s.*/\1/p' <<< "$line")
      fsteps=$(sed -n 's/.* first_steps=\([0-9]*\) .*/\1/p' <<< "$line")
      fcpu=$(sed -n 's/.* first_cpu=\([0-9.]*\)s.*/\1/p' <<< "$line")
      obtuse=$(sed -n 's/.* obtuse=\([0-9]*\).*/\1/p' <<< "$line")
      echo "$k $n $s ${first:--} ${steiner:--} ${obtuse:-0} $rss ${fsteps:--} ${fcpu:--}" >> "$ROWS"
      printf '%-16s n=%-6s seed=%s first=%ss steps=%s cpu=%ss steiner=%s obtuse_left=%s rss=%skB\n' \
        "$k" "$n" "$s" "${first:--}" "${fsteps:--}" "${fcpu:--}" "${steiner:--}" "${obtuse:-0}" "$rss" >&2
    done
  done
done
echo
case "$T" in
  *n) SHOWN="${T%n} s per input point" ;;
  *) SHOWN="$T" ;;
esac
echo "instances: $SOURCE generators, seeds 1..$SEEDS; solve --time $SHOWN --clock cpu --seed 1, one thread each"
echo "first = wall time to the first non-obtuse state (s; '-' = none within the budget, then"
echo "obtuse = triangles left); cpu = the solver thread's CPU time to it (s); steps = steps to"
echo "it; ms/step = cpu / steps; steiner/n at the end of the budget; rss = peak resident MB."
echo "Medians over seeds. Exponents: least squares of log cpu (and log steps) on log n."
awk -v kinds="$KINDS" -v sizes="$SIZES" '
  function median(arr, m,   a, b, t) {
    for (a = 1; a <= m; a++) for (b = a + 1; b <= m; b++) if (arr[b] < arr[a]) { t = arr[a]; arr[a] = arr[b]; arr[b] = t }
    return arr[int((m + 1) / 2)]
  }
  {
    key = $1 SUBSEP $2; c = ++cnt[key]
    f[key, c] = ($4 == "-" ? 1e18 : $4 + 0)
    q[key, c] = ($5 == "-" ? 1e18 : $5 / $2)
    o[key, c] = $6 + 0
    r[key, c] = ($7 == "-" ? -1 : $7 / 1024)
    st[key, c] = ($8 == "-" ? 1e18 : $8 + 0)
    cp[key, c] = ($9 == "-" ? 1e18 : $9 + 0)
  }
  function fit(sx, sy, sxx, sxy, pts) {
    if (pts >= 2 && pts * sxx - sx * sx > 0) return sprintf("n^%.2f", (pts * sxy - sx * sy) / (pts * sxx - sx * sx))
    return "-"
  }
  END {
    printf "%-16s %7s %9s %8s %8s %8s %9s %7s %8s\n", "type", "n", "first(s)", "cpu(s)", "steps", \
      "ms/step", "steiner/n", "obtuse", "rss(MB)"
    nk = split(kinds, kk, " "); ns = split(sizes, sz, " ")
    for (j = 1; j <= nk; j++) {
      sx = sy = sxx = sxy = 0; pts = 0; tx = ty = txx = txy = 0; tpts = 0
      for (i = 1; i <= ns; i++) {
        key = kk[j] SUBSEP sz[i]; m = cnt[key]
        if (m == 0) continue
        for (a = 1; a <= m; a++) {
          w1[a] = f[key, a]; w2[a] = q[key, a]; w3[a] = o[key, a]; w4[a] = r[key, a]
          w5[a] = st[key, a]; w6[a] = cp[key, a]
        }
        t = median(w1, m); sq = median(w2, m); ob = median(w3, m); mb = median(w4, m)
        k5 = median(w5, m); c6 = median(w6, m)
        printf "%-16s %7d %9s %8s %8s %8s %9s %7d %8s\n", kk[j], sz[i], \
          (t >= 1e18 ? "-" : sprintf("%.2f", t)), (c6 >= 1e18 ? "-" : sprintf("%.2f", c6)), \
          (k5 >= 1e18 ? "-" : sprintf("%d", k5)), \
          (k5 >= 1e18 || c6 >= 1e18 || k5 == 0 ? "-" : sprintf("%.3f", 1000 * c6 / k5)), \
          (sq >= 1e18 ? "-" : sprintf("%.3f", sq)), ob, (mb < 0 ? "-" : sprintf("%.0f", mb))
        if (c6 < 1e18 && c6 > 0) { x = log(sz[i]); y = log(c6); sx += x; sy += y; sxx += x * x; sxy += x * y; pts++ }
        if (k5 < 1e18 && k5 > 0) { x = log(sz[i]); y = log(k5); tx += x; ty += y; txx += x * x; txy += x * y; tpts++ }
      }
      printf "%-16s fitted exponent: cpu ~ %s (over %d sizes), steps ~ %s\n", kk[j], \
        fit(sx, sy, sxx, sxy, pts), pts, fit(tx, ty, txx, txy, tpts)
    }
  }' "$ROWS"
echo "logs and solutions in $OUT"
