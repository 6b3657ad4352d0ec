// Totals over every loaded instance (pure, unit-tested): the batch line of the instance list.

import { type Item, formatMs, scoreOf } from './items';

export interface Totals {
  instances: number;
  /** instances whose kept solution is verified non-obtuse */
  nonObtuse: number;
  /** Σ Steiner points over the kept non-obtuse solutions */
  steiner: number;
  /** Σ CG:SHOP score over the kept solutions of instances with a best known count */
  score: number;
  scored: number;
  running: number;
  queued: number;
  /** estimated time until every running and queued job has ended (budgets over the workers) */
  etaMs: number;
}

export function batchTotals(items: readonly Item[], workers: number): Totals {
  const t: Totals = { instances: items.length, nonObtuse: 0, steiner: 0, score: 0, scored: 0, running: 0, queued: 0, etaMs: 0 };
  let left = 0;
  let longest = 0;
  for (const it of items) {
    const r = it.kept?.verified.report;
    if (r && r.valid) {
      if (r.obtuse_triangles === 0) {
        t.nonObtuse++;
        t.steiner += r.steiner_points;
      }
      const s = scoreOf(it.uid, r.steiner_points, r.obtuse_triangles).score;
      if (s !== undefined) {
        t.score += s;
        t.scored++;
      }
    }
    const budget = it.run?.budgetMs ?? 0;
    if (it.status === 'running' || it.status === 'paused') {
      t.running++;
      const rest = Math.max(0, budget - (it.progress?.elapsedMs ?? 0));
      left += rest;
      longest = Math.max(longest, rest);
    } else if (it.status === 'queued') {
      t.queued++;
      left += budget;
      longest = Math.max(longest, budget);
    }
  }
  // Jobs run side by side on the workers; no job ends sooner than its own remaining budget.
  t.etaMs = Math.max(longest, left / Math.max(1, workers));
  return t;
}

export function totalsLabel(t: Totals): string {
  if (t.instances === 0) return '';
  const parts = [`${t.nonObtuse}/${t.instances} non-obtuse`, `Σ Steiner ${t.steiner}`];
  if (t.scored > 0) parts.push(`Σ score ${t.score.toFixed(3)}`);
  if (t.running + t.queued > 0) parts.push(`${t.running} running, ${t.queued} queued, ETA ${formatMs(t.etaMs)}`);
  return parts.join(' · ');
}
