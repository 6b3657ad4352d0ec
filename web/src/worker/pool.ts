// Worker pool for solving jobs, and a promise-based RPC client for parse/verify requests.
// Both are written against `WorkerLike`, so the scheduling logic is unit-tested without a
// browser (tests/unit/pool.test.ts).

import {
  type BestSummary,
  EXCHANGE_INTERVAL_MS,
  compareBest,
  groupSeeds,
  isNonObtuse,
  planExchange,
  summarize,
} from './portfolio';
import type { Control, Pace, Reply, Request, SolveOptions, Verified } from './protocol';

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
  /** the portfolio group of the job (jobs with helpers only) */
  group?: Group | undefined;
  /** a helper asked to stop to make room for a queued job */
  leaving?: boolean;
  /** the start of the member's last restart: a later best that is worse was posted before the
   * restart (the warm-started search never falls behind its start) and is not planned on */
  floor?: BestSummary | undefined;
}

interface GroupBest {
  json: string;
  verified: Verified;
  summary: BestSummary;
}

/** A job searched by several workers (portfolio): the first member streams the job's
 * progress; every member's best solution counts. */
interface Group {
  id: number;
  seeds: number[];
  members: Slot[];
  primary: Slot;
  /** latest best per member (undefined until it reports, and after a restart) */
  reports: Map<Slot, GroupBest | undefined>;
  best: GroupBest | undefined;
  /** the primary's `finished` reply, kept until every member has finished */
  final: Extract<Reply, { type: 'finished' }> | undefined;
  /** the job failed or was lost: later replies of the members are dropped */
  dead: boolean;
}

export interface PoolOptions {
  /** spare workers join running jobs with other seeds and exchange solutions (default off) */
  portfolio?: boolean;
  /** exchange period in ms (0: only by `exchange()`; default EXCHANGE_INTERVAL_MS) */
  exchangeMs?: number;
}

/** Default pool size: one worker per core, minus one for the page, at least one. */
export function poolSize(hardwareConcurrency: number | undefined): number {
  const n = Math.floor(hardwareConcurrency ?? 2);
  return Math.max(1, (Number.isFinite(n) ? n : 2) - 1);
}

export class SolverPool {
  private readonly slots: Slot[] = [];
  private readonly queue: JobSpec[] = [];
  private readonly groups = new Map<number, Group>();
  private liveId: number | undefined;
  private pace: Pace;
  private readonly portfolio: boolean;
  private readonly exchangeMs: number;
  private timer: ReturnType<typeof setInterval> | undefined;

  constructor(
    private readonly factory: WorkerFactory,
    size: number,
    private readonly events: PoolEvents,
    pace: Pace,
    options: PoolOptions = {},
  ) {
    this.pace = pace;
    this.portfolio = options.portfolio ?? false;
    this.exchangeMs = options.exchangeMs ?? EXCHANGE_INTERVAL_MS;
    for (let i = 0; i < Math.max(1, size); i++) this.slots.push(this.spawn());
  }

  get size(): number {
    return this.slots.length;
  }

  /** Job ids waiting for a worker, in order. */
  queued(): number[] {
    return this.queue.map((j) => j.id);
  }

  /** Job ids currently on a worker (once each, also when several workers search it). */
  running(): number[] {
    const ids = this.slots.flatMap((s) => (s.jobId === undefined ? [] : [s.jobId]));
    return ids.filter((id, i) => ids.indexOf(id) === i);
  }

  /** The seeds searching a running job (one unless spare workers joined it). */
  seedsOf(id: number): number[] | undefined {
    return this.groups.get(id)?.seeds;
  }

  isActive(id: number): boolean {
    return this.running().includes(id) || this.queue.some((j) => j.id === id);
  }

  enqueue(spec: JobSpec): void {
    if (this.isActive(spec.id)) return;
    this.queue.push(spec);
    this.dispatch();
  }

  /** Stops a job: dequeues it if waiting (returns 'dequeued'), else asks its worker(s) to stop
   * and keep the best solution ('stopping'). */
  stop(id: number): 'dequeued' | 'stopping' | 'unknown' {
    const qi = this.queue.findIndex((j) => j.id === id);
    if (qi >= 0) {
      this.queue.splice(qi, 1);
      return 'dequeued';
    }
    const slots = this.slotsOf(id);
    if (slots.length === 0) return 'unknown';
    for (const slot of slots) slot.worker.postMessage({ type: 'control', id, action: 'stop' });
    return 'stopping';
  }

  control(id: number, action: Control): boolean {
    if (action === 'stop') return this.stop(id) !== 'unknown';
    const slots = this.slotsOf(id);
    if (slots.length === 0) {
      const queued = this.queue.find((j) => j.id === id);
      if (queued && (action === 'pause' || action === 'resume')) {
        queued.paused = action === 'pause';
        return true;
      }
      return false;
    }
    for (const slot of slots) slot.worker.postMessage({ type: 'control', id, action });
    return true;
  }

  setPace(pace: Pace): void {
    this.pace = pace;
    for (const s of this.slots) {
      if (s.jobId !== undefined) s.worker.postMessage({ type: 'pace', id: s.jobId, pace });
    }
  }

  /** Only the viewed job streams snapshots (from its first worker). */
  setLive(id: number | undefined): void {
    if (id === this.liveId) return;
    const old = this.liveId;
    this.liveId = id;
    for (const s of this.slots) {
      if (s.jobId === undefined || (s.group && s.group.primary !== s)) continue;
      if (s.jobId === old) s.worker.postMessage({ type: 'live', id: old, live: false });
      if (s.jobId === id) s.worker.postMessage({ type: 'live', id, live: true });
    }
  }

  /** One exchange round: every member of every group posts its best (the replies drive
   * `planExchange`). Runs every `exchangeMs` while a group exists. */
  exchange(): void {
    for (const g of this.groups.values()) {
      if (g.dead || g.members.length < 2) continue;
      for (const m of g.members) if (!m.leaving) m.worker.postMessage({ type: 'report', id: g.id });
    }
  }

  /** Asks a single-worker job for its best solution now (a `best` reply follows if it has one).
   * Portfolio groups need no asking: their exchange rounds already report every improvement. */
  report(id: number): void {
    for (const slot of this.slotsOf(id)) {
      if (!slot.group) slot.worker.postMessage({ type: 'report', id });
    }
  }

  /** Terminates every worker (page unload, tests). */
  dispose(): void {
    for (const s of this.slots) s.worker.terminate();
    this.slots.length = 0;
    this.queue.length = 0;
    this.groups.clear();
    this.syncTimer();
  }

  private slotsOf(id: number): Slot[] {
    return this.slots.filter((s) => s.jobId === id);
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
    if (slot.group) {
      this.onGroupReply(slot, slot.group, reply);
      this.dispatch();
      return;
    }
    if (reply.type === 'finished' || reply.type === 'error') {
      slot.jobId = undefined;
    }
    this.events.reply(id, reply);
    this.dispatch();
  }

  private release(slot: Slot, g: Group): void {
    slot.jobId = undefined;
    slot.group = undefined;
    slot.leaving = false;
    slot.floor = undefined;
    g.members = g.members.filter((m) => m !== slot);
    g.reports.delete(slot);
    if (g.members.length === 0) this.groups.delete(g.id);
    this.syncTimer();
  }

  private offer(g: Group, json: string | null, verified: Verified | null): boolean {
    if (json === null || !verified) return false;
    const summary = summarize(verified.report);
    if (g.best && compareBest(summary, g.best.summary) >= 0) return false;
    g.best = { json, verified, summary };
    return true;
  }

  private onGroupReply(slot: Slot, g: Group, reply: Reply): void {
    if (g.dead) {
      if (reply.type === 'finished' || reply.type === 'error') this.release(slot, g);
      return;
    }
    switch (reply.type) {
      case 'progress': {
        if (slot !== g.primary) return;
        const b = g.best && isNonObtuse(g.best.summary) ? g.best.summary.steiner : null;
        const own = reply.progress.bestSteiner;
        const bestSteiner = b !== null && (own === null || b < own) ? b : own;
        this.events.reply(g.id, { ...reply, progress: { ...reply.progress, bestSteiner } });
        return;
      }
      case 'best': {
        const summary = summarize(reply.verified.report);
        if (this.offer(g, reply.solutionJson, reply.verified)) {
          this.events.reply(g.id, { ...reply });
        }
        if (slot.floor && compareBest(summary, slot.floor) > 0) return; // stale: sent before the restart
        g.reports.set(slot, { json: reply.solutionJson, verified: reply.verified, summary });
        this.plan(g);
        return;
      }
      case 'finished': {
        this.offer(g, reply.solutionJson, reply.verified);
        if (slot === g.primary) {
          g.final = reply;
          for (const m of g.members) {
            if (m !== slot) m.worker.postMessage({ type: 'control', id: g.id, action: 'stop' });
          }
        }
        this.release(slot, g);
        this.settle(g);
        return;
      }
      case 'error': {
        this.release(slot, g);
        if (slot === g.primary) {
          g.dead = true;
          for (const m of g.members) m.worker.postMessage({ type: 'control', id: g.id, action: 'stop' });
          this.events.reply(g.id, reply);
        } else {
          this.settle(g);
        }
        return;
      }
      default:
        return;
    }
  }

  /** Emits the group's result once the primary and every helper have finished. */
  private settle(g: Group): void {
    if (!g.final || g.members.length > 0) return;
    const f = g.final;
    g.final = undefined;
    const best = g.best;
    const own = f.progress.bestSteiner;
    const b = best && isNonObtuse(best.summary) ? best.summary.steiner : null;
    const bestSteiner = b !== null && (own === null || b < own) ? b : own;
    this.events.reply(g.id, {
      ...f,
      progress: { ...f.progress, bestSteiner },
      solutionJson: best ? best.json : f.solutionJson,
      verified: best ? best.verified : f.verified,
    });
  }

  private plan(g: Group): void {
    const members = g.members.filter((m) => !m.leaving);
    const actions = planExchange(members.map((m) => g.reports.get(m)?.summary));
    actions.forEach((a, i) => {
      if (a.kind !== 'adopt') return;
      const from = g.reports.get(members[a.from]!);
      const to = members[i]!;
      if (!from) return;
      g.reports.set(to, undefined);
      to.floor = from.summary;
      to.worker.postMessage({ type: 'restart', id: g.id, startJson: from.json });
    });
  }

  private onCrash(slot: Slot, msg: string): void {
    const i = this.slots.indexOf(slot);
    if (i < 0) return; // already replaced
    slot.worker.onmessage = null;
    slot.worker.onerror = null;
    slot.worker.terminate();
    const lost = slot.jobId;
    const g = slot.group;
    this.slots[i] = this.spawn();
    if (g) {
      this.release(slot, g);
      if (slot === g.primary && !g.dead) {
        g.dead = true;
        for (const m of g.members) m.worker.postMessage({ type: 'control', id: g.id, action: 'stop' });
        this.events.crashed(lost, msg);
      } else {
        this.events.crashed(undefined, msg);
        this.settle(g);
      }
    } else {
      this.events.crashed(lost, msg);
    }
    this.dispatch();
  }

  private send(slot: Slot, spec: JobSpec, seed: number, seeds: number[] | undefined, live: boolean): void {
    slot.jobId = spec.id;
    slot.worker.postMessage({
      type: 'solve',
      id: spec.id,
      instanceJson: spec.instanceJson,
      options: { ...spec.options, seed },
      pace: this.pace,
      paused: spec.paused,
      live,
      ...(spec.startJson !== undefined ? { startJson: spec.startJson } : {}),
      ...(seeds !== undefined ? { seeds } : {}),
    });
  }

  private dispatch(): void {
    const idle = this.slots.filter((s) => s.jobId === undefined);
    const leaving = this.slots.filter((s) => s.leaving).length;
    if (this.queue.length > leaving && idle.length === 0 && this.portfolio) {
      // Make room: the largest group gives up a helper (its best is kept), one per queued job.
      const groups = [...this.groups.values()].filter((g) => !g.dead && g.members.some((m) => m !== g.primary && !m.leaving));
      groups.sort((a, b) => b.members.length - a.members.length);
      const g = groups[0];
      const helper = g?.members.find((m) => m !== g.primary && !m.leaving);
      if (g && helper) {
        helper.leaving = true;
        helper.worker.postMessage({ type: 'control', id: g.id, action: 'stop' });
      }
      return;
    }
    const started: JobSpec[] = [];
    while (started.length < idle.length && this.queue.length > 0) started.push(this.queue.shift()!);
    if (started.length === 0) return;
    // Without the portfolio (or without spare workers) every job gets one worker, as before.
    const spare = this.portfolio ? idle.length - started.length : 0;
    started.forEach((spec, k) => {
      const n = 1 + Math.floor(spare / started.length) + (k < spare % started.length ? 1 : 0);
      const mine = idle.splice(0, n);
      const live = spec.id === this.liveId;
      if (n === 1) {
        this.send(mine[0]!, spec, spec.options.seed, undefined, live);
        return;
      }
      const seeds = groupSeeds(spec.options.seed, n);
      const g: Group = {
        id: spec.id,
        seeds,
        members: mine,
        primary: mine[0]!,
        reports: new Map(),
        best: undefined,
        final: undefined,
        dead: false,
      };
      this.groups.set(spec.id, g);
      mine.forEach((slot, i) => {
        slot.group = g;
        this.send(slot, spec, seeds[i]!, seeds, live && i === 0);
      });
    });
    this.syncTimer();
  }

  private syncTimer(): void {
    const want = this.exchangeMs > 0 && [...this.groups.values()].some((g) => !g.dead && g.members.length > 1);
    if (want && this.timer === undefined) {
      this.timer = setInterval(() => this.exchange(), this.exchangeMs);
    } else if (!want && this.timer !== undefined) {
      clearInterval(this.timer);
      this.timer = undefined;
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
