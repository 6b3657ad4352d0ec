// Browser portfolio: spare pool workers join a job's search with other seeds and exchange best
// solutions by warm start, like the native `solve --jobs N` (crates/solver/src/portfolio.rs,
// `plan_exchange`). Pure decision logic, unit-tested in tests/unit/portfolio.test.ts; the pool
// (pool.ts) applies it.

import type { Report } from './protocol';

/** How often the pool asks a group's members for their best solution (ms of wall time). */
export const EXCHANGE_INTERVAL_MS = 2_000;

/** The counts of a member's best solution that decide the exchange (from the exact verifier). */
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

/** The index of the best known summary (the first one on ties), or -1 if none is known. */
export function bestIndex(bests: readonly (BestSummary | undefined)[]): number {
  let best = -1;
  bests.forEach((s, i) => {
    if (s === undefined) return;
    const b = best >= 0 ? bests[best] : undefined;
    if (b === undefined || compareBest(s, b) < 0) best = i;
  });
  return best;
}

export type ExchangeAction = { kind: 'continue' } | { kind: 'adopt'; from: number };

/** What each member does after an exchange (members in group order, `undefined` = no report
 * yet, e.g. just restarted). As natively: only a non-obtuse best is shared; a member whose
 * best is strictly worse (more Steiner points, or obtuse or invalid) restarts from it; ties and
 * members without a report keep going. */
export function planExchange(bests: readonly (BestSummary | undefined)[]): ExchangeAction[] {
  const holder = bestIndex(bests);
  const b = holder >= 0 ? bests[holder] : undefined;
  return bests.map((s, i) => {
    if (b === undefined || !isNonObtuse(b) || i === holder || s === undefined) return { kind: 'continue' };
    return compareBest(b, s) < 0 ? { kind: 'adopt', from: holder } : { kind: 'continue' };
  });
}

/** The seeds of a group: the user's seed for the first member, then seed+1, seed+2, … */
export function groupSeeds(seed: number, jobs: number): number[] {
  return Array.from({ length: Math.max(1, jobs) }, (_, k) => seed + k);
}

/** The seed of a member's `k`-th warm restart (k >= 1): a 32-bit mix of its own seed and k.
 * A restart that reused the member's seed from the same start would repeat the same search;
 * the native portfolio derives fresh restart seeds the same way (SplitMix64 there). */
export function restartSeed(seed: number, k: number): number {
  let h = Math.imul((seed >>> 0) ^ Math.floor(seed / 2 ** 32), 0x9e3779b1) ^ Math.imul(k >>> 0, 0x85ebca6b);
  h ^= h >>> 16;
  h = Math.imul(h, 0x85ebca6b);
  h ^= h >>> 13;
  h = Math.imul(h, 0xc2b2ae35);
  h ^= h >>> 16;
  return h >>> 0;
}

/** Adds `"jobs"` and `"seeds"` to the meta object of a solution (official compact JSON as the
 * wasm module writes it); the coordinates are left untouched (no float round trip). */
export function withGroupMeta(solutionJson: string, seeds: readonly number[]): string {
  const extra = `"jobs":${seeds.length},"seeds":[${seeds.join(',')}]`;
  const m = /"meta"\s*:\s*\{(\s*\})?/.exec(solutionJson);
  if (!m) {
    const end = solutionJson.lastIndexOf('}');
    if (end < 0) return solutionJson;
    return `${solutionJson.slice(0, end)},"meta":{${extra}}${solutionJson.slice(end)}`;
  }
  const at = m.index + m[0].length;
  if (m[1] !== undefined) return `${solutionJson.slice(0, m.index)}"meta":{${extra}}${solutionJson.slice(at)}`;
  return `${solutionJson.slice(0, at)}${extra},${solutionJson.slice(at)}`;
}
