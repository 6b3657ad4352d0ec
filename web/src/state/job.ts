// Pure state transitions of one instance: starting a run, applying a worker reply, offering a
// solution (solver result or dropped file). No DOM, no workers: each returns the new item and the
// notes to log, and tests/unit/job.test.ts drives them directly.
//
// The rule that keeps "what is shown is what is downloaded": an item has ONE kept solution, the
// best valid one seen so far. A new candidate replaces it only when strictly better (non-obtuse
// before obtuse, then fewer obtuse triangles, then fewer Steiner points); anything else becomes
// `other`, shown and downloadable only on request.

import type { Report, Reply } from '../worker/protocol';
import { type Candidate, type HistoryPoint, type Item, type Origin, type Run, countsLabel } from './items';

export type NoteKind = 'info' | 'warn' | 'error';
export interface Note {
  kind: NoteKind;
  text: string;
}

export interface Transition {
  item: Item;
  notes: Note[];
  /** the kept solution changed (persist it, refresh the download) */
  keptChanged: boolean;
}

/** Most history points kept per run (older points are thinned, every other one dropped). */
export const HISTORY_CAP = 2000;

/** Ordering key of a valid report: lower is better. Undefined for an invalid one. */
function rank(r: Report): [number, number] | undefined {
  return r.valid ? [r.obtuse_triangles, r.steiner_points] : undefined;
}

/** True when report `a` is strictly better than `b` (an invalid report is never better). */
export function better(a: Report, b: Report | undefined): boolean {
  const ra = rank(a);
  if (!ra) return false;
  const rb = b ? rank(b) : undefined;
  if (!rb) return true;
  return ra[0] < rb[0] || (ra[0] === rb[0] && ra[1] < rb[1]);
}

export type VerdictState = 'verified' | 'obtuse' | 'invalid';

/** The verdict in words: "verified, non-obtuse" and "valid but obtuse" are different things. */
export function verdictOf(r: Report): { state: VerdictState; words: string } {
  if (!r.valid) return { state: 'invalid', words: 'invalid' };
  if (r.obtuse_triangles > 0) return { state: 'obtuse', words: 'valid but obtuse' };
  return { state: 'verified', words: 'verified, non-obtuse' };
}

/** "run 2 (seed 1, 8 s)", "file x.solution.json", with "restored" when it came from storage. */
export function originLabel(c: { origin: Origin; restored?: boolean | undefined }): string {
  const o = c.origin;
  const base =
    o.kind === 'run'
      ? `run ${o.run} (seed ${o.seed}, ${fmtSeconds(o.budgetMs)}${o.from ? `, from ${o.from}` : ''})`
      : `file ${o.name}`;
  return c.restored ? `${base}, restored` : base;
}

/** Short form for badges and rows: "run 2", "file x.json". */
export function originShort(o: Origin): string {
  return o.kind === 'run' ? `run ${o.run}` : `file ${o.name}`;
}

function fmtSeconds(ms: number): string {
  const s = ms / 1000;
  return `${Number.isInteger(s) ? s : s.toFixed(1)} s`;
}

function summary(r: Report): string {
  return `${verdictOf(r).words}: ${countsLabel(r.obtuse_triangles, r.steiner_points)}`;
}

/** Offers a verified candidate: it becomes the kept solution if strictly better, else `other`. */
export function offer(item: Item, cand: Candidate): { item: Item; kept: boolean } {
  const r = cand.verified.report;
  if (item.kept && item.kept.json === cand.json) return { item, kept: false };
  if (better(r, item.kept?.verified.report)) {
    return { item: { ...item, kept: cand, other: undefined, view: 'kept' }, kept: true };
  }
  // Invalid files are drawn at once (their errors are the point); worse valid ones on request.
  return { item: { ...item, other: cand, view: r.valid ? item.view : 'other' }, kept: false };
}

/** Starts run n+1 (queued until a worker takes it). */
export function startRun(
  item: Item,
  run: { jobId: number; seed: number; budgetMs: number; from?: string | undefined },
): Item {
  return {
    ...item,
    status: 'queued',
    runs: item.runs + 1,
    run: { n: item.runs + 1, jobId: run.jobId, seed: run.seed, budgetMs: run.budgetMs, from: run.from, history: [], firstNonObtuseMs: null },
    progress: undefined,
    snapshot: undefined,
    snapshots: 0,
    error: undefined,
    view: 'kept',
  };
}

/** A queued run was cancelled before any worker took it. */
export function cancelQueued(item: Item): Item {
  return item.status === 'queued' ? { ...item, status: item.kept ? statusOfKept(item) : 'loaded' } : item;
}

function statusOfKept(item: Item): Item['status'] {
  const r = item.kept?.verified.report;
  if (!r) return 'loaded';
  return r.obtuse_triangles === 0 ? 'verified' : 'obtuse';
}

function record(history: HistoryPoint[], p: HistoryPoint): HistoryPoint[] {
  const last = history[history.length - 1];
  if (last && last.obtuse === p.obtuse && last.steiner === p.steiner && last.best === p.best) return history;
  let h = [...history, p];
  if (h.length > HISTORY_CAP) h = h.filter((_, i) => i % 2 === 0 || i === h.length - 1);
  return h;
}

function runOrigin(item: Item): Origin {
  const r = item.run;
  return { kind: 'run', run: r?.n ?? item.runs, seed: r?.seed ?? 0, budgetMs: r?.budgetMs ?? 0, from: r?.from };
}

/** Applies one reply of the item's current job. Replies of other jobs must not reach it. */
export function applyReply(item: Item, reply: Reply): Transition {
  const notes: Note[] = [];
  switch (reply.type) {
    case 'progress': {
      const p = reply.progress;
      const run = item.run;
      if (item.progress === undefined && run?.from !== undefined) {
        notes.push({ kind: 'info', text: `warm start from ${run.from}: starts at ${countsLabel(p.obtuse, p.steiner)}` });
      }
      const next: Item = {
        ...item,
        progress: p,
        status: reply.paused ? 'paused' : 'running',
        ...(reply.snapshot ? { snapshot: reply.snapshot, snapshots: item.snapshots + 1 } : {}),
        run: run && {
          ...run,
          history: record(run.history, { ms: p.elapsedMs, obtuse: p.obtuse, steiner: p.steiner, best: p.bestSteiner }),
          firstNonObtuseMs: run.firstNonObtuseMs ?? p.firstFeasibleMs,
        },
      };
      return { item: next, notes, keptChanged: false };
    }
    case 'best': {
      // A periodic (or paused) report of the running search: keep it if it is better.
      const o = offer(item, { json: reply.solutionJson, verified: reply.verified, origin: runOrigin(item) });
      // Not kept: do not show it as `other` yet; the run's final result decides that.
      const next = o.kept ? o.item : item;
      return { item: next, notes, keptChanged: o.kept };
    }
    case 'finished': {
      const p = reply.progress;
      const run = item.run;
      const n = run?.n ?? item.runs;
      let next: Item = {
        ...item,
        progress: p,
        snapshot: reply.snapshot,
        snapshots: item.snapshots + 1,
        run: run && {
          ...run,
          history: record(run.history, { ms: p.elapsedMs, obtuse: p.obtuse, steiner: p.steiner, best: p.bestSteiner }),
          firstNonObtuseMs: run.firstNonObtuseMs ?? p.firstFeasibleMs,
        },
      };
      if (reply.solutionJson === null || !reply.verified) {
        notes.push({ kind: 'warn', text: `run ${n} ended without a solution` });
        next = { ...next, status: 'failed' };
        return { item: next, notes, keptChanged: false };
      }
      const r = reply.verified.report;
      const before = next.kept;
      const wasKept = before?.json === reply.solutionJson;
      const o = offer(next, { json: reply.solutionJson, verified: reply.verified, origin: runOrigin(item) });
      next = o.item;
      const v = verdictOf(r);
      next = { ...next, status: v.state === 'invalid' ? 'failed' : v.state };
      const how = reply.stopped ? 'stopped' : 'finished';
      if (v.state === 'invalid') {
        notes.push({ kind: 'error', text: `run ${n}: the solver's solution FAILED verification (${r.errors.length} errors)` });
      } else if (o.kept || wasKept) {
        notes.push({
          kind: v.state === 'verified' ? 'info' : 'warn',
          text: `run ${n} ${how}: ${summary(r)}; this is the kept solution (Download gives it)`,
        });
      } else {
        const k = next.kept;
        notes.push({
          kind: 'warn',
          text: `run ${n} ${how}: ${summary(r)}, not better than the kept ${k ? `${originLabel(k)} (${countsLabel(k.verified.report.obtuse_triangles, k.verified.report.steiner_points)})` : 'one'}; the kept one stays, this one is offered separately`,
        });
      }
      return { item: next, notes, keptChanged: o.kept };
    }
    case 'error':
      return {
        item: { ...item, status: 'error', error: reply.message },
        notes: [{ kind: 'error', text: `solver error: ${reply.message}` }],
        keptChanged: false,
      };
    default:
      return { item, notes, keptChanged: false };
  }
}

/** The worker of the item's job died. */
export function crashed(item: Item, message: string): Transition {
  return {
    item: { ...item, status: 'error', error: message },
    notes: [{ kind: 'error', text: `the worker crashed (${message}); it was replaced, start again to retry` }],
    keptChanged: false,
  };
}

/** A dropped solution file, verified in the worker. */
export function importFile(item: Item, name: string, json: string, verified: Candidate['verified']): Transition {
  const r = verified.report;
  const o = offer(item, { json, verified, origin: { kind: 'file', name } });
  let next = o.item;
  if (!item.run || !['queued', 'running', 'paused'].includes(item.status)) {
    if (o.kept) next = { ...next, status: statusOfKept(next) };
  }
  const notes: Note[] = [];
  if (!r.valid) {
    notes.push({ kind: 'error', text: `verification failed with ${r.errors.length} error${r.errors.length === 1 ? '' : 's'}; not kept` });
  } else if (o.kept) {
    notes.push({ kind: 'info', text: `${summary(r)}; this is now the kept solution (Download gives it)` });
  } else if (item.kept?.json === json) {
    notes.push({ kind: 'info', text: `${summary(r)}; the same as the kept solution` });
  } else {
    const k = next.kept;
    notes.push({
      kind: 'warn',
      text: `${summary(r)}, not better than the kept ${k ? `${originLabel(k)} (${countsLabel(k.verified.report.obtuse_triangles, k.verified.report.steiner_points)})` : 'one'}; the kept one stays, this file is offered separately`,
    });
  }
  return { item: next, notes, keptChanged: o.kept };
}

/** A solution restored from storage (re-verified after the reload). */
export function restore(item: Item, cand: Candidate): Item {
  const o = offer(item, { ...cand, restored: true });
  return o.kept ? { ...o.item, status: statusOfKept(o.item) } : item;
}

/** Puts back the run count and the last run (for its plot) after a reload, so the next run is
 * numbered after the stored ones and "run 2" never names two different runs. A run that was
 * going on when the page closed is shown as ended (nothing runs it any more). */
export function restoreRuns(item: Item, runs: number | undefined, run: Run | undefined): Item {
  const n = Math.max(item.runs, runs ?? 0, run?.n ?? 0);
  if (n === item.runs && !run) return item;
  // jobId -1: no job of this page owns the stored run, so no reply can reach it.
  return { ...item, runs: n, run: item.run ?? (run && { ...run, jobId: -1 }) };
}

/** The search just reached the best known count (non-obtuse, at most `best` Steiner points). */
export function reachedBest(item: Item, before: Item, best: number | undefined): boolean {
  const p = item.progress;
  return (
    item.status === 'running' &&
    p !== undefined &&
    p.obtuse === 0 &&
    best !== undefined &&
    p.steiner <= best &&
    before.progress?.steiner !== p.steiner
  );
}
