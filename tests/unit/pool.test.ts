import { describe, expect, it } from 'vitest';
import { SolverPool, WorkerRpc, poolSize } from '../../web/src/worker/pool';
import { PACES, type Reply } from '../../web/src/worker/protocol';
import { FakeWorker, emptySnapshot } from './fake-worker';

const pace = PACES[3]!.pace;
const progress = { phase: 'improve' as const, steiner: 1, obtuse: 0, bestSteiner: 1, elapsedMs: 5, steps: 3, firstFeasibleMs: 1, done: false };
const snapshot = emptySnapshot;
const spec = (id: number) => ({ id, instanceJson: `{"id":${id}}`, options: { seed: 1, timeLimitMs: 100 }, paused: false });

function setup(size: number) {
  FakeWorker.all = [];
  const replies: [number, Reply['type']][] = [];
  const crashes: [number | undefined, string][] = [];
  const pool = new SolverPool(() => new FakeWorker(), size, {
    reply: (id, r) => replies.push([id, r.type]),
    crashed: (id, m) => crashes.push([id, m]),
  }, pace);
  return { pool, replies, crashes };
}

describe('poolSize', () => {
  it('keeps one core for the page, at least one worker', () => {
    expect(poolSize(8)).toBe(7);
    expect(poolSize(2)).toBe(1);
    expect(poolSize(1)).toBe(1);
    expect(poolSize(undefined)).toBe(1);
    expect(poolSize(Number.NaN)).toBe(1);
  });
});

describe('SolverPool', () => {
  it('runs at most one job per worker and starts queued jobs as workers free up', () => {
    const { pool, replies } = setup(2);
    for (const id of [1, 2, 3, 4]) pool.enqueue(spec(id));
    expect(pool.running()).toEqual([1, 2]);
    expect(pool.queued()).toEqual([3, 4]);
    const [w1, w2] = FakeWorker.all;
    expect(w1!.solving()).toEqual([1]);
    expect(w2!.solving()).toEqual([2]);
    w2!.reply({ type: 'progress', id: 2, progress, paused: false });
    expect(pool.queued()).toEqual([3, 4]);
    w2!.reply({ type: 'finished', id: 2, progress, snapshot: snapshot(), solutionJson: null, verified: null, stopped: false });
    expect(w2!.solving()).toEqual([2, 3]);
    expect(pool.running().sort()).toEqual([1, 3]);
    w1!.reply({ type: 'error', id: 1, message: 'bad' });
    expect(w1!.solving()).toEqual([1, 4]);
    expect(pool.queued()).toEqual([]);
    expect(replies).toEqual([
      [2, 'progress'],
      [2, 'finished'],
      [1, 'error'],
    ]);
  });

  it('ignores messages of a job the worker no longer runs', () => {
    const { pool, replies } = setup(1);
    pool.enqueue(spec(1));
    const w = FakeWorker.all[0]!;
    w.reply({ type: 'finished', id: 1, progress, snapshot: snapshot(), solutionJson: null, verified: null, stopped: true });
    w.reply({ type: 'progress', id: 1, progress, paused: false });
    expect(replies).toEqual([[1, 'finished']]);
    expect(pool.running()).toEqual([]);
  });

  it('does not enqueue the same job twice', () => {
    const { pool } = setup(1);
    pool.enqueue(spec(1));
    pool.enqueue(spec(1));
    pool.enqueue(spec(2));
    pool.enqueue(spec(2));
    expect(pool.running()).toEqual([1]);
    expect(pool.queued()).toEqual([2]);
  });

  it('replaces a crashed worker, reports the lost job and goes on with the queue', () => {
    const { pool, crashes } = setup(1);
    pool.enqueue(spec(1));
    pool.enqueue(spec(2));
    const w = FakeWorker.all[0]!;
    w.reply({ type: 'fatal', message: 'worker crashed: unreachable' });
    expect(w.terminated).toBe(true);
    expect(crashes).toEqual([[1, 'worker crashed: unreachable']]);
    expect(FakeWorker.all.length).toBe(2);
    const fresh = FakeWorker.all[1]!;
    expect(fresh.solving()).toEqual([2]);
    fresh.onerror?.({ message: 'boom' });
    expect(crashes[1]).toEqual([2, 'boom']);
    expect(FakeWorker.all.length).toBe(3);
    expect(pool.size).toBe(1);
  });

  it('dequeues a waiting job on stop and sends stop to a running one', () => {
    const { pool } = setup(1);
    pool.enqueue(spec(1));
    pool.enqueue(spec(2));
    expect(pool.stop(2)).toBe('dequeued');
    expect(pool.queued()).toEqual([]);
    expect(pool.stop(1)).toBe('stopping');
    expect(FakeWorker.all[0]!.sent.at(-1)).toEqual({ type: 'control', id: 1, action: 'stop' });
    expect(pool.stop(9)).toBe('unknown');
  });

  it('asks a lone job for its best and passes the verified answer on as a kept best', () => {
    const { pool, replies } = setup(1);
    pool.enqueue(spec(1));
    const w = FakeWorker.all[0]!;
    pool.report(1);
    expect(w.sent.at(-1)).toEqual({ type: 'report', id: 1 });
    const verified = { report: { valid: true }, steiner: 1 } as never;
    w.reply({ type: 'reported', id: 1, round: 0, summary: { bestSteiner: 1, finished: false }, best: { solutionJson: '{}', verified } });
    expect(replies.at(-1)).toEqual([1, 'best']);
    // Nothing verified yet: nothing is passed on.
    const before = replies.length;
    w.reply({ type: 'reported', id: 1, round: 0, summary: { bestSteiner: null, finished: false }, best: null });
    expect(replies.length).toBe(before);
  });
  it('routes controls, pace and live flags to the right worker', () => {
    const { pool } = setup(2);
    pool.setLive(2);
    pool.enqueue(spec(1));
    pool.enqueue(spec(2));
    const [w1, w2] = FakeWorker.all;
    const solve2 = w2!.sent.find((m) => m.type === 'solve');
    expect(solve2 && solve2.type === 'solve' && solve2.live).toBe(true);
    const solve1 = w1!.sent.find((m) => m.type === 'solve');
    expect(solve1 && solve1.type === 'solve' && solve1.live).toBe(false);
    expect(pool.control(1, 'pause')).toBe(true);
    expect(w1!.sent.at(-1)).toEqual({ type: 'control', id: 1, action: 'pause' });
    pool.setLive(1);
    expect(w2!.sent.at(-1)).toEqual({ type: 'live', id: 2, live: false });
    expect(w1!.sent.at(-1)).toEqual({ type: 'live', id: 1, live: true });
    const slow = PACES[0]!.pace;
    pool.setPace(slow);
    expect(w1!.sent.at(-1)).toEqual({ type: 'pace', id: 1, pace: slow });
    expect(w2!.sent.at(-1)).toEqual({ type: 'pace', id: 2, pace: slow });
    expect(pool.control(7, 'resume')).toBe(false);
  });
});

describe('WorkerRpc', () => {
  it('matches replies to requests by id', async () => {
    FakeWorker.all = [];
    const rpc = new WorkerRpc(() => new FakeWorker());
    const w = FakeWorker.all[0]!;
    const a = rpc.request({ type: 'parse', name: 'a', text: '{}' });
    const b = rpc.request({ type: 'verify', instanceJson: '{}', solutionJson: '{}' });
    const [ma, mb] = w.sent;
    expect(ma!.type).toBe('parse');
    w.reply({ type: 'error', id: mb!.id, message: 'nope' });
    w.reply({ type: 'error', id: ma!.id, message: 'first' });
    expect(await b).toEqual({ type: 'error', id: mb!.id, message: 'nope' });
    expect(await a).toEqual({ type: 'error', id: ma!.id, message: 'first' });
  });

  it('fails pending requests when the worker crashes and uses a new worker afterwards', async () => {
    FakeWorker.all = [];
    const crashed: string[] = [];
    const rpc = new WorkerRpc(() => new FakeWorker(), (m) => crashed.push(m));
    const p = rpc.request({ type: 'parse', name: 'a', text: '{}' });
    FakeWorker.all[0]!.reply({ type: 'fatal', message: 'worker crashed: oom' });
    await expect(p).rejects.toThrow('worker crashed: oom');
    expect(crashed).toEqual(['worker crashed: oom']);
    const q = rpc.request({ type: 'parse', name: 'b', text: '{}' });
    const w2 = FakeWorker.all[1]!;
    expect(w2.sent).toHaveLength(1);
    w2.reply({ type: 'error', id: w2.sent[0]!.id, message: 'x' });
    await expect(q).resolves.toMatchObject({ type: 'error', message: 'x' });
  });
});
