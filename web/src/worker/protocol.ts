// Typed messages between the page and the workers. Page -> worker: `Request`; worker -> page:
// `Reply`. Every request carries an `id`; replies name the id they answer. Solving jobs are
// long-lived: the page sends `solve`, then `control` messages with the same id.

/** Drawing data of an instance, as produced by the wasm `parseInstance`. */
export interface InstanceDrawing {
  uid: string;
  warnings: string[];
  /** x0, y0, x1, y1, ... (floats, for drawing only) */
  points: Float64Array;
  boundary: Uint32Array;
  /** pairs of point indices */
  constraints: Uint32Array;
}

export type Phase = 'construct' | 'improve' | 'done';

/** A search's progress (the wasm `Solver`'s; `steps` count all of a member's restarts). */
export interface Progress {
  phase: Phase;
  steiner: number;
  obtuse: number;
  bestSteiner: number | null;
  elapsedMs: number;
  steps: number;
  firstFeasibleMs: number | null;
  done: boolean;
}

/** A solver snapshot, typed arrays transferred (delaunator-style layout). */
export interface Snapshot {
  /** x, y per vertex id (NaN for dead ids) */
  positions: Float64Array;
  /** 3 vertex ids per region triangle */
  triangles: Uint32Array;
  /** per triangle: 0 = not obtuse, else obtuse corner + 1 */
  obtuse: Uint8Array;
  /** pairs of vertex ids */
  constrainedEdges: Uint32Array;
  numInput: number;
  /** vertices touched by the last step */
  changed: Uint32Array;
}

export interface Location {
  x: string;
  y: string;
  approx: [number, number];
}

export interface Issue {
  kind: string;
  message: string;
  points: number[];
  edges: [number, number][];
  at: Location | null;
}

/** The exact verifier's report (snake_case as in the Rust crate). */
export interface Report {
  instance_uid: string;
  valid: boolean;
  steiner_points: number;
  triangles: number;
  obtuse_triangles: number;
  obtuse: [number, number, number][];
  errors: Issue[];
}

/** A checked solution with its drawing data. */
export interface Verified {
  report: Report;
  /** input points then Steiner points */
  positions: Float64Array;
  /** pairs of indices into positions */
  edges: Uint32Array;
  numInput: number;
  /** a valid solution's triangles, 3 CCW indices into positions each (empty when invalid) */
  triangles: Uint32Array;
  /** per triangle corner: exact angle class (ANGLE_ACUTE / ANGLE_RIGHT / ANGLE_OBTUSE) */
  angles: Uint8Array;
  /** per triangle edge k = (corner k, corner k+1): EDGE_INTERIOR / EDGE_BOUNDARY / EDGE_CONSTRAINT */
  edgeKinds: Uint8Array;
}

export const ANGLE_ACUTE = 0;
export const ANGLE_RIGHT = 1;
export const ANGLE_OBTUSE = 2;
export const EDGE_INTERIOR = 0;
export const EDGE_BOUNDARY = 1;
export const EDGE_CONSTRAINT = 2;

export interface SolveOptions {
  seed: number;
  timeLimitMs: number;
}

/** How the worker paces the search: `units > 0` runs that many deterministic units per tick,
 * else `sliceMs` of work per tick; `delayMs` pauses between ticks (for watching). */
export interface Pace {
  sliceMs: number;
  units: number;
  delayMs: number;
}

export type Control = 'pause' | 'resume' | 'step' | 'stop';

/** A portfolio member's place in its group (see the wasm `Solver` options). */
export interface GroupPlace {
  /** every member's seed, in member order */
  seeds: number[];
  /** this member's index in `seeds` */
  member: number;
  /** wall-clock period of the pool's exchanges (recorded in meta; a quarter of it may go to a crossover) */
  exchangeMs: number;
}

/** What the exchange plan needs of a member (Rust `portfolio::ReportSummary`). */
export interface MemberSummary {
  bestSteiner: number | null;
  finished: boolean;
}

/** The plan for one member (Rust `portfolio::Plan`). */
export type ExchangeAction = { kind: 'continue' } | { kind: 'adopt'; from: number };

/** What the pool knows of a finished group, for the meta of its result (wasm `runMeta`). */
export interface GroupRun {
  steps: number[];
  restarts: number[];
  crossovers: number[];
  rounds: number;
}

/** A member's counters, sent with its result. */
export interface Counters {
  restarts: number;
  crossovers: number;
}

export type Request =
  | { type: 'parse'; id: number; name: string; text: string }
  | { type: 'verify'; id: number; instanceJson: string; solutionJson: string }
  | {
      type: 'solve';
      id: number;
      instanceJson: string;
      options: SolveOptions;
      pace: Pace;
      paused: boolean;
      live: boolean;
      /** warm start: the search continues from this solution (official JSON) */
      startJson?: string | undefined;
      /** the seeds of the job's portfolio group when several workers search it (solution meta) */
      seeds?: number[] | undefined;
      /** this worker's index in `seeds` (default 0) */
      member?: number | undefined;
      /** the group's exchange period in ms (default EXCHANGE_INTERVAL_MS of portfolio.ts) */
      exchangeMs?: number | undefined;
    }
  | { type: 'control'; id: number; action: Control }
  /** portfolio: post the job's state for exchange round `round` (a `reported` reply) */
  | { type: 'report'; id: number; round?: number }
  /** portfolio: continue the job from this better solution (crossover with the member's own
   * best first, then a warm start with a restart seed derived in Rust; rest of the budget) */
  | { type: 'restart'; id: number; startJson: string }
  /** portfolio: the Rust exchange plan for these summaries (a `planned` reply; any worker answers) */
  | { type: 'plan'; id: number; round: number; reports: MemberSummary[] }
  /** portfolio: the group's result with its whole run in meta (a `meta` reply; any worker answers) */
  | { type: 'meta'; id: number; solutionJson: string; run: GroupRun }
  | { type: 'pace'; id: number; pace: Pace }
  | { type: 'live'; id: number; live: boolean };

export type Reply =
  | { type: 'ready'; version: string }
  | { type: 'fatal'; message: string }
  | { type: 'parsed'; id: number; instance: InstanceDrawing }
  | { type: 'verified'; id: number; verified: Verified }
  | { type: 'error'; id: number; message: string }
  | { type: 'progress'; id: number; progress: Progress; paused: boolean; snapshot?: Snapshot }
  | {
      type: 'finished';
      id: number;
      progress: Progress;
      snapshot: Snapshot;
      /** the best solution (official JSON) and its exact verification, if any */
      solutionJson: string | null;
      verified: Verified | null;
      stopped: boolean;
      /** portfolio members: restarts and crossovers of the whole search */
      counters?: Counters | undefined;
    }
  | {
      type: 'best';
      id: number;
      solutionJson: string;
      verified: Verified;
    }
  | {
      type: 'reported';
      id: number;
      round: number;
      summary: MemberSummary;
      /** the member's best (non-obtuse if summary.bestSteiner is set), verified */
      best: { solutionJson: string; verified: Verified } | null;
    }
  | { type: 'planned'; id: number; round: number; actions: ExchangeAction[] }
  | { type: 'meta'; id: number; solutionJson: string };

/** Transferable buffers of a reply (so typed arrays move instead of being copied). */
export function transferables(reply: Reply): ArrayBuffer[] {
  const out: ArrayBuffer[] = [];
  const add = (a: ArrayBufferView | undefined): void => {
    if (a && a.buffer instanceof ArrayBuffer && !out.includes(a.buffer)) out.push(a.buffer);
  };
  const addSnap = (s: Snapshot | undefined): void => {
    if (!s) return;
    add(s.positions);
    add(s.triangles);
    add(s.obtuse);
    add(s.constrainedEdges);
    add(s.changed);
  };
  const addVer = (v: Verified | null | undefined): void => {
    if (!v) return;
    add(v.positions);
    add(v.edges);
    add(v.triangles);
    add(v.angles);
    add(v.edgeKinds);
  };
  switch (reply.type) {
    case 'parsed':
      add(reply.instance.points);
      add(reply.instance.boundary);
      add(reply.instance.constraints);
      break;
    case 'verified':
      addVer(reply.verified);
      break;
    case 'progress':
      addSnap(reply.snapshot);
      break;
    case 'finished':
      addSnap(reply.snapshot);
      addVer(reply.verified);
      break;
    case 'best':
      addVer(reply.verified);
      break;
    case 'reported':
      addVer(reply.best?.verified);
      break;
    default:
      break;
  }
  return out;
}

/** Speed presets of the UI, slowest first. */
export const PACES: readonly { label: string; pace: Pace }[] = [
  { label: 'slow (1 move / 0.4 s)', pace: { sliceMs: 0, units: 1, delayMs: 400 } },
  { label: 'watch (1 move / 0.1 s)', pace: { sliceMs: 0, units: 1, delayMs: 100 } },
  { label: 'brisk (10 moves / tick)', pace: { sliceMs: 0, units: 10, delayMs: 30 } },
  { label: 'fast (16 ms slices)', pace: { sliceMs: 16, units: 0, delayMs: 0 } },
  { label: 'max (60 ms slices)', pace: { sliceMs: 60, units: 0, delayMs: 0 } },
];

/** The app's default speed: "fast". */
export const DEFAULT_PACE_INDEX = 3;
export const DEFAULT_PACE: Pace = PACES[DEFAULT_PACE_INDEX]!.pace;

/** Minimum interval between two snapshots posted by a live job (≤ 20 per second). */
export const SNAPSHOT_INTERVAL_MS = 50;
/** Minimum interval between progress messages of a job nobody is watching. */
export const PROGRESS_INTERVAL_MS = 200;

/** Throttle decision for the worker loop, pure so it can be unit-tested. */
export function shouldPost(
  now: number,
  lastPost: number,
  live: boolean,
  force: boolean,
): { post: boolean; withSnapshot: boolean } {
  if (force) return { post: true, withSnapshot: true };
  const interval = live ? SNAPSHOT_INTERVAL_MS : PROGRESS_INTERVAL_MS;
  if (now - lastPost >= interval) return { post: true, withSnapshot: live };
  return { post: false, withSnapshot: false };
}
