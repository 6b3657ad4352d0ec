/// <reference lib="webworker" />
// Benchmark worker (see web/src/bench.ts): solves one instance with the wasm Solver until the
// first non-obtuse triangulation (or the time limit) and reports the timings.

import init, { Solver, solverVersion } from './wasm/nonobtuse_wasm.js';
import type { Progress } from './worker/protocol';

declare const self: DedicatedWorkerGlobalScope;

export interface BenchRequest {
  instanceJson: string;
  seed: number;
  timeLimitMs: number;
  /** work per `Solver.step` call, in ms (the native CLI uses 250) */
  sliceMs: number;
}

export interface BenchResult {
  /** the solver's own time to the first non-obtuse state (excludes construction), or null */
  firstFeasibleMs: number | null;
  /** `new Solver(...)`: parsing + initial CDT */
  setupMs: number;
  /** wall time of the step loop until first non-obtuse / done */
  loopMs: number;
  steps: number;
  steiner: number;
  obtuse: number;
}

export type BenchReply =
  | { type: 'ready'; version: string }
  | { type: 'result'; result: BenchResult }
  | { type: 'error'; message: string };

function post(m: BenchReply): void {
  self.postMessage(m);
}

const ready: Promise<void> = init().then(() => post({ type: 'ready', version: solverVersion() }));

function run(req: BenchRequest): BenchResult {
  const t0 = performance.now();
  const solver = new Solver(req.instanceJson, { seed: req.seed, timeLimitMs: req.timeLimitMs });
  const t1 = performance.now();
  try {
    let p: Progress;
    do {
      p = solver.step(req.sliceMs) as Progress;
    } while (p.firstFeasibleMs === null && !p.done);
    const t2 = performance.now();
    return {
      firstFeasibleMs: p.firstFeasibleMs,
      setupMs: t1 - t0,
      loopMs: t2 - t1,
      steps: p.steps,
      steiner: p.steiner,
      obtuse: p.obtuse,
    };
  } finally {
    solver.free();
  }
}

self.onmessage = (ev: MessageEvent<BenchRequest>): void => {
  ready.then(
    () => {
      try {
        post({ type: 'result', result: run(ev.data) });
      } catch (err) {
        post({ type: 'error', message: err instanceof Error ? err.message : String(err) });
      }
    },
    (err: unknown) => post({ type: 'error', message: `cannot load the WebAssembly module: ${String(err)}` }),
  );
};
