// Worker pool for solving jobs, and a promise-based RPC client for parse/verify requests.
// Both are written against `WorkerLike`, so the scheduling logic is unit-tested without a
// browser (tests/unit/pool.test.ts, portfolio.test.ts).
//
// Portfolio groups (spare workers on one job) exchange in rounds, as the native portfolio:
// every EXCHANGE_INTERVAL_MS each member reports (`report` -> `reported`), the primary's wasm
// module plans the round (`plan` -> `planned`, Rust `portfolio::plan`), and the members told to
// adopt restart from the holder's best (`restart`). When all have finished, a worker's wasm
// module writes the group's steps into the result's meta (`meta`).

import {
  type Group,
  type Slot,
  groupRun,
  newGroup,
  offer,
  onMemberFinished,
  onPlanned,
  onReported,
  shownBestSteiner,
  startRound,
} from './group';
import { helperToFree, solveRequest, workersPerJob } from './dispatch';
import { EXCHANGE_INTERVAL_MS, groupSeeds } from './portfolio';
import type { Control, Pace, Reply, Request, SolveOptions } from './protocol';
import { MetaRequests, groupFinished } from './results';

export { poolSize } from './dispatch';
export { WorkerRpc } from './rpc';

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

export interface PoolOptions {
  /** spare workers join running jobs with other seeds and exchange solutions (default off) */
  portfolio?: boolean;
  /** exchange period in ms (0: only by `exchange()`; default EXCHANGE_INTERVAL_MS) */
  exchangeMs?: number;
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
  /** group results waiting for their meta */
  private readonly metas = new MetaRequests();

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

  /** Starts an exchange round in every group: each member reports its best; once all have,
   * the Rust plan decides who restarts. Runs every `exchangeMs` while a group exists; a round
   * still incomplete when the next starts is dropped. */
  exchange(): void {
    for (const g of this.groups.values()) {
      for (const [m, req] of startRound(g)) m.worker.postMessage(req);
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
    this.metas.clear();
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
    if (this.metas.onReply(slot, reply)) return;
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
    if (reply.type === 'reported') {
      // A job searched alone answers `report` (see `report`) with its verified best: the page
      // keeps it as a `best` reply, as it does a group's.
      if (reply.best) this.events.reply(id, { type: 'best', id, ...reply.best });
      return;
    }
    this.events.reply(id, reply);
    this.dispatch();
  }

  private release(slot: Slot, g: Group): void {
    slot.jobId = undefined;
    slot.group = undefined;
    slot.leaving = false;
    slot.member = undefined;
    g.members = g.members.filter((m) => m !== slot);
    g.reports.delete(slot);
    if (g.members.length === 0) this.groups.delete(g.id);
    this.syncTimer();
  }

  private onGroupReply(slot: Slot, g: Group, reply: Reply): void {
    if (g.dead) {
      if (reply.type === 'finished' || reply.type === 'error') this.release(slot, g);
      return;
    }
    switch (reply.type) {
      case 'progress': {
        if (slot !== g.primary) return;
        const bestSteiner = shownBestSteiner(g, reply.progress.bestSteiner);
        this.events.reply(g.id, { ...reply, progress: { ...reply.progress, bestSteiner } });
        return;
      }
      case 'reported': {
        if (reply.best && offer(g, reply.best.solutionJson, reply.best.verified)) {
          this.events.reply(g.id, { type: 'best', id: g.id, ...reply.best });
        }
        const plan = onReported(g, slot, reply);
        if (plan) g.primary.worker.postMessage(plan);
        return;
      }
      case 'planned':
        for (const [m, req] of onPlanned(g, reply)) m.worker.postMessage(req);
        return;
      case 'finished': {
        offer(g, reply.solutionJson, reply.verified);
        onMemberFinished(g, slot, reply);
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

  /** Emits the group's result once the primary and every helper have finished, after a
   * worker's wasm module has written the whole group's run into its meta. */
  private settle(g: Group): void {
    if (!g.final || g.members.length > 0) return;
    const f = g.final;
    g.final = undefined;
    const best = g.best;
    const bestSteiner = shownBestSteiner(g, f.progress.bestSteiner);
    const emit = (json: string | undefined): void => this.events.reply(g.id, groupFinished(f, best, bestSteiner, json));
    const slot = this.slots.find((s) => s.jobId === undefined) ?? this.slots[0];
    if (!best || !slot) {
      emit(undefined);
      return;
    }
    this.metas.request(slot, g.id, best.json, groupRun(g), emit);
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
    this.metas.drop(slot);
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
    const group = seeds && { seeds, member: slot.member ?? 0, exchangeMs: this.exchangeMs || EXCHANGE_INTERVAL_MS };
    slot.worker.postMessage(solveRequest(spec, seed, this.pace, live, group));
  }

  private dispatch(): void {
    const idle = this.slots.filter((s) => s.jobId === undefined);
    const leaving = this.slots.filter((s) => s.leaving).length;
    if (this.queue.length > leaving && idle.length === 0 && this.portfolio) {
      // Make room: the largest group gives up a helper (its best is kept), one per queued job.
      const free = helperToFree(this.groups.values());
      if (free) {
        free.helper.leaving = true;
        free.helper.worker.postMessage({ type: 'control', id: free.group.id, action: 'stop' });
      }
      return;
    }
    const started: JobSpec[] = [];
    while (started.length < idle.length && this.queue.length > 0) started.push(this.queue.shift()!);
    if (started.length === 0) return;
    // Without the portfolio (or without spare workers) every job gets one worker.
    const counts = workersPerJob(idle.length, started.length, this.portfolio);
    started.forEach((spec, k) => {
      const n = counts[k]!;
      const mine = idle.splice(0, n);
      const live = spec.id === this.liveId;
      if (n === 1) {
        this.send(mine[0]!, spec, spec.options.seed, undefined, live);
        return;
      }
      const seeds = groupSeeds(spec.options.seed, n);
      const g = newGroup(spec.id, seeds, mine);
      this.groups.set(spec.id, g);
      mine.forEach((slot, i) => {
        slot.group = g;
        slot.member = i;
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
