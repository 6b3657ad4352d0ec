// Benchmark page (web/bench.html): runs the wasm Solver in a dedicated Web Worker, one
// instance per call, and reports the time to the first non-obtuse triangulation. Driven by
// bench/wasm-vs-native.mjs through `window.benchSolve`; not part of the app's UI.

import type { BenchReply, BenchRequest, BenchResult } from './bench.worker';

declare global {
  interface Window {
    benchReady: Promise<string>;
    benchSolve: (instanceJson: string, options: Omit<BenchRequest, 'instanceJson'>) => Promise<BenchResult>;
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
