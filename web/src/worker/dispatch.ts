// Who works on what (for pool.ts): the pool's size, how idle workers are shared out among the
// jobs that start, which helper leaves a group to make room for a queued job, and the request
// that starts a job on a worker. Pure, and
// unit-tested in tests/unit/dispatch.test.ts.

import type { Group, Slot } from './group';
import type { JobSpec } from './pool';
import type { Pace, Request } from './protocol';

/** Default pool size: one worker per core, minus one for the page, at least one. */
export function poolSize(hardwareConcurrency: number | undefined): number {
  const n = Math.floor(hardwareConcurrency ?? 2);
  return Math.max(1, (Number.isFinite(n) ? n : 2) - 1);
}

/** Workers for each of `jobs` starting jobs (`jobs` <= `idle`): one each and, with the
 * portfolio, the spare idle workers shared out evenly, the earlier jobs first. */
export function workersPerJob(idle: number, jobs: number, portfolio: boolean): number[] {
  const spare = portfolio ? idle - jobs : 0;
  return Array.from({ length: jobs }, (_, k) => 1 + Math.floor(spare / jobs) + (k < spare % jobs ? 1 : 0));
}

/** The helper to stop for a queued job: one not already leaving, of the live group with the
 * most members (the earliest of equals). */
export function helperToFree(groups: Iterable<Group>): { group: Group; helper: Slot } | undefined {
  const canGive = (g: Group): Slot | undefined => (g.dead ? undefined : g.members.find((m) => m !== g.primary && !m.leaving));
  const live = [...groups].filter((g) => canGive(g) !== undefined);
  live.sort((a, b) => b.members.length - a.members.length);
  const group = live[0];
  const helper = group && canGive(group);
  return group && helper ? { group, helper } : undefined;
}

/** The `solve` request that starts `spec` on a worker with `seed`; `group`: the job's
 * portfolio group and this worker's place in it (jobs searched by several workers). */
export function solveRequest(
  spec: JobSpec,
  seed: number,
  pace: Pace,
  live: boolean,
  group: { seeds: number[]; member: number; exchangeMs: number } | undefined,
): Request {
  return {
    type: 'solve',
    id: spec.id,
    instanceJson: spec.instanceJson,
    options: { ...spec.options, seed },
    pace,
    paused: spec.paused,
    live,
    ...(spec.startJson !== undefined ? { startJson: spec.startJson } : {}),
    ...(group ?? {}),
  };
}
