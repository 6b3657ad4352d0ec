// Portfolio group bookkeeping for the pool (pool.ts): a job searched by several workers, its
// exchange rounds and its result. Pure functions on the group; the pool posts what they return.
// The policy itself is Rust's (`planned` replies come from a worker's wasm `planExchange`).

import { type BestSummary, compareBest, isNonObtuse, planSummary, summarize } from './portfolio';
import type { GroupRun, Reply, Request, Verified } from './protocol';
import type { WorkerLike } from './pool';

export interface Slot {
  worker: WorkerLike;
  jobId: number | undefined;
  /** the portfolio group of the job (jobs with helpers only) */
  group?: Group | undefined;
  /** the member's index in its group's seeds */
  member?: number | undefined;
  /** a helper asked to stop to make room for a queued job */
  leaving?: boolean;
}

export interface GroupBest {
  json: string;
  verified: Verified;
  summary: BestSummary;
}

export type Reported = Extract<Reply, { type: 'reported' }>;

/** A job searched by several workers (portfolio): the first member streams the job's
 * progress; every member's best solution counts. */
export interface Group {
  id: number;
  seeds: number[];
  members: Slot[];
  primary: Slot;
  /** the current exchange round, its reports so far, and the members it was planned for */
  round: number;
  reports: Map<Slot, Reported>;
  planned: Slot[] | undefined;
  /** rounds whose plan was applied */
  rounds: number;
  /** per member index: steps and counters from its `finished` reply */
  results: ({ steps: number; restarts: number; crossovers: number } | undefined)[];
  best: GroupBest | undefined;
  /** the primary's `finished` reply, kept until every member has finished */
  final: Extract<Reply, { type: 'finished' }> | undefined;
  /** the job failed or was lost: later replies of the members are dropped */
  dead: boolean;
}

export function newGroup(id: number, seeds: number[], members: Slot[]): Group {
  return {
    id,
    seeds,
    members,
    primary: members[0]!,
    round: 0,
    reports: new Map(),
    planned: undefined,
    rounds: 0,
    results: [],
    best: undefined,
    final: undefined,
    dead: false,
  };
}

/** Takes a member's verified best as the group's best if it is better; true if it was. */
export function offer(g: Group, json: string | null, verified: Verified | null): boolean {
  if (json === null || !verified) return false;
  const summary = summarize(verified.report);
  if (g.best && compareBest(summary, g.best.summary) >= 0) return false;
  g.best = { json, verified, summary };
  return true;
}

/** The best count to show: the group's non-obtuse best if it beats the primary's own. */
export function shownBestSteiner(g: Group, own: number | null): number | null {
  const b = g.best && isNonObtuse(g.best.summary) ? g.best.summary.steiner : null;
  return b !== null && (own === null || b < own) ? b : own;
}

/** Starts round `g.round + 1`: the `report` requests to send, per member. */
export function startRound(g: Group): [Slot, Request][] {
  const active = g.members.filter((m) => !m.leaving);
  if (g.dead || active.length < 2) return [];
  g.round += 1;
  g.reports.clear();
  g.planned = undefined;
  return active.map((m) => [m, { type: 'report', id: g.id, round: g.round }]);
}

/** Records a member's report; once every active member has reported this round, the `plan`
 * request for the primary's worker. */
export function onReported(g: Group, slot: Slot, reply: Reported): Request | undefined {
  if (reply.round !== g.round || g.planned) return undefined; // an old round's answer
  g.reports.set(slot, reply);
  const active = g.members.filter((m) => !m.leaving);
  if (active.some((m) => !g.reports.has(m))) return undefined;
  g.planned = active;
  const reports = active.map((m) => {
    const r = g.reports.get(m)!;
    return planSummary(r.summary, r.best ? summarize(r.best.verified.report) : undefined);
  });
  return { type: 'plan', id: g.id, round: g.round, reports };
}

/** The `restart` requests of a round's plan (adopters still in the group, sources with a best). */
export function onPlanned(g: Group, reply: Extract<Reply, { type: 'planned' }>): [Slot, Request][] {
  const members = g.planned;
  if (reply.round !== g.round || !members) return [];
  g.planned = [];
  g.rounds += 1;
  const out: [Slot, Request][] = [];
  reply.actions.forEach((a, i) => {
    const to = members[i];
    const from = a.kind === 'adopt' ? g.reports.get(members[a.from]!)?.best : undefined;
    if (!to || !from || to.leaving || !g.members.includes(to)) return;
    out.push([to, { type: 'restart', id: g.id, startJson: from.solutionJson }]);
  });
  return out;
}

/** Records a member's `finished` counts (for the group's meta). */
export function onMemberFinished(g: Group, slot: Slot, reply: Extract<Reply, { type: 'finished' }>): void {
  if (slot.member === undefined) return;
  const c = reply.counters ?? { restarts: 0, crossovers: 0 };
  g.results[slot.member] = { steps: reply.progress.steps, ...c };
}

/** The whole group's run, for the wasm `runMeta` of its result. */
export function groupRun(g: Group): GroupRun {
  const at = (i: number) => g.results[i] ?? { steps: 0, restarts: 0, crossovers: 0 };
  return {
    steps: g.seeds.map((_, i) => at(i).steps),
    restarts: g.seeds.map((_, i) => at(i).restarts),
    crossovers: g.seeds.map((_, i) => at(i).crossovers),
    rounds: g.rounds,
  };
}
