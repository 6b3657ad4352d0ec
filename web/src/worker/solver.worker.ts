/// <reference lib="webworker" />
// The only place where the wasm module runs: instance parsing, exact verification, the search
// loop, and the portfolio's exchange plan and run meta (both computed in Rust). This file owns
// the solving job (one at a time per worker; the pool guarantees it): its loop, pacing,
// controls and replies. The requests that need no job are answered between slices by
// `answer.ts`; the running time is `active-time.ts`'s.
// The loop yields through a MessageChannel, not setTimeout(0): nested timeouts are clamped to
// >= 4 ms, a quarter of a 16 ms slice.

import init, { Solver, solverVersion } from '../wasm/nonobtuse_wasm.js';
import { ActiveTime } from './active-time';
import { answer, crash, isCrash, message, post, verify } from './answer';
import { CROSSOVER_SHARE, EXCHANGE_INTERVAL_MS } from './portfolio';
import { type Counters, type GroupPlace, type Pace, type Progress, type Reply, type Request, type Snapshot, type Verified, shouldPost } from './protocol';

const ready: Promise<void> = init().then(
  () => post({ type: 'ready', version: solverVersion() }),
  (err: unknown) => {
    post({ type: 'fatal', message: `cannot load the WebAssembly module: ${message(err)}` });
    throw err;
  },
);

interface Job {
  id: number;
  solver: Solver;
  instanceJson: string;
  pace: Pace;
  paused: boolean;
  live: boolean;
  budgetMs: number;
  /** set when several workers search the job */
  group: GroupPlace | undefined;
  /** a group member whose search has nothing left to do: it waits for a restart */
  exhausted: boolean;
  /** running time (pauses excluded), which the budget limits */
  time: ActiveTime;
  lastPost: number;
  timer: ReturnType<typeof setTimeout> | undefined;
  /** a yield through the channel is pending */
  yielding: boolean;
  finished: boolean;
}

let job: Job | undefined;

// Zero-delay yields: a message to ourselves runs after the messages already queued (controls).
const channel = new MessageChannel();
channel.port1.onmessage = (): void => {
  const j = job;
  if (!j || !j.yielding) return;
  j.yielding = false;
  tick(j, false);
};

/** Running time of the job: wall time while not paused, plus single steps. */
function elapsed(j: Job): number {
  return j.time.elapsed(performance.now());
}

function progressOf(j: Job, p: Progress): Progress {
  // The UI shows the job's running time (pauses excluded), which is what the budget limits.
  return { ...p, elapsedMs: elapsed(j) };
}

function snapshotOf(j: Job): Snapshot {
  return j.solver.snapshot() as Snapshot;
}

function schedule(j: Job): void {
  if (j.finished || j.paused || j.timer !== undefined || j.yielding) return;
  if (j.exhausted) {
    // Nothing to search until a restart arrives; end when the budget is used up.
    j.timer = setTimeout(
      () => {
        j.timer = undefined;
        if (j.exhausted && !j.paused) finish(j, false);
      },
      Math.max(0, j.budgetMs - elapsed(j)),
    );
    return;
  }
  if (j.pace.delayMs > 0) {
    j.timer = setTimeout(() => {
      j.timer = undefined;
      tick(j, false);
    }, j.pace.delayMs);
    return;
  }
  j.yielding = true;
  channel.port2.postMessage(0);
}

function runOnce(j: Job, single: boolean): Progress {
  const t0 = performance.now();
  const p = (
    single || j.pace.units > 0
      ? j.solver.stepUnits(single ? 1 : j.pace.units)
      : j.solver.step(Math.max(1, Math.min(j.pace.sliceMs, j.budgetMs - elapsed(j))))
  ) as Progress;
  j.time.addWhilePaused(performance.now() - t0);
  return p;
}

function tick(j: Job, single: boolean): void {
  if (j.finished || job !== j) return;
  let p: Progress;
  try {
    p = runOnce(j, single);
  } catch (err) {
    if (isCrash(err)) crash(err);
    fail(j, err);
    return;
  }
  if (elapsed(j) >= j.budgetMs || (p.done && j.group === undefined)) {
    finish(j, !p.done);
    return;
  }
  // A group member that ran out of work stays in the group: the next exchange restarts it.
  if (p.done) j.exhausted = true;
  const now = performance.now();
  const decision = shouldPost(now, j.lastPost, j.live, single || p.done);
  if (decision.post) {
    j.lastPost = now;
    const reply: Reply = { type: 'progress', id: j.id, progress: progressOf(j, p), paused: j.paused };
    if (decision.withSnapshot) reply.snapshot = snapshotOf(j);
    post(reply);
  }
  schedule(j);
}

function clearTimers(j: Job): void {
  if (j.timer !== undefined) clearTimeout(j.timer);
  j.timer = undefined;
  j.yielding = false;
}

function fail(j: Job, err: unknown): void {
  j.finished = true;
  clearTimers(j);
  try {
    j.solver.free();
  } catch {
    // already unusable
  }
  if (job === j) job = undefined;
  post({ type: 'error', id: j.id, message: message(err) });
}

function bestVerified(j: Job): { solutionJson: string; verified: Verified } | null {
  const json = j.solver.bestSolutionJson();
  if (json === undefined) return null;
  return { solutionJson: json, verified: verify(j.instanceJson, json) };
}

function finish(j: Job, stopped: boolean): void {
  if (j.finished) return;
  j.finished = true;
  clearTimers(j);
  j.time.pause(performance.now());
  try {
    j.solver.stop();
    const p = progressOf(j, j.solver.progress() as Progress);
    const snapshot = snapshotOf(j);
    const best = bestVerified(j);
    post({
      type: 'finished',
      id: j.id,
      progress: { ...p, done: true },
      snapshot,
      solutionJson: best ? best.solutionJson : null,
      verified: best ? best.verified : null,
      stopped,
      ...(j.group !== undefined ? { counters: j.solver.counters() as Counters } : {}),
    });
  } catch (err) {
    if (isCrash(err)) crash(err);
    post({ type: 'error', id: j.id, message: message(err) });
  } finally {
    try {
      j.solver.free();
    } catch {
      // ignore
    }
    if (job === j) job = undefined;
  }
}

function postPaused(j: Job): void {
  try {
    const p = progressOf(j, j.solver.progress() as Progress);
    post({ type: 'progress', id: j.id, progress: p, paused: true, snapshot: snapshotOf(j) });
    const best = bestVerified(j);
    if (best) post({ type: 'best', id: j.id, ...best });
  } catch (err) {
    if (isCrash(err)) crash(err);
    fail(j, err);
  }
}

function start(req: Extract<Request, { type: 'solve' }>): void {
  if (job) {
    post({ type: 'error', id: req.id, message: `worker is busy with job ${job.id}` });
    return;
  }
  const group: GroupPlace | undefined =
    req.seeds !== undefined && req.seeds.length > 1
      ? { seeds: req.seeds, member: req.member ?? 0, exchangeMs: req.exchangeMs ?? EXCHANGE_INTERVAL_MS }
      : undefined;
  let solver: Solver;
  try {
    const opts = { seed: req.options.seed, timeLimitMs: req.options.timeLimitMs, ...(group ? { group } : {}) };
    solver =
      req.startJson !== undefined
        ? Solver.fromSolution(req.instanceJson, req.startJson, opts)
        : new Solver(req.instanceJson, opts);
  } catch (err) {
    if (isCrash(err)) crash(err);
    post({ type: 'error', id: req.id, message: message(err) });
    return;
  }
  const j: Job = {
    id: req.id,
    solver,
    instanceJson: req.instanceJson,
    pace: req.pace,
    paused: req.paused,
    live: req.live,
    budgetMs: req.options.timeLimitMs,
    group,
    exhausted: false,
    time: new ActiveTime(performance.now(), req.paused),
    lastPost: -Infinity,
    timer: undefined,
    yielding: false,
    finished: false,
  };
  job = j;
  if (j.paused) {
    postPaused(j);
    return;
  }
  // The starting state right away (a warm start shows the solution it continues from).
  try {
    const p = progressOf(j, j.solver.progress() as Progress);
    const reply: Reply = { type: 'progress', id: j.id, progress: p, paused: false };
    if (j.live) reply.snapshot = snapshotOf(j);
    j.lastPost = performance.now();
    post(reply);
  } catch (err) {
    if (isCrash(err)) crash(err);
    fail(j, err);
    return;
  }
  schedule(j);
}

function control(j: Job, action: Extract<Request, { type: 'control' }>['action']): void {
  switch (action) {
    case 'pause':
      if (j.paused) return;
      j.paused = true;
      j.time.pause(performance.now());
      clearTimers(j);
      postPaused(j);
      return;
    case 'resume':
      if (!j.paused) return;
      j.paused = false;
      j.time.resume(performance.now());
      schedule(j);
      return;
    case 'step':
      if (j.paused) tick(j, true);
      return;
    case 'stop':
      finish(j, true);
      return;
  }
}

function handle(req: Request): void {
  switch (req.type) {
    case 'parse':
    case 'verify':
    case 'plan':
    case 'meta':
      answer(req);
      return;
    case 'solve':
      start(req);
      return;
  }
  const j = job;
  if (!j || j.id !== req.id || j.finished) return; // finished meanwhile: the page has the result
  try {
    switch (req.type) {
      case 'control':
        control(j, req.action);
        return;
      case 'report': {
        const p = j.solver.progress() as Progress;
        post({
          type: 'reported',
          id: j.id,
          round: req.round ?? 0,
          summary: { bestSteiner: p.bestSteiner, finished: p.done },
          best: bestVerified(j),
        });
        return;
      }
      case 'restart': {
        const exchangeMs = j.group?.exchangeMs ?? EXCHANGE_INTERVAL_MS;
        try {
          j.solver.adopt(req.startJson, exchangeMs * CROSSOVER_SHARE);
        } catch (err) {
          if (isCrash(err)) throw err;
          return; // the offered start is unusable: keep the current search
        }
        if (j.exhausted) {
          j.exhausted = false;
          clearTimers(j);
          schedule(j);
        }
        return;
      }
      case 'pace':
        j.pace = req.pace;
        return;
      case 'live':
        j.live = req.live;
        if (req.live) {
          const p = progressOf(j, j.solver.progress() as Progress);
          post({ type: 'progress', id: j.id, progress: p, paused: j.paused, snapshot: snapshotOf(j) });
        }
        return;
    }
  } catch (err) {
    if (isCrash(err)) crash(err);
    fail(j, err);
  }
}

// Registered synchronously so no message is lost while the module loads.
self.onmessage = (ev: MessageEvent<Request>): void => {
  ready.then(
    () => handle(ev.data),
    () => {
      const id = 'id' in ev.data ? ev.data.id : -1;
      post({ type: 'error', id, message: 'the WebAssembly module failed to load' });
    },
  );
};
