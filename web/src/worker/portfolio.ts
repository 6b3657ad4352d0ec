// Browser portfolio glue: spare pool workers join a job's search with other seeds and exchange
// best solutions, as `solve --jobs N` does. The policy is not here: each round's plan comes from
// Rust (`portfolio::plan`, through the wasm `planExchange` in a worker), and so do restart seeds,
// crossovers and the run meta. What stays here is which of the members' verified bests the
// page shows (unit-tested in tests/unit/portfolio.test.ts); the pool (pool.ts) runs the rounds.

import type { MemberSummary, Report } from './protocol';

/** How often the pool runs an exchange round (ms of wall time). */
export const EXCHANGE_INTERVAL_MS = 2_000;

/** Share of a round a member may spend on a crossover before it restarts (the native
 * portfolio's CROSSOVER_SHARE). */
export const CROSSOVER_SHARE = 0.25;

/** The counts of a verified best that decide which one the page shows. */
export interface BestSummary {
  valid: boolean;
  steiner: number;
  obtuse: number;
}

export function summarize(report: Report): BestSummary {
  return { valid: report.valid, steiner: report.steiner_points, obtuse: report.obtuse_triangles };
}

export function isNonObtuse(s: BestSummary): boolean {
  return s.valid && s.obtuse === 0;
}

/** Orders two bests: negative if `a` is better. Valid before invalid, non-obtuse before obtuse;
 * among non-obtuse ones fewer Steiner points, among obtuse ones fewer obtuse triangles, then
 * fewer Steiner points. */
export function compareBest(a: BestSummary, b: BestSummary): number {
  if (a.valid !== b.valid) return a.valid ? -1 : 1;
  const an = isNonObtuse(a);
  const bn = isNonObtuse(b);
  if (an !== bn) return an ? -1 : 1;
  if (!an && a.obtuse !== b.obtuse) return a.obtuse - b.obtuse;
  return a.steiner - b.steiner;
}

/** The summary the Rust plan reads: the member's own count, unless the exact verifier says
 * its best is not a valid non-obtuse solution (then it has none to share). */
export function planSummary(reported: MemberSummary, best: BestSummary | undefined): MemberSummary {
  const ok = best !== undefined && isNonObtuse(best);
  return { bestSteiner: ok ? reported.bestSteiner : null, finished: reported.finished };
}

/** The seeds of a group: the user's seed for the first member, then seed+1, seed+2, … */
export function groupSeeds(seed: number, jobs: number): number[] {
  return Array.from({ length: Math.max(1, jobs) }, (_, k) => seed + k);
}
