import { describe, expect, it } from 'vitest';
import type { GroupBest, Slot } from '../../web/src/worker/group';
import type { WorkerLike } from '../../web/src/worker/pool';
import type { Reply, Request, Verified } from '../../web/src/worker/protocol';
import { type Finished, MetaRequests, groupFinished } from '../../web/src/worker/results';

const progress = { phase: 'done' as const, steiner: 5, obtuse: 0, bestSteiner: 5, elapsedMs: 9, steps: 30, firstFeasibleMs: 1, done: true };
const primary = { type: 'finished', id: 3, progress, snapshot: {} as never, solutionJson: '{"own":1}', verified: { own: true } as never as Verified, stopped: false } satisfies Finished;
const best: GroupBest = { json: '{"best":1}', verified: { best: true } as never as Verified, summary: { valid: true, obtuse: 0, steiner: 4 } as never };

describe('groupFinished', () => {
  it("sends the group's best with its meta and count", () => {
    const r = groupFinished(primary, best, 4, '{"best":1,"meta":{}}');
    expect(r.solutionJson).toBe('{"best":1,"meta":{}}');
    expect(r.verified).toBe(best.verified);
    expect(r.progress).toEqual({ ...progress, bestSteiner: 4 });
    expect(primary.progress.bestSteiner).toBe(5);
  });

  it("falls back to the best's own file without a meta, and to the primary's without a best", () => {
    expect(groupFinished(primary, best, 4, undefined).solutionJson).toBe('{"best":1}');
    const own = groupFinished(primary, undefined, 5, undefined);
    expect(own.solutionJson).toBe('{"own":1}');
    expect(own.verified).toBe(primary.verified);
  });
});

describe('MetaRequests', () => {
  const slot = (jobId: number | undefined): Slot & { sent: Request[] } => {
    const sent: Request[] = [];
    return { worker: { postMessage: (m: Request) => sent.push(m) } as unknown as WorkerLike, jobId, sent };
  };
  const run = { steps: [1, 2], restarts: [0, 1], crossovers: [0, 0], rounds: 1 };

  it('posts the request and answers it once, from its own worker only', () => {
    const m = new MetaRequests();
    const a = slot(undefined);
    const other = slot(undefined);
    const got: (string | undefined)[] = [];
    m.request(a, 7, '{}', run, (j) => got.push(j));
    expect(a.sent).toEqual([{ type: 'meta', id: 7, solutionJson: '{}', run }]);
    const reply: Reply = { type: 'meta', id: 7, solutionJson: '{"meta":1}' };
    expect(m.onReply(other, reply)).toBe(false);
    expect(m.onReply(a, { type: 'progress', id: 7 } as never)).toBe(false);
    expect(m.onReply(a, reply)).toBe(true);
    expect(m.onReply(a, reply)).toBe(false);
    expect(got).toEqual(['{"meta":1}']);
  });

  it("answers undefined on its worker's error or loss, but leaves an error of that worker's own job", () => {
    const m = new MetaRequests();
    const a = slot(undefined);
    const got: (string | undefined)[] = [];
    m.request(a, 7, '{}', run, (j) => got.push(j));
    expect(m.onReply(a, { type: 'error', id: 7, message: 'bad meta' })).toBe(true);
    const busy = slot(8);
    m.request(busy, 8, '{}', run, (j) => got.push(j));
    expect(m.onReply(busy, { type: 'error', id: 8, message: 'job failed' })).toBe(false);
    m.drop(busy);
    m.drop(busy);
    expect(got).toEqual([undefined, undefined]);
  });
});
