import { describe, expect, it } from 'vitest';
import { helperToFree, poolSize, solveRequest, workersPerJob } from '../../web/src/worker/dispatch';
import { type Group, type Slot, newGroup } from '../../web/src/worker/group';
import type { WorkerLike } from '../../web/src/worker/pool';
import { PACES } from '../../web/src/worker/protocol';

const slot = (): Slot => ({ worker: {} as WorkerLike, jobId: undefined });

describe('workersPerJob', () => {
  it('gives every job one worker without the portfolio', () => {
    expect(workersPerJob(5, 2, false)).toEqual([1, 1]);
  });

  it('shares the spare workers out evenly, earlier jobs first, and uses them all', () => {
    expect(workersPerJob(7, 3, true)).toEqual([3, 2, 2]);
    expect(workersPerJob(3, 3, true)).toEqual([1, 1, 1]);
    for (let idle = 1; idle <= 9; idle++) {
      for (let jobs = 1; jobs <= idle; jobs++) {
        const n = workersPerJob(idle, jobs, true);
        expect(n.reduce((a, b) => a + b, 0)).toBe(idle);
        expect(Math.max(...n) - Math.min(...n)).toBeLessThanOrEqual(1);
        expect([...n].sort((a, b) => b - a)).toEqual(n);
      }
    }
  });
});

describe('helperToFree', () => {
  const group = (id: number, size: number): Group => newGroup(id, [...Array(size).keys()], Array.from({ length: size }, slot));

  it('takes a helper (never the primary) of the largest live group', () => {
    const small = group(1, 2);
    const large = group(2, 3);
    const free = helperToFree([small, large]);
    expect(free?.group).toBe(large);
    expect(free?.helper).not.toBe(large.primary);
    expect(large.members).toContain(free?.helper);
  });

  it('skips dead groups and helpers already leaving, and finds nothing in a lone primary', () => {
    const dead = group(1, 4);
    dead.dead = true;
    const leaving = group(2, 3);
    for (const m of leaving.members.slice(1)) m.leaving = true;
    const ok = group(3, 2);
    expect(helperToFree([dead, leaving, ok])?.group).toBe(ok);
    expect(helperToFree([dead, leaving])).toBeUndefined();
    expect(helperToFree([group(4, 1)])).toBeUndefined();
  });
});

describe('poolSize and solveRequest', () => {
  it('leaves a core for the page', () => {
    expect(poolSize(8)).toBe(7);
    expect(poolSize(1)).toBe(1);
    expect(poolSize(undefined)).toBe(1);
    expect(poolSize(Number.NaN)).toBe(1);
  });

  it('puts the seed, the warm start and the group place into the request', () => {
    const pace = PACES[0]!.pace;
    const spec = { id: 4, instanceJson: '{}', options: { seed: 1, timeLimitMs: 50 }, paused: true, startJson: '{"s":1}' };
    const alone = solveRequest(spec, 9, pace, false, undefined);
    expect(alone).toEqual({ type: 'solve', id: 4, instanceJson: '{}', options: { seed: 9, timeLimitMs: 50 }, pace, paused: true, live: false, startJson: '{"s":1}' });
    const member = solveRequest({ ...spec, startJson: undefined }, 10, pace, true, { seeds: [9, 10], member: 1, exchangeMs: 2000 });
    expect(member).toMatchObject({ options: { seed: 10 }, live: true, seeds: [9, 10], member: 1, exchangeMs: 2000 });
    expect('startJson' in member).toBe(false);
    expect(spec.options.seed).toBe(1);
  });
});
