// Per-instance state of the page and pure helpers over it (unit-tested).

import { bestKnown } from '../data/best_known';
import type { InstanceDrawing, Issue, Progress, Snapshot, Verified } from '../worker/protocol';

export type Status = 'loaded' | 'queued' | 'running' | 'paused' | 'verified' | 'obtuse' | 'failed' | 'error';

export interface Checked {
  json: string;
  verified: Verified;
}

/** Where a solution came from: a solver run of this page, a dropped file, or this browser's
 * storage (then `origin` is what it was when it was saved). */
export type Origin =
  | { kind: 'run'; run: number; seed: number; budgetMs: number; from?: string | undefined }
  | { kind: 'file'; name: string };

/** A verified solution and where it came from. */
export interface Candidate extends Checked {
  origin: Origin;
  /** restored from this browser's storage after a reload */
  restored?: boolean | undefined;
}

/** One point of the solver's history: the counts at a time of the run. */
export interface HistoryPoint {
  ms: number;
  obtuse: number;
  steiner: number;
  /** best non-obtuse Steiner count so far in the run (null before the first) */
  best: number | null;
}

/** The current (or last) solver run of an instance. */
export interface Run {
  n: number;
  jobId: number;
  seed: number;
  budgetMs: number;
  /** label of the solution it was warm-started from */
  from: string | undefined;
  /** counts over time (only changes are recorded) */
  history: HistoryPoint[];
  firstNonObtuseMs: number | null;
}

export interface Item {
  key: number;
  uid: string;
  /** file (or zip entry) the instance came from */
  name: string;
  instanceJson: string;
  drawing: InstanceDrawing;
  status: Status;
  /** solver runs started so far (run numbers are 1, 2, ...) */
  runs: number;
  run: Run | undefined;
  progress: Progress | undefined;
  snapshot: Snapshot | undefined;
  snapshots: number;
  /** THE solution of this instance: the best valid one seen (non-obtuse first, then fewer
   * obtuse, then fewer Steiner points). Download, panel and badge all refer to it. */
  kept: Candidate | undefined;
  /** the latest result that was not kept (worse, or invalid), offered separately */
  other: Candidate | undefined;
  /** which of the two is drawn when no search is active */
  view: 'kept' | 'other';
  error: string | undefined;
}

export function newItem(key: number, name: string, instanceJson: string, drawing: InstanceDrawing): Item {
  return {
    key,
    uid: drawing.uid,
    name,
    instanceJson,
    drawing,
    status: 'loaded',
    runs: 0,
    run: undefined,
    progress: undefined,
    snapshot: undefined,
    snapshots: 0,
    kept: undefined,
    other: undefined,
    view: 'kept',
    error: undefined,
  };
}

export function isActive(item: Item): boolean {
  return item.status === 'running' || item.status === 'paused' || item.status === 'queued';
}

/** The only solution ever offered for download: the kept one (it passed the exact verifier). */
export function downloadable(item: Item): Candidate | undefined {
  const s = item.kept;
  return s && s.verified.report.valid ? s : undefined;
}

export function statusLabel(item: Item): string {
  switch (item.status) {
    case 'loaded':
      return 'ready';
    case 'queued':
      return 'queued';
    case 'running':
      return item.progress ? item.progress.phase : 'starting';
    case 'paused':
      return 'paused';
    case 'verified':
      return 'non-obtuse';
    case 'obtuse':
      return 'obtuse';
    case 'failed':
      return 'not verified';
    case 'error':
      return 'error';
  }
}

/** "12 obtuse · 34 Steiner" with obtuse first (feasibility dominates). */
export function countsLabel(obtuse: number | undefined, steiner: number | undefined): string {
  if (obtuse === undefined || steiner === undefined) return '';
  return `${obtuse} obtuse · ${steiner} Steiner`;
}

/** Ratio of our Steiner count to the best known one, and the CG:SHOP score for it. */
export function scoreOf(
  uid: string,
  steiner: number | undefined,
  obtuse: number | undefined,
): { best: number | undefined; ratio: number | undefined; score: number | undefined } {
  const best = bestKnown(uid);
  if (steiner === undefined || obtuse === undefined) return { best, ratio: undefined, score: undefined };
  if (obtuse > 0) return { best, ratio: undefined, score: 0.5 * Math.pow(0.97, obtuse) };
  if (best === undefined) return { best, ratio: undefined, score: undefined };
  if (steiner === 0) return { best, ratio: 0, score: 1 };
  return { best, ratio: steiner / best, score: 0.5 + (0.5 * Math.min(best, steiner)) / steiner };
}

/** Where to draw an issue: its reported location, else the centroid of its points/edges. */
export function issueAnchor(issue: Issue, positions: Float64Array): { x: number; y: number } | undefined {
  if (issue.at && Number.isFinite(issue.at.approx[0]) && Number.isFinite(issue.at.approx[1])) {
    return { x: issue.at.approx[0], y: issue.at.approx[1] };
  }
  const ids = [...issue.points, ...issue.edges.flat()];
  let sx = 0;
  let sy = 0;
  let n = 0;
  for (const i of ids) {
    const x = positions[2 * i];
    const y = positions[2 * i + 1];
    if (x === undefined || y === undefined || !Number.isFinite(x) || !Number.isFinite(y)) continue;
    sx += x;
    sy += y;
    n++;
  }
  return n > 0 ? { x: sx / n, y: sy / n } : undefined;
}

/** World extent of an issue's points and edges (for zooming to it); at least `minSpan`. */
export function issueSpan(issue: Issue, positions: Float64Array, minSpan: number): number {
  const ids = [...issue.points, ...issue.edges.flat()];
  let minX = Infinity;
  let minY = Infinity;
  let maxX = -Infinity;
  let maxY = -Infinity;
  for (const i of ids) {
    const x = positions[2 * i];
    const y = positions[2 * i + 1];
    if (x === undefined || y === undefined || !Number.isFinite(x) || !Number.isFinite(y)) continue;
    minX = Math.min(minX, x);
    maxX = Math.max(maxX, x);
    minY = Math.min(minY, y);
    maxY = Math.max(maxY, y);
  }
  const span = minX <= maxX ? Math.max(maxX - minX, maxY - minY) * 2.5 : 0;
  return Math.max(span, minSpan);
}

export function formatMs(ms: number): string {
  if (!Number.isFinite(ms)) return '–';
  if (ms < 1000) return `${Math.round(ms)} ms`;
  if (ms < 60_000) return `${(ms / 1000).toFixed(1)} s`;
  const m = Math.floor(ms / 60_000);
  const s = Math.round((ms - m * 60_000) / 1000);
  return `${m} min ${s} s`;
}

/** "2.4 / 8.0 s": running time against the budget, compact enough for the stats grid. */
export function elapsedLabel(elapsedMs: number, budgetMs: number): string {
  if (budgetMs < 60_000) return `${(elapsedMs / 1000).toFixed(1)} / ${(budgetMs / 1000).toFixed(1)} s`;
  return `${formatMs(elapsedMs)} / ${formatMs(budgetMs)}`;
}
