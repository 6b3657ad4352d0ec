// Benchmark page (web/bench.html), not part of the app's UI:
// - `window.benchSolve` runs the bare wasm Solver in a dedicated Web Worker (bench.worker.ts)
//   until the first non-obtuse triangulation (bench/wasm-vs-native.mjs, part 1);
// - `window.benchApp` runs the app's own path: a SolverPool of solver.worker.ts workers at the
//   app's default pace, streaming snapshots as for the viewed job (bench/app-vs-native.mjs).

import type { BenchReply, BenchRequest, BenchResult } from './bench.worker';
import { SolverPool, type WorkerLike } from './worker/pool';
import { DEFAULT_PACE, type Progress, type Reply } from './worker/protocol';

/** What `benchApp` measured of one solve. */
export interface AppResult {
  steps: number;
  steiner: number | null;
  obtuse: number | null;
  valid: boolean;
  firstFeasibleMs: number | null;
  /** wall time from enqueue to the result */
  wallMs: number;
  progressMessages: number;
  snapshots: number;
  /** time from a `pause` control (sent halfway) to the worker's paused reply */
  pauseLatencyMs: number | null;
  meta: Record<string, unknown> | null;
}

declare global {
  interface Window {
    benchReady: Promise<string>;
    benchSolve: (instanceJson: string, options: Omit<BenchRequest, 'instanceJson'>) => Promise<BenchResult>;
    benchApp: (instanceJson: string, options: { seed: number; timeLimitMs: number; workers: number }) => Promise<AppResult>;
  }
}

const log = document.getElementById('log') as HTMLPreElement;
const worker = new Worker(new URL('./bench.worker.ts', import.meta.url), { type: 'module' });
let pending: { resolve: (r: BenchResult) => void; reject: (e: Error) => void } | undefined;
let readyResolve: (version: string) => void = () => {};
let readyReject: (e: Error) => void = () => {};
window.benchReady = new Promise<string>((res, rej) => {
  readyResolve = res;
  readyReject = rej;
});

worker.onmessage = (ev: MessageEvent<BenchReply>): void => {
  const m = ev.data;
  if (m.type === 'ready') {
    log.textContent = `ready: ${m.version}`;
    readyResolve(m.version);
    return;
  }
  const p = pending;
  pending = undefined;
  if (m.type === 'error') {
    log.textContent = `error: ${m.message}`;
    readyReject(new Error(m.message));
    p?.reject(new Error(m.message));
    return;
  }
  log.textContent = JSON.stringify(m.result);
  p?.resolve(m.result);
};
worker.onerror = (ev: ErrorEvent): void => {
  const e = new Error(`bench worker failed: ${ev.message}`);
  readyReject(e);
  pending?.reject(e);
  pending = undefined;
};

window.benchSolve = (instanceJson, options) =>
  new Promise<BenchResult>((resolve, reject) => {
    if (pending) {
      reject(new Error('benchSolve: one instance at a time'));
      return;
    }
    pending = { resolve, reject };
    const req: BenchRequest = { instanceJson, ...options };
    worker.postMessage(req);
  });

let appJob = 1;

window.benchApp = (instanceJson, { seed, timeLimitMs, workers }) =>
  new Promise<AppResult>((resolve, reject) => {
    const id = appJob++;
    const makeWorker = (): WorkerLike =>
      new Worker(new URL('./worker/solver.worker.ts', import.meta.url), { type: 'module' }) as unknown as WorkerLike;
    let progressMessages = 0;
    let snapshots = 0;
    let pausedAt: number | undefined;
    let pauseLatencyMs: number | null = null;
    let last: Progress | undefined;
    const t0 = performance.now();
    const pool = new SolverPool(
      makeWorker,
      workers,
      {
        reply: (_, r: Reply) => {
          if (r.type === 'progress') {
            progressMessages++;
            if (r.snapshot) snapshots++;
            last = r.progress;
            if (r.paused && pausedAt !== undefined && pauseLatencyMs === null) {
              pauseLatencyMs = performance.now() - pausedAt;
              pool.control(id, 'resume');
            }
          } else if (r.type === 'finished') {
            const rep = r.verified?.report;
            const meta = r.solutionJson ? (JSON.parse(r.solutionJson).meta as Record<string, unknown>) : null;
            pool.dispose();
            resolve({
              steps: typeof meta?.steps === 'number' ? meta.steps : r.progress.steps,
              steiner: rep ? rep.steiner_points : null,
              obtuse: rep ? rep.obtuse_triangles : null,
              valid: rep?.valid ?? false,
              firstFeasibleMs: r.progress.firstFeasibleMs ?? last?.firstFeasibleMs ?? null,
              wallMs: performance.now() - t0,
              progressMessages,
              snapshots,
              pauseLatencyMs,
              meta,
            });
          } else if (r.type === 'error') {
            pool.dispose();
            reject(new Error(r.message));
          }
        },
        crashed: (_, message) => {
          pool.dispose();
          reject(new Error(message));
        },
      },
      DEFAULT_PACE,
      { portfolio: true },
    );
    pool.setLive(id);
    pool.enqueue({ id, instanceJson, options: { seed, timeLimitMs }, paused: false });
    setTimeout(() => {
      pausedAt = performance.now();
      pool.control(id, 'pause');
    }, timeLimitMs / 2);
  });
