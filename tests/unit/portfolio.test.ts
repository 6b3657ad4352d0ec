// The browser portfolio is glue: the pool runs rounds, the Rust code (through the real wasm
// module, built by scripts/build-wasm.sh before the unit tests) plans them and writes meta.
import { readFileSync } from 'node:fs';
import { beforeAll, describe, expect, it } from 'vitest';
import init, { Solver, planExchange, runMeta, verifyAndDraw } from '../../web/src/wasm/nonobtuse_wasm.js';
import { type BestSummary, compareBest, groupSeeds, planSummary } from '../../web/src/worker/portfolio';
import { SolverPool } from '../../web/src/worker/pool';
import { type MemberSummary, PACES, type Progress, type Reply, type Request, type Verified } from '../../web/src/worker/protocol';
import { FakeWorker, emptySnapshot } from './fake-worker';

const root = new URL('../../', import.meta.url);
const read = (path: string): string => readFileSync(new URL(path, root), 'utf8');

beforeAll(async () => {
  await init({ module_or_path: readFileSync(new URL('web/src/wasm/nonobtuse_wasm_bg.wasm', root)) });
});

const ok = (steiner: number): BestSummary => ({ valid: true, steiner, obtuse: 0 });
const obtuse = (steiner: number, obt: number): BestSummary => ({ valid: true, steiner, obtuse: obt });
const invalid = (steiner: number): BestSummary => ({ valid: false, steiner, obtuse: 0 });

describe('compareBest (which verified best the page shows)', () => {
  it('prefers fewer Steiner points among non-obtuse solutions', () => {
    expect(compareBest(ok(3), ok(5))).toBeLessThan(0);
    expect(compareBest(ok(5), ok(3))).toBeGreaterThan(0);
    expect(compareBest(ok(4), ok(4))).toBe(0);
  });
  it('puts any non-obtuse solution before an obtuse one, however few its Steiner points', () => {
    expect(compareBest(ok(40), obtuse(1, 1))).toBeLessThan(0);
  });
  it('orders obtuse solutions by obtuse triangles, then Steiner points; invalid ones last', () => {
    expect(compareBest(obtuse(9, 1), obtuse(2, 2))).toBeLessThan(0);
    expect(compareBest(obtuse(2, 2), obtuse(3, 2))).toBeLessThan(0);
    expect(compareBest(obtuse(9, 9), invalid(0))).toBeLessThan(0);
  });
  it('a best the verifier rejects or finds obtuse has nothing to share in the plan', () => {
    const s: MemberSummary = { bestSteiner: 4, finished: false };
    expect(planSummary(s, ok(4))).toEqual(s);
    expect(planSummary(s, obtuse(4, 1))).toEqual({ bestSteiner: null, finished: false });
    expect(planSummary(s, undefined)).toEqual({ bestSteiner: null, finished: false });
  });
  it('numbers the group seeds from the user seed', () => {
    expect(groupSeeds(5, 3)).toEqual([5, 6, 7]);
    expect(groupSeeds(5, 0)).toEqual([5]);
  });
});

describe('planExchange (Rust portfolio::plan through wasm)', () => {
  const r = (bestSteiner: number | null, finished = false): MemberSummary => ({ bestSteiner, finished });
  it('worse and empty members adopt the best; ties continue; a finished member restarts', () => {
    expect(planExchange([r(7), r(4), r(null), r(4)])).toEqual([
      { kind: 'adopt', from: 1 },
      { kind: 'continue' },
      { kind: 'adopt', from: 1 },
      { kind: 'continue' },
    ]);
    expect(planExchange([r(4, true), r(6)])).toEqual([
      { kind: 'adopt', from: 0 },
      { kind: 'adopt', from: 0 },
    ]);
    expect(planExchange([r(null), r(null, true)])).toEqual([{ kind: 'continue' }, { kind: 'continue' }]);
  });
  it('refuses malformed reports with a message', () => {
    expect(() => planExchange([{ bestSteiner: 'x', finished: false }])).toThrow(/exchange reports/);
  });
});

// --- the pool running rounds against workers that answer with the real wasm module -----------

/** Answers the stateless requests with the wasm module, as solver.worker.ts does. */
class AnsweringWorker extends FakeWorker {
  protected override answer(msg: Request): void {
    if (msg.type === 'plan') this.reply({ type: 'planned', id: msg.id, round: msg.round, actions: planExchange(msg.reports) });
    if (msg.type === 'meta') this.reply({ type: 'meta', id: msg.id, solutionJson: runMeta(msg.solutionJson, msg.run) });
  }
}

const progress: Progress = { phase: 'improve', steiner: 1, obtuse: 0, bestSteiner: 1, elapsedMs: 5, steps: 3, firstFeasibleMs: 1, done: false };
const snapshot = emptySnapshot;
function verified(steiner: number, obt: number): Verified {
  return {
    report: { instance_uid: 't', valid: true, steiner_points: steiner, triangles: 1, obtuse_triangles: obt, obtuse: [], errors: [] },
    positions: new Float64Array(),
    edges: new Uint32Array(),
    numInput: 0,
    triangles: new Uint32Array(),
    angles: new Uint8Array(),
    edgeKinds: new Uint8Array(),
  };
}
const reported = (id: number, round: number, steiner: number | null, obt = 0, finished = false): Reply => ({
  type: 'reported',
  id,
  round,
  summary: { bestSteiner: obt === 0 ? steiner : null, finished },
  best: steiner === null ? null : { solutionJson: `S${steiner}/${obt}`, verified: verified(steiner, obt) },
});
const spec = (id: number, instanceJson = `{"id":${id}}`) => ({ id, instanceJson, options: { seed: 5, timeLimitMs: 100 }, paused: false });

function setup(size: number) {
  FakeWorker.all = [];
  const replies: [number, Reply][] = [];
  const pool = new SolverPool(
    () => new AnsweringWorker(),
    size,
    { reply: (id, r) => replies.push([id, r]), crashed: () => {} },
    PACES[3]!.pace,
    { portfolio: true, exchangeMs: 0 },
  );
  return { pool, replies, w: FakeWorker.all };
}

describe('SolverPool portfolio rounds', () => {
  it('spare workers join a job with the next seeds and their member index', () => {
    const { pool, w } = setup(3);
    pool.enqueue(spec(1));
    const solves = w.map((x) => x.of('solve')[0]!);
    expect(solves.map((s) => [s.options.seed, s.member, s.seeds])).toEqual([
      [5, 0, [5, 6, 7]],
      [6, 1, [5, 6, 7]],
      [7, 2, [5, 6, 7]],
    ]);
  });

  it('plans once every member reported, with the Rust plan, and restarts the worse from the best', () => {
    const { pool, replies, w } = setup(3);
    pool.enqueue(spec(1));
    pool.exchange();
    expect(w.map((x) => x.of('report').map((m) => m.round))).toEqual([[1], [1], [1]]);
    w[0]!.reply(reported(1, 1, 8));
    w[1]!.reply(reported(1, 1, 5));
    expect(w[0]!.of('plan')).toEqual([]); // member 2 has not reported yet
    w[2]!.reply(reported(1, 1, 3, 2)); // obtuse: nothing to share, adopts
    expect(w[0]!.of('plan')).toEqual([
      {
        type: 'plan',
        id: 1,
        round: 1,
        reports: [
          { bestSteiner: 8, finished: false },
          { bestSteiner: 5, finished: false },
          { bestSteiner: null, finished: false },
        ],
      },
    ]);
    expect(w.map((x) => x.of('restart').map((m) => m.startJson))).toEqual([['S5/0'], [], ['S5/0']]);
    // the page saw each improvement of the group best once
    const forwarded = replies.filter(([, r]) => r.type === 'best').map(([, r]) => (r as { solutionJson: string }).solutionJson);
    expect(forwarded).toEqual(['S8/0', 'S5/0']);
  });

  it('an answer to an old round is not planned on', () => {
    const { pool, w } = setup(2);
    pool.enqueue(spec(1));
    pool.exchange();
    w[0]!.reply(reported(1, 1, 8));
    pool.exchange(); // round 1 never completed
    w[1]!.reply(reported(1, 1, 5));
    expect(w[0]!.of('plan')).toEqual([]);
    w[0]!.reply(reported(1, 2, 5));
    w[1]!.reply(reported(1, 2, 5, 0, true));
    // member 1's search finished: it restarts from the holder's (member 0's) equal best
    expect(w.map((x) => x.of('restart').map((m) => m.startJson))).toEqual([[], ['S5/0']]);
  });
});

// --- real members: the download of a portfolio replays its run ---------------------------------

describe('portfolio meta from Rust', () => {
  const inst = read('tests/fixtures/instances/cgshop2025_examples_point-set_40_16c501a5.instance.json');

  function member(i: number, seeds: number[]): Solver {
    return new Solver(inst, { seed: seeds[i], timeLimitMs: 20_000, group: { seeds, member: i, exchangeMs: 2_000 } });
  }

  it('the best of a two-member group lists seeds, jobs, budget and all members\' steps', () => {
    const seeds = [3, 4];
    const m = [member(0, seeds), member(1, seeds)];
    let p = m.map((s) => s.progress() as Progress);
    while (p[0]!.bestSteiner === null || p[0]!.steps < 300) p = [m[0]!.stepUnits(50) as Progress, p[1]!];
    // member 1 adopts member 0's best (crossover, then a warm restart with a Rust-derived seed)
    m[1]!.adopt(m[0]!.bestSolutionJson()!, 0);
    p[1] = m[1]!.stepUnits(40) as Progress;
    expect(p[1].steps).toBeGreaterThanOrEqual(40);
    expect(m[1]!.counters()).toMatchObject({ restarts: 1 });

    // the pool collects the members' results and has a worker's wasm module write the meta
    FakeWorker.all = [];
    const replies: Reply[] = [];
    const pool = new SolverPool(() => new AnsweringWorker(), 2, { reply: (_, r) => replies.push(r), crashed: () => {} }, PACES[3]!.pace, {
      portfolio: true,
      exchangeMs: 0,
    });
    pool.enqueue({ id: 7, instanceJson: inst, options: { seed: 3, timeLimitMs: 20_000 }, paused: false });
    const w = FakeWorker.all;
    const fin = (k: number): Reply => {
      const json = m[k]!.bestSolutionJson()!;
      return {
        type: 'finished',
        id: 7,
        progress: { ...(m[k]!.progress() as Progress), done: true },
        snapshot: snapshot(),
        solutionJson: json,
        verified: verifyAndDraw(inst, json) as Verified,
        stopped: false,
        counters: m[k]!.counters() as { restarts: number; crossovers: number },
      };
    };
    w[0]!.reply(fin(0));
    w[1]!.reply(fin(1));
    const result = replies.find((r) => r.type === 'finished') as Extract<Reply, { type: 'finished' }>;
    const meta = JSON.parse(result.solutionJson!).meta;
    expect(meta.seeds).toEqual([3, 4]);
    expect(meta.jobs).toBe(2);
    expect(meta.time_limit_ms).toBe(20_000);
    expect(meta.exchange_ms).toBe(2_000);
    expect(meta.worker_steps).toEqual([p[0]!.steps, p[1].steps]);
    expect(meta.steps).toBe(p[0]!.steps + p[1].steps);
    expect(meta.restarts).toBe(1);
    expect(result.verified!.report.valid).toBe(true);
    m.forEach((s) => s.free());
  });

  it('a job searched alone records what `solve --seed S --steps N` replays', () => {
    const s = new Solver(inst, { seed: 9, timeLimitMs: 5_000 });
    const p = s.stepUnits(250) as Progress;
    const meta = JSON.parse(s.bestSolutionJson()!).meta;
    expect(meta).toMatchObject({ seed: 9, jobs: 1, time_limit_ms: 5_000, steps: p.steps });
    expect(meta.seeds).toBeUndefined();
    s.free();
  });
});
