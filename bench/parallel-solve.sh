#!/usr/bin/env bash
# Solve a folder (or zip) of instances as SHARDS separate `solve --shard K/N` processes run by
# GNU parallel, JOBS at a time, each into RUNS/shard-K, then merge with `best` into OUT.
# Usage: bench/parallel-solve.sh INSTANCES OUT [SHARDS] [JOBS] [-- SOLVE-ARGS...]
#   e.g. bench/parallel-solve.sh ../shared/instances/challenge best/ 8 2 -- --time 60
# Defaults: SHARDS 4, JOBS = number of cores, solve args `--time 10`. Uses target/release/nonobtuse
# (override with NONOBTUSE=path). Extra machines: set PARALLEL_SSHLOGIN, e.g. "2/node1,2/node2"
# (a folder shared by all machines, the same path everywhere, nonobtuse on each PATH or at NONOBTUSE).
# Exit status: that of `best` (0 if every instance got a verified non-obtuse solution).
set -euo pipefail
if [ $# -lt 2 ]; then
  sed -n '2,10p' "$0" >&2
  exit 2
fi
INSTANCES="$1"; OUT="$2"; shift 2
SHARDS=4; JOBS="$(nproc)"
if [ $# -gt 0 ] && [ "$1" != "--" ]; then SHARDS="$1"; shift; fi
if [ $# -gt 0 ] && [ "$1" != "--" ]; then JOBS="$1"; shift; fi
if [ $# -gt 0 ] && [ "$1" = "--" ]; then shift; fi
SOLVE_ARGS=("$@")
if [ ${#SOLVE_ARGS[@]} -eq 0 ]; then SOLVE_ARGS=(--time 10); fi
BIN="${NONOBTUSE:-target/release/nonobtuse}"
RUNS="${RUNS:-$OUT.runs}"
mkdir -p "$RUNS"
ssh_args=()
if [ -n "${PARALLEL_SSHLOGIN:-}" ]; then
  ssh_args=(--sshlogin "$PARALLEL_SSHLOGIN" --workdir "$PWD")
fi
# One shard per job; a shard that fails (exit 1, 3, or 130/143 when interrupted) still leaves
# its verified solutions behind, so the merge runs whatever the shards' status.
parallel --will-cite -j "$JOBS" "${ssh_args[@]}" --tag --line-buffer \
  "$BIN" solve "$INSTANCES" --shard {}/"$SHARDS" -o "$RUNS"/shard-{} "${SOLVE_ARGS[@]}" \
  ::: $(seq 1 "$SHARDS") || echo "some shards reported failures (see above); merging what was written" >&2
"$BIN" best "$RUNS" --instances "$INSTANCES" -o "$OUT"
