/// <reference lib="webworker" />
// The only place where the wasm module runs: instance parsing, exact verification and the
// search loop. One solving job at a time per worker (the pool guarantees it); parse/verify
// requests are answered between ticks.

import init, { Solver, parseInstance, solverVersion, verifyAndDraw } from '../wasm/nonobtuse_wasm.js';
import {
  type InstanceDrawing,
  type Pace,
  type Progress,
  type Reply,
  type Request,
  type Snapshot,
  type Verified,
  shouldPost,
  transferables,
} from './protocol';
import { restartSeed, withGroupMeta } from './portfolio';

declare const self: DedicatedWorkerGlobalScope;

function post(reply: Reply): void {
  self.postMessage(reply, transferables(reply));
}

function message(err: unknown): string {
  if (err instanceof Error) return err.message;
  return String(err);
}

/** A wasm trap (panic, out of memory) leaves the module unusable: report and end the worker. */
function isCrash(err: unknown): boolean {
  return err instanceof WebAssembly.RuntimeError;
}

function crash(err: unknown): never {
  post({ type: 'fatal', message: `worker crashed: ${message(err)}` });
  self.close();
  throw err;
}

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
  seed: number;
  /** seeds of the portfolio group (recorded in the solution meta), undefined when alone */
  seeds: number[] | undefined;
  /** warm restarts so far (each gets a fresh seed, see restartSeed) */
  restarts: number;
  /** running time before the current run (pauses excluded) */
  activeMs: number;
  /** start of the current run, undefined while paused */
  runningSince: number | undefined;
  lastPost: number;
  timer: ReturnType<typeof setTimeout> | undefined;
  finished: boolean;
}

let job: Job | undefined;

function verify(instanceJson: string, solutionJson: string): Verified {
  return verifyAndDraw(instanceJson, solutionJson) as Verified;
}

/** Running time of the job: wall time while not paused, plus single steps. */
function elapsed(j: Job): number {
  return j.activeMs + (j.runningSince === undefined ? 0 : performance.now() - j.runningSince);
}

function progressOf(j: Job, p: Progress): Progress {
  // The UI shows the job's running time (pauses excluded), which is what the budget limits.
  return { ...p, elapsedMs: elapsed(j) };
}

function snapshotOf(j: Job): Snapshot {
  return j.solver.snapshot() as Snapshot;
}

function schedule(j: Job): void {
  if (j.finished || j.paused || j.timer !== undefined) return;
  j.timer = setTimeout(() => {
    j.timer = undefined;
    tick(j, false);
  }, j.pace.delayMs);
}

function runOnce(j: Job, single: boolean): Progress {
  const t0 = performance.now();
  const p = (
    single || j.pace.units > 0
      ? j.solver.stepUnits(single ? 1 : j.pace.units)
      : j.solver.step(Math.max(1, Math.min(j.pace.sliceMs, j.budgetMs - elapsed(j))))
  ) as Progress;
  if (j.runningSince === undefined) j.activeMs += performance.now() - t0;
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
  if (p.done || elapsed(j) >= j.budgetMs) {
    finish(j, !p.done);
    return;
  }
  const now = performance.now();
  const decision = shouldPost(now, j.lastPost, j.live, single);
  if (decision.post) {
    j.lastPost = now;
    const reply: Reply = { type: 'progress', id: j.id, progress: progressOf(j, p), paused: j.paused };
    if (decision.withSnapshot) reply.snapshot = snapshotOf(j);
    post(reply);
  }
  schedule(j);
}

function fail(j: Job, err: unknown): void {
  j.finished = true;
  if (j.timer !== undefined) clearTimeout(j.timer);
  try {
    j.solver.free();
  } catch {
    // already unusable
  }
  if (job === j) job = undefined;
  post({ type: 'error', id: j.id, message: message(err) });
}

function bestVerified(j: Job): { json: string; verified: Verified } | null {
  const raw = j.solver.bestSolutionJson();
  if (raw === undefined) return null;
  const json = j.seeds !== undefined && j.seeds.length > 1 ? withGroupMeta(raw, j.seeds) : raw;
  return { json, verified: verify(j.instanceJson, json) };
}

function finish(j: Job, stopped: boolean): void {
  if (j.finished) return;
  j.finished = true;
  if (j.timer !== undefined) clearTimeout(j.timer);
  if (j.runningSince !== undefined) j.activeMs += performance.now() - j.runningSince;
  j.runningSince = undefined;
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
      solutionJson: best ? best.json : null,
      verified: best ? best.verified : null,
      stopped,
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
    if (best) post({ type: 'best', id: j.id, solutionJson: best.json, verified: best.verified });
  } catch (err) {
    if (isCrash(err)) crash(err);
    fail(j, err);
  }
}

function handle(req: Request): void {
  switch (req.type) {
    case 'parse': {
      try {
        const instance = parseInstance(req.text) as InstanceDrawing;
        post({ type: 'parsed', id: req.id, instance });
      } catch (err) {
        if (isCrash(err)) crash(err);
        post({ type: 'error', id: req.id, message: message(err) });
      }
      return;
    }
    case 'verify': {
      try {
        post({ type: 'verified', id: req.id, verified: verify(req.instanceJson, req.solutionJson) });
      } catch (err) {
        if (isCrash(err)) crash(err);
        post({ type: 'error', id: req.id, message: message(err) });
      }
      return;
    }
    case 'solve': {
      if (job) {
        post({ type: 'error', id: req.id, message: `worker is busy with job ${job.id}` });
        return;
      }
      let solver: Solver;
      try {
        const opts = { seed: req.options.seed, timeLimitMs: req.options.timeLimitMs };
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
        seed: req.options.seed,
        seeds: req.seeds,
        restarts: 0,
        activeMs: 0,
        runningSince: req.paused ? undefined : performance.now(),
        lastPost: -Infinity,
        timer: undefined,
        finished: false,
      };
      job = j;
      if (j.paused) {
        postPaused(j);
      } else {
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
      return;
    }
    case 'control': {
      const j = job;
      if (!j || j.id !== req.id) return; // finished meanwhile: the page already has the result
      switch (req.action) {
        case 'pause':
          if (!j.paused) {
            j.paused = true;
            if (j.runningSince !== undefined) j.activeMs += performance.now() - j.runningSince;
            j.runningSince = undefined;
            if (j.timer !== undefined) clearTimeout(j.timer);
            j.timer = undefined;
            postPaused(j);
          }
          return;
        case 'resume':
          if (j.paused) {
            j.paused = false;
            j.runningSince = performance.now();
            schedule(j);
          }
          return;
        case 'step':
          if (j.paused) tick(j, true);
          return;
        case 'stop':
          finish(j, true);
          return;
      }
      return;
    }
    case 'report': {
      const j = job;
      if (!j || j.id !== req.id || j.finished) return;
      try {
        const best = bestVerified(j);
        if (best) post({ type: 'best', id: j.id, solutionJson: best.json, verified: best.verified });
      } catch (err) {
        if (isCrash(err)) crash(err);
        fail(j, err);
      }
      return;
    }
    case 'restart': {
      const j = job;
      if (!j || j.id !== req.id || j.finished) return;
      let next: Solver;
      try {
        const timeLimitMs = Math.max(1, j.budgetMs - elapsed(j));
        const seed = restartSeed(j.seed, j.restarts + 1);
        next = Solver.fromSolution(j.instanceJson, req.startJson, { seed, timeLimitMs });
      } catch (err) {
        if (isCrash(err)) crash(err);
        return; // the offered start is unusable: keep the current search
      }
      try {
        j.solver.free();
      } catch {
        // ignore
      }
      j.solver = next;
      j.restarts += 1;
      return;
    }
    case 'pace': {
      if (job && job.id === req.id) job.pace = req.pace;
      return;
    }
    case 'live': {
      const j = job;
      if (j && j.id === req.id) {
        j.live = req.live;
        if (req.live) {
          try {
            const p = progressOf(j, j.solver.progress() as Progress);
            post({ type: 'progress', id: j.id, progress: p, paused: j.paused, snapshot: snapshotOf(j) });
          } catch (err) {
            if (isCrash(err)) crash(err);
          }
        }
      }
      return;
    }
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
