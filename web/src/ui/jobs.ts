// The job controller: starts, steps, pauses and stops solver runs on the worker pool, routes each
// reply to its item through the pure transitions of state/job.ts, and asks running searches for
// their best solution every few seconds (so it can be kept and stored while the search runs).

import { type Item, isActive } from '../state/items';
import { type Transition, applyReply, cancelQueued, crashed, startRun } from '../state/job';
import { SolverPool, type WorkerLike } from '../worker/pool';
import { type Pace, type Reply } from '../worker/protocol';
import { $ } from './dom';
import type { SearchOptions } from './options';

/** How often a running search is asked for its best verified solution. */
export const REPORT_INTERVAL_MS = 3000;

export interface JobHost {
  item(key: number): Item | undefined;
  /** the item changed by a transition (notes to log, kept solution to store) */
  changed(t: Transition, before: Item): void;
  log(kind: 'info' | 'warn' | 'error', file: string | undefined, text: string): void;
}

function makeWorker(): WorkerLike {
  return new Worker(new URL('../worker/solver.worker.ts', import.meta.url), {
    type: 'module',
    name: 'nonobtuse',
  }) as unknown as WorkerLike;
}

export class Jobs {
  readonly pool: SolverPool;
  private readonly owner = new Map<number, number>();
  private nextJob = 1;
  private timer: ReturnType<typeof setInterval> | undefined;

  constructor(
    size: number,
    pace: Pace,
    private readonly host: JobHost,
  ) {
    this.pool = new SolverPool(
      makeWorker,
      size,
      {
        reply: (jobId, reply) => this.onReply(jobId, reply),
        crashed: (jobId, message) => this.onCrash(jobId, message),
      },
      pace,
      // Spare workers join a job with other seeds and exchange solutions (portfolio.ts).
      { portfolio: true },
    );
  }

  static worker(): WorkerLike {
    return makeWorker();
  }

  private current(jobId: number): Item | undefined {
    const key = this.owner.get(jobId);
    const item = key === undefined ? undefined : this.host.item(key);
    // A reply of an older run of the item (or of a removed item) changes nothing.
    return item && item.run?.jobId === jobId ? item : undefined;
  }

  /** Starts a run (optionally paused, optionally warm-started from a solution). */
  start(item: Item, opts: SearchOptions, paused: boolean, live: boolean, from?: { json: string; name: string }): Item {
    if (isActive(item)) return item;
    const jobId = this.nextJob++;
    const next = startRun(item, { jobId, seed: opts.seed, budgetMs: opts.timeLimitMs, from: from?.name });
    this.owner.set(jobId, item.key);
    if (live) this.pool.setLive(jobId);
    this.pool.enqueue({
      id: jobId,
      instanceJson: item.instanceJson,
      options: opts,
      paused,
      ...(from ? { startJson: from.json } : {}),
    });
    const seeds = this.pool.seedsOf(jobId);
    if (seeds && seeds.length > 1) {
      this.host.log('info', item.uid, `${seeds.length} workers search it (seeds ${seeds.join(', ')}), exchanging their best solutions`);
    }
    this.syncTimer();
    return next;
  }

  /** Stops a run: a queued one is dropped at once, a running one ends with its best solution. */
  stop(item: Item): Item {
    const id = item.run?.jobId;
    if (id === undefined || !isActive(item)) return item;
    if (this.pool.stop(id) === 'dequeued') return cancelQueued(item);
    return item;
  }

  control(item: Item, action: 'pause' | 'resume' | 'step'): Item {
    const id = item.run?.jobId;
    if (id === undefined) return item;
    this.pool.control(id, action);
    if (action === 'pause' && item.status === 'running') return { ...item, status: 'paused' };
    if (action === 'resume' && item.status === 'paused') return { ...item, status: 'running' };
    return item;
  }

  setLive(item: Item | undefined): void {
    this.pool.setLive(item?.run?.jobId);
  }

  /** Forgets an item's job (the item was removed). */
  drop(item: Item): void {
    const id = item.run?.jobId;
    if (id === undefined) return;
    if (isActive(item)) this.pool.stop(id);
    this.owner.delete(id);
  }

  private onReply(jobId: number, reply: Reply): void {
    const item = this.current(jobId);
    if (!item) return;
    const t = applyReply(item, reply);
    if (reply.type === 'finished' || reply.type === 'error') this.owner.delete(jobId);
    this.host.changed(t, item);
    this.syncTimer();
  }

  private onCrash(jobId: number | undefined, message: string): void {
    const item = jobId === undefined ? undefined : this.current(jobId);
    if (!item || jobId === undefined) {
      this.host.log('error', undefined, `a solver worker crashed (${message}); it was replaced`);
      return;
    }
    this.owner.delete(jobId);
    this.host.changed(crashed(item, message), item);
    this.syncTimer();
  }

  /** Jobs with a worker right now. */
  running(): number[] {
    return this.pool.running();
  }

  private syncTimer(): void {
    const any = this.owner.size > 0;
    if (any && this.timer === undefined) {
      this.timer = setInterval(() => {
        for (const id of this.pool.running()) this.pool.report(id);
      }, REPORT_INTERVAL_MS);
    } else if (!any && this.timer !== undefined) {
      clearInterval(this.timer);
      this.timer = undefined;
    }
  }
}

/** Starts a solver worker once to show the engine version (and a load failure early). */
export function probeEngine(log: JobHost['log']): void {
  const w = makeWorker();
  const badge = $('engine');
  w.onmessage = (ev) => {
    const r = ev.data;
    if (r.type === 'ready') {
      badge.textContent = r.version;
      badge.classList.remove('error');
    } else if (r.type === 'fatal') {
      badge.textContent = 'engine failed to load';
      badge.classList.add('error');
      log('error', undefined, r.message);
    }
    w.terminate();
  };
  w.onerror = (ev) => {
    badge.textContent = 'engine failed to load';
    badge.classList.add('error');
    log('error', undefined, `worker failed to start: ${ev.message ?? 'unknown error'}`);
    w.terminate();
  };
}
