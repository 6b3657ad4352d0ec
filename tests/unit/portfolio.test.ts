import { describe, expect, it } from 'vitest';
import {
  type BestSummary,
  bestIndex,
  compareBest,
  groupSeeds,
  planExchange,
  restartSeed,
  withGroupMeta,
} from '../../web/src/worker/portfolio';
import { SolverPool, type WorkerLike } from '../../web/src/worker/pool';
import { PACES, type Reply, type Report, type Request, type Verified } from '../../web/src/worker/protocol';

const ok = (steiner: number): BestSummary => ({ valid: true, steiner, obtuse: 0 });
const obtuse = (steiner: number, obt: number): BestSummary => ({ valid: true, steiner, obtuse: obt });
const invalid = (steiner: number): BestSummary => ({ valid: false, steiner, obtuse: 0 });

describe('compareBest', () => {
  it('prefers fewer Steiner points among non-obtuse solutions', () => {
    expect(compareBest(ok(3), ok(5))).toBeLessThan(0);
    expect(compareBest(ok(5), ok(3))).toBeGreaterThan(0);
    expect(compareBest(ok(4), ok(4))).toBe(0);
  });
  it('puts any non-obtuse solution before an obtuse one, however few its Steiner points', () => {
    expect(compareBest(ok(40), obtuse(1, 1))).toBeLessThan(0);
    expect(compareBest(obtuse(1, 1), ok(40))).toBeGreaterThan(0);
  });
  it('orders obtuse solutions by obtuse triangles, then Steiner points', () => {
    expect(compareBest(obtuse(9, 1), obtuse(2, 2))).toBeLessThan(0);
    expect(compareBest(obtuse(2, 2), obtuse(3, 2))).toBeLessThan(0);
  });
  it('puts invalid solutions last', () => {
    expect(compareBest(obtuse(9, 9), invalid(0))).toBeLessThan(0);
  });
});

describe('planExchange', () => {
  it('restarts the worse searches from the one with fewest Steiner points', () => {
    expect(planExchange([ok(7), ok(4), ok(6)])).toEqual([
      { kind: 'adopt', from: 1 },
      { kind: 'continue' },
      { kind: 'adopt', from: 1 },
    ]);
  });
  it('keeps tied searches going (the first of the tied ones holds the best)', () => {
    expect(bestIndex([ok(4), ok(4)])).toBe(0);
    expect(planExchange([ok(4), ok(4)])).toEqual([{ kind: 'continue' }, { kind: 'continue' }]);
    expect(planExchange([ok(4), ok(4), ok(5)])).toEqual([
      { kind: 'continue' },
      { kind: 'continue' },
      { kind: 'adopt', from: 0 },
    ]);
  });
  it('restarts a still obtuse search from a non-obtuse one even with more Steiner points', () => {
    expect(planExchange([obtuse(2, 1), ok(9)])).toEqual([{ kind: 'adopt', from: 1 }, { kind: 'continue' }]);
  });
  it('shares nothing while every best is obtuse', () => {
    expect(planExchange([obtuse(2, 1), obtuse(5, 3)])).toEqual([{ kind: 'continue' }, { kind: 'continue' }]);
  });
  it('leaves members without a report alone and does not count them', () => {
    expect(planExchange([undefined, ok(5), ok(3)])).toEqual([
      { kind: 'continue' },
      { kind: 'adopt', from: 2 },
      { kind: 'continue' },
    ]);
    expect(planExchange([undefined, undefined])).toEqual([{ kind: 'continue' }, { kind: 'continue' }]);
    expect(bestIndex([undefined])).toBe(-1);
  });
});

describe('restartSeed', () => {
  it('gives each restart of each member its own reproducible 32-bit seed', () => {
    const seen = new Set<number>();
    for (const seed of [0, 1, 2, 7, 2 ** 40 + 3]) {
      for (let k = 1; k <= 200; k++) {
        const s = restartSeed(seed, k);
        expect(Number.isSafeInteger(s) && s >= 0 && s < 2 ** 32).toBe(true);
        expect(restartSeed(seed, k)).toBe(s);
        seen.add(s);
      }
    }
    // Neighbouring members (seed, seed + 1) and restarts never share a seed here.
    expect(seen.size).toBe(5 * 200);
  });
});

describe('groupSeeds and withGroupMeta', () => {
  it('numbers the seeds from the user seed', () => {
    expect(groupSeeds(7, 3)).toEqual([7, 8, 9]);
    expect(groupSeeds(0, 1)).toEqual([0]);
  });
  it('adds jobs and seeds to the meta without touching the coordinates', () => {
    const json =
      '{"content_type":"CG_SHOP_2025_Solution","instance_uid":"t","steiner_points_x":["12345678901234567891/3"],"steiner_points_y":[9007199254740993],"edges":[[0,1]],"meta":{"seed":4,"solver":"nonobtuse"}}';
    const out = withGroupMeta(json, [4, 5]);
    const parsed = JSON.parse(out) as { meta: Record<string, unknown> };
    expect(parsed.meta).toEqual({ jobs: 2, seeds: [4, 5], seed: 4, solver: 'nonobtuse' });
    expect(out).toContain('"steiner_points_x":["12345678901234567891/3"],"steiner_points_y":[9007199254740993]');
    expect(JSON.parse(withGroupMeta('{"edges":[],"meta":{}}', [1, 2])).meta).toEqual({ jobs: 2, seeds: [1, 2] });
    expect(JSON.parse(withGroupMeta('{"edges":[]}', [1, 2])).meta).toEqual({ jobs: 2, seeds: [1, 2] });
  });
});

// --- the pool applying the plan ---------------------------------------------------------------

class FakeWorker implements WorkerLike {
  static all: FakeWorker[] = [];
  sent: Request[] = [];
  onmessage: ((ev: { data: Reply }) => void) | null = null;
  onerror: ((ev: { message?: string }) => void) | null = null;
  constructor() {
    FakeWorker.all.push(this);
  }
  postMessage(msg: Request): void {
    this.sent.push(msg);
  }
  terminate(): void {}
  reply(r: Reply): void {
    this.onmessage?.({ data: r });
  }
  of<T extends Request['type']>(type: T): Extract<Request, { type: T }>[] {
    return this.sent.filter((m): m is Extract<Request, { type: T }> => m.type === type);
  }
}

const progress = { phase: 'improve' as const, steiner: 1, obtuse: 0, bestSteiner: 1, elapsedMs: 5, steps: 3, firstFeasibleMs: 1, done: false };
const snapshot = () => ({
  positions: new Float64Array(),
  triangles: new Uint32Array(),
  obtuse: new Uint8Array(),
  constrainedEdges: new Uint32Array(),
  numInput: 0,
  changed: new Uint32Array(),
});
function verified(steiner: number, obt: number): Verified {
  const report: Report = { instance_uid: 't', valid: true, steiner_points: steiner, triangles: 1, obtuse_triangles: obt, obtuse: [], errors: [] };
  return {
    report,
    positions: new Float64Array(),
    edges: new Uint32Array(),
    numInput: 0,
    triangles: new Uint32Array(),
    angles: new Uint8Array(),
    edgeKinds: new Uint8Array(),
  };
}
const best = (id: number, steiner: number, obt = 0): Reply => ({ type: 'best', id, solutionJson: `S${steiner}/${obt}`, verified: verified(steiner, obt) });
const finished = (id: number, steiner: number | null): Reply => ({
  type: 'finished',
  id,
  progress: { ...progress, done: true, bestSteiner: steiner },
  snapshot: snapshot(),
  solutionJson: steiner === null ? null : `S${steiner}/0`,
  verified: steiner === null ? null : verified(steiner, 0),
  stopped: false,
});
const spec = (id: number, seed = 5) => ({ id, instanceJson: `{"id":${id}}`, options: { seed, timeLimitMs: 100 }, paused: false });

function setup(size: number) {
  FakeWorker.all = [];
  const replies: [number, Reply][] = [];
  const crashes: [number | undefined, string][] = [];
  const pool = new SolverPool(
    () => new FakeWorker(),
    size,
    { reply: (id, r) => replies.push([id, r]), crashed: (id, m) => crashes.push([id, m]) },
    PACES[3]!.pace,
    { portfolio: true, exchangeMs: 0 },
  );
  return { pool, replies, crashes, w: FakeWorker.all };
}

describe('SolverPool portfolio', () => {
  it('spare workers join a single job with the next seeds, all recording the group seeds', () => {
    const { pool, w } = setup(3);
    pool.enqueue(spec(1, 5));
    const solves = w.map((x) => x.of('solve'));
    expect(solves.map((s) => s.length)).toEqual([1, 1, 1]);
    expect(solves.map((s) => s[0]!.options.seed)).toEqual([5, 6, 7]);
    expect(solves.every((s) => JSON.stringify(s[0]!.seeds) === '[5,6,7]')).toBe(true);
    expect(pool.running()).toEqual([1]);
    expect(pool.seedsOf(1)).toEqual([5, 6, 7]);
  });

  it('without spare workers a job runs alone, as before (no group seeds)', () => {
    const { pool, w } = setup(2);
    pool.enqueue(spec(1));
    pool.enqueue(spec(2));
    // the second job takes the helper's place once it has stopped
    expect(w[1]!.of('control').map((c) => c.action)).toEqual(['stop']);
    w[1]!.reply(finished(1, 9));
    const second = w[1]!.of('solve')[1]!;
    expect(second.id).toBe(2);
    expect(second.seeds).toBeUndefined();
    expect(pool.running().sort()).toEqual([1, 2]);
  });

  it('an exchange restarts the worse member from the better one; the best is forwarded once', () => {
    const { pool, replies, w } = setup(2);
    pool.enqueue(spec(1));
    pool.exchange();
    expect(w.map((x) => x.of('report').length)).toEqual([1, 1]);
    w[0]!.reply(best(1, 8));
    w[1]!.reply(best(1, 5));
    expect(w[0]!.of('restart')).toEqual([{ type: 'restart', id: 1, startJson: 'S5/0' }]);
    expect(w[1]!.of('restart')).toEqual([]);
    const forwarded = replies.filter(([, r]) => r.type === 'best').map(([, r]) => (r as { solutionJson: string }).solutionJson);
    expect(forwarded).toEqual(['S8/0', 'S5/0']);
    // a tie in the next round restarts nobody
    w[0]!.reply(best(1, 5));
    w[1]!.reply(best(1, 5));
    expect(w[0]!.of('restart').length + w[1]!.of('restart').length).toBe(1);
  });

  it('a worse best posted before a restart arrived is not planned on (no second restart)', () => {
    const { pool, w } = setup(2);
    pool.enqueue(spec(1));
    w[0]!.reply(best(1, 8));
    w[1]!.reply(best(1, 5));
    expect(w[0]!.of('restart').length).toBe(1);
    w[0]!.reply(best(1, 7)); // answered an earlier report, before restarting from 5
    expect(w[0]!.of('restart').length).toBe(1);
    w[0]!.reply(best(1, 4)); // after the restart, better than the holder
    expect(w[1]!.of('restart')).toEqual([{ type: 'restart', id: 1, startJson: 'S4/0' }]);
    expect(w[0]!.of('restart').length).toBe(1);
  });

  it('an obtuse member adopts a non-obtuse best; obtuse bests are not shared', () => {
    const { pool, w } = setup(2);
    pool.enqueue(spec(1));
    w[0]!.reply(best(1, 2, 1));
    w[1]!.reply(best(1, 3, 2));
    expect(w[0]!.of('restart').length + w[1]!.of('restart').length).toBe(0);
    w[1]!.reply(best(1, 12, 0));
    expect(w[0]!.of('restart')).toEqual([{ type: 'restart', id: 1, startJson: 'S12/0' }]);
  });

  it('the primary streams progress with the group best; the result is the group best once all finished', () => {
    const { pool, replies, w } = setup(2);
    pool.setLive(1);
    pool.enqueue(spec(1));
    expect(w[0]!.of('solve')[0]!.live).toBe(true);
    expect(w[1]!.of('solve')[0]!.live).toBe(false);
    w[1]!.reply(best(1, 3));
    w[1]!.reply({ type: 'progress', id: 1, progress, paused: false });
    w[0]!.reply({ type: 'progress', id: 1, progress: { ...progress, bestSteiner: 6 }, paused: false });
    const prog = replies.filter(([, r]) => r.type === 'progress');
    expect(prog.length).toBe(1);
    expect((prog[0]![1] as { progress: { bestSteiner: number } }).progress.bestSteiner).toBe(3);
    // the primary ends: the helper is stopped, nothing is reported until it has finished
    w[0]!.reply(finished(1, 6));
    expect(w[1]!.of('control').map((c) => c.action)).toEqual(['stop']);
    expect(replies.some(([, r]) => r.type === 'finished')).toBe(false);
    w[1]!.reply(finished(1, 4));
    const fin = replies.filter(([, r]) => r.type === 'finished');
    expect(fin.length).toBe(1);
    const f = fin[0]![1] as Extract<Reply, { type: 'finished' }>;
    expect(f.solutionJson).toBe('S3/0');
    expect(f.verified?.report.steiner_points).toBe(3);
    expect(f.progress.bestSteiner).toBe(3);
    expect(pool.running()).toEqual([]);
  });

  it('controls reach every member; a crashed helper leaves the group without losing the job', () => {
    const { pool, replies, crashes, w } = setup(3);
    pool.enqueue(spec(1));
    pool.control(1, 'pause');
    expect(w.map((x) => x.of('control').map((c) => c.action))).toEqual([['pause'], ['pause'], ['pause']]);
    w[2]!.reply({ type: 'fatal', message: 'boom' });
    expect(crashes).toEqual([[undefined, 'boom']]);
    expect(pool.running()).toEqual([1]);
    pool.stop(1);
    w[0]!.reply(finished(1, 7));
    w[1]!.reply(finished(1, null));
    const f = replies.filter(([, r]) => r.type === 'finished');
    expect(f.length).toBe(1);
    expect((f[0]![1] as { solutionJson: string }).solutionJson).toBe('S7/0');
  });
});
