// Worker pool for solving jobs, and a promise-based RPC client for parse/verify requests.
// Both are written against `WorkerLike`, so the scheduling logic is unit-tested without a
// browser (tests/unit/pool.test.ts).

import type { Control, Pace, Reply, Request, SolveOptions } from './protocol';

export interface WorkerLike {
  postMessage(msg: Request): void;
  terminate(): void;
  onmessage: ((ev: { data: Reply }) => void) | null;
  onerror: ((ev: { message?: string }) => void) | null;
}

export type WorkerFactory = () => WorkerLike;

export interface JobSpec {
  id: number;
  instanceJson: string;
  options: SolveOptions;
  paused: boolean;
  /** warm start from this solution (official JSON) */
  startJson?: string | undefined;
}

export interface PoolEvents {
  /** progress / best / finished / error of a job */
  reply(jobId: number, reply: Reply): void;
  /** the worker running `jobId` died (the job is lost); it has been replaced */
  crashed(jobId: number | undefined, message: string): void;
}

interface Slot {
  worker: WorkerLike;
  jobId: number | undefined;
}

/** Default pool size: one worker per core, minus one for the page, at least one. */
export function poolSize(hardwareConcurrency: number | undefined): number {
  const n = Math.floor(hardwareConcurrency ?? 2);
  return Math.max(1, (Number.isFinite(n) ? n : 2) - 1);
}

export class SolverPool {
  private readonly slots: Slot[] = [];
  private readonly queue: JobSpec[] = [];
  private liveId: number | undefined;
  private pace: Pace;

  constructor(
    private readonly factory: WorkerFactory,
    size: number,
    private readonly events: PoolEvents,
    pace: Pace,
  ) {
    this.pace = pace;
    for (let i = 0; i < Math.max(1, size); i++) this.slots.push(this.spawn());
  }

  get size(): number {
    return this.slots.length;
  }

  /** Job ids waiting for a worker, in order. */
  queued(): number[] {
    return this.queue.map((j) => j.id);
  }

  /** Job ids currently on a worker. */
  running(): number[] {
    return this.slots.flatMap((s) => (s.jobId === undefined ? [] : [s.jobId]));
  }

  isActive(id: number): boolean {
    return this.running().includes(id) || this.queue.some((j) => j.id === id);
  }

  enqueue(spec: JobSpec): void {
    if (this.isActive(spec.id)) return;
    this.queue.push(spec);
    this.dispatch();
  }

  /** Stops a job: dequeues it if waiting (returns 'dequeued'), else asks its worker to stop
   * and keep the best solution ('stopping'). */
  stop(id: number): 'dequeued' | 'stopping' | 'unknown' {
    const qi = this.queue.findIndex((j) => j.id === id);
    if (qi >= 0) {
      this.queue.splice(qi, 1);
      return 'dequeued';
    }
    const slot = this.slots.find((s) => s.jobId === id);
    if (!slot) return 'unknown';
    slot.worker.postMessage({ type: 'control', id, action: 'stop' });
    return 'stopping';
  }

  control(id: number, action: Control): boolean {
    if (action === 'stop') return this.stop(id) !== 'unknown';
    const slot = this.slots.find((s) => s.jobId === id);
    if (!slot) {
      const queued = this.queue.find((j) => j.id === id);
      if (queued && (action === 'pause' || action === 'resume')) {
        queued.paused = action === 'pause';
        return true;
      }
      return false;
    }
    slot.worker.postMessage({ type: 'control', id, action });
    return true;
  }

  setPace(pace: Pace): void {
    this.pace = pace;
    for (const s of this.slots) {
      if (s.jobId !== undefined) s.worker.postMessage({ type: 'pace', id: s.jobId, pace });
    }
  }

  /** Only the viewed job streams snapshots. */
  setLive(id: number | undefined): void {
    if (id === this.liveId) return;
    const old = this.liveId;
    this.liveId = id;
    for (const s of this.slots) {
      if (s.jobId === undefined) continue;
      if (s.jobId === old) s.worker.postMessage({ type: 'live', id: old, live: false });
      if (s.jobId === id) s.worker.postMessage({ type: 'live', id, live: true });
    }
  }

  /** Terminates every worker (page unload, tests). */
  dispose(): void {
    for (const s of this.slots) s.worker.terminate();
    this.slots.length = 0;
    this.queue.length = 0;
  }

  private spawn(): Slot {
    const slot: Slot = { worker: this.factory(), jobId: undefined };
    slot.worker.onmessage = (ev) => this.onReply(slot, ev.data);
    slot.worker.onerror = (ev) => this.onCrash(slot, ev.message ?? 'worker error');
    return slot;
  }

  private onReply(slot: Slot, reply: Reply): void {
    if (reply.type === 'ready') return;
    if (reply.type === 'fatal') {
      this.onCrash(slot, reply.message);
      return;
    }
    if (!('id' in reply) || reply.id !== slot.jobId) return; // stale message of an old job
    const id = slot.jobId;
    if (reply.type === 'finished' || reply.type === 'error') {
      slot.jobId = undefined;
    }
    this.events.reply(id, reply);
    this.dispatch();
  }

  private onCrash(slot: Slot, msg: string): void {
    const i = this.slots.indexOf(slot);
    if (i < 0) return; // already replaced
    slot.worker.onmessage = null;
    slot.worker.onerror = null;
    slot.worker.terminate();
    const lost = slot.jobId;
    this.slots[i] = this.spawn();
    this.events.crashed(lost, msg);
    this.dispatch();
  }

  private dispatch(): void {
    for (const slot of this.slots) {
      if (slot.jobId !== undefined) continue;
      const next = this.queue.shift();
      if (!next) return;
      slot.jobId = next.id;
      slot.worker.postMessage({
        type: 'solve',
        id: next.id,
        instanceJson: next.instanceJson,
        options: next.options,
        pace: this.pace,
        paused: next.paused,
        live: next.id === this.liveId,
        ...(next.startJson !== undefined ? { startJson: next.startJson } : {}),
      });
    }
  }
}

type Pending = { resolve: (r: Reply) => void; reject: (e: Error) => void };

type Unsent<R> = R extends unknown ? Omit<R, 'id'> : never;

/** Request/response over one worker (parse and verify). A crashed worker is replaced and its
 * pending requests fail with the crash message. */
export class WorkerRpc {
  private worker: WorkerLike;
  private nextId = 1;
  private readonly pending = new Map<number, Pending>();

  constructor(
    private readonly factory: WorkerFactory,
    private readonly onCrashed: (message: string) => void = () => {},
  ) {
    this.worker = this.spawn();
  }

  request(msg: Unsent<Extract<Request, { type: 'parse' | 'verify' }>>): Promise<Reply> {
    const id = this.nextId++;
    return new Promise<Reply>((resolve, reject) => {
      this.pending.set(id, { resolve, reject });
      this.worker.postMessage({ ...msg, id } as Request);
    });
  }

  dispose(): void {
    this.worker.terminate();
    for (const p of this.pending.values()) p.reject(new Error('worker disposed'));
    this.pending.clear();
  }

  private spawn(): WorkerLike {
    const w = this.factory();
    w.onmessage = (ev) => {
      const reply = ev.data;
      if (reply.type === 'ready') return;
      if (reply.type === 'fatal') {
        this.crash(w, reply.message);
        return;
      }
      const p = this.pending.get(reply.id);
      if (!p) return;
      this.pending.delete(reply.id);
      p.resolve(reply);
    };
    w.onerror = (ev) => this.crash(w, ev.message ?? 'worker error');
    return w;
  }

  private crash(w: WorkerLike, message: string): void {
    if (w !== this.worker) return;
    w.onmessage = null;
    w.onerror = null;
    w.terminate();
    const failed = [...this.pending.values()];
    this.pending.clear();
    this.worker = this.spawn();
    for (const p of failed) p.reject(new Error(message));
    this.onCrashed(message);
  }
}
