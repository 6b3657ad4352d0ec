/// <reference lib="webworker" />
// The solver worker's side of the protocol that needs no job: posting replies (with their
// transferable buffers), turning errors into replies (a wasm trap ends the worker), and the
// stateless requests any worker answers between slices (parse, verify, plan, meta), all
// through the wasm module.

import { parseInstance, planExchange, runMeta, verifyAndDraw } from '../wasm/nonobtuse_wasm.js';
import { type ExchangeAction, type InstanceDrawing, type Reply, type Request, type Verified, transferables } from './protocol';

declare const self: DedicatedWorkerGlobalScope;

export function post(reply: Reply): void {
  self.postMessage(reply, transferables(reply));
}

export function message(err: unknown): string {
  if (err instanceof Error) return err.message;
  return String(err);
}

/** A wasm trap (panic, out of memory) leaves the module unusable: report and end the worker. */
export function isCrash(err: unknown): boolean {
  return err instanceof WebAssembly.RuntimeError;
}

export function crash(err: unknown): never {
  post({ type: 'fatal', message: `worker crashed: ${message(err)}` });
  self.close();
  throw err;
}

export function verify(instanceJson: string, solutionJson: string): Verified {
  return verifyAndDraw(instanceJson, solutionJson) as Verified;
}

/** Requests any worker answers, busy or not: they need the wasm module, not a job. */
export function answer(req: Extract<Request, { type: 'parse' | 'verify' | 'plan' | 'meta' }>): void {
  try {
    switch (req.type) {
      case 'parse':
        post({ type: 'parsed', id: req.id, instance: parseInstance(req.text) as InstanceDrawing });
        return;
      case 'verify':
        post({ type: 'verified', id: req.id, verified: verify(req.instanceJson, req.solutionJson) });
        return;
      case 'plan':
        post({ type: 'planned', id: req.id, round: req.round, actions: planExchange(req.reports) as ExchangeAction[] });
        return;
      case 'meta':
        post({ type: 'meta', id: req.id, solutionJson: runMeta(req.solutionJson, req.run) });
        return;
    }
  } catch (err) {
    if (isCrash(err)) crash(err);
    post({ type: 'error', id: req.id, message: message(err) });
  }
}
