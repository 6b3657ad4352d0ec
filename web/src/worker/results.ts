// A portfolio group's result (for pool.ts). Once the primary and every helper have finished,
// the group's best verified solution gets the whole group's run written into its meta by a
// worker's wasm module (`meta` request and reply, see `MetaRequests`), and the page gets one
// `finished` reply (`groupFinished`, pure and unit-tested in tests/unit/results.test.ts).

import type { GroupBest, Slot } from './group';
import type { GroupRun, Reply } from './protocol';

export type Finished = Extract<Reply, { type: 'finished' }>;

/** The group's `finished` reply: the primary's, with the group's best count and its best
 * solution (`json`: that solution with the group's meta; undefined when no meta could be
 * written, so the best's own file is sent; the primary's own result without a group best). */
export function groupFinished(
  primary: Finished,
  best: GroupBest | undefined,
  bestSteiner: number | null,
  json: string | undefined,
): Finished {
  return {
    ...primary,
    progress: { ...primary.progress, bestSteiner },
    solutionJson: json ?? (best ? best.json : primary.solutionJson),
    verified: best ? best.verified : primary.verified,
  };
}

/** `meta` requests in flight, by job id; each is answered once (by its worker's `meta` or
 * `error` reply, or with undefined when that worker is lost). */
export class MetaRequests {
  private readonly waiting = new Map<number, { slot: Slot; emit: (json: string | undefined) => void }>();

  /** Asks `slot`'s worker to write `run` into `solutionJson`'s meta; `emit` gets the result. */
  request(slot: Slot, id: number, solutionJson: string, run: GroupRun, emit: (json: string | undefined) => void): void {
    this.waiting.set(id, { slot, emit });
    slot.worker.postMessage({ type: 'meta', id, solutionJson, run });
  }

  /** Takes the answer to a `meta` request (also when the worker has moved on to another
   * job); false if `reply` is not one. */
  onReply(slot: Slot, reply: Reply): boolean {
    if (reply.type !== 'meta' && reply.type !== 'error') return false;
    const m = this.waiting.get(reply.id);
    if (!m || m.slot !== slot || (reply.type === 'error' && slot.jobId === reply.id)) return false;
    this.waiting.delete(reply.id);
    // A meta that cannot be written (e.g. a foreign start's) leaves the member's own meta.
    m.emit(reply.type === 'meta' ? reply.solutionJson : undefined);
    return true;
  }

  /** The worker of `slot` is gone: its requests are answered with undefined. */
  drop(slot: Slot): void {
    for (const [id, m] of this.waiting) {
      if (m.slot !== slot) continue;
      this.waiting.delete(id);
      m.emit(undefined);
    }
  }

  clear(): void {
    this.waiting.clear();
  }
}
