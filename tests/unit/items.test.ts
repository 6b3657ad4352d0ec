import { describe, expect, it } from 'vitest';
import { BEST_KNOWN, bestKnown } from '../../web/src/data/best_known';
import { downloadable, elapsedLabel, formatMs, issueAnchor, issueSpan, newItem, scoreOf } from '../../web/src/state/items';
import type { InstanceDrawing, Issue, Report } from '../../web/src/worker/protocol';
import { shouldPost, transferables, SNAPSHOT_INTERVAL_MS, PROGRESS_INTERVAL_MS } from '../../web/src/worker/protocol';

const drawing: InstanceDrawing = {
  uid: 'ortho_10_d2723dcc',
  warnings: [],
  points: new Float64Array([0, 0, 1, 0, 0, 1]),
  boundary: new Uint32Array([0, 1, 2]),
  constraints: new Uint32Array(),
};

const report = (valid: boolean): Report => ({
  instance_uid: 'ortho_10_d2723dcc',
  valid,
  steiner_points: 3,
  triangles: 5,
  obtuse_triangles: 0,
  obtuse: [],
  errors: [],
});

describe('best known data', () => {
  it('has all 150 challenge instances with positive counts', () => {
    expect(Object.keys(BEST_KNOWN)).toHaveLength(150);
    for (const [best, first] of Object.values(BEST_KNOWN)) {
      expect(best).toBeGreaterThan(0);
      expect(best).toBeLessThanOrEqual(first);
    }
    expect(bestKnown('ortho_10_d2723dcc')).toBe(3);
    expect(bestKnown('toString')).toBeUndefined();
  });
});

describe('score', () => {
  it('follows the CG:SHOP formula', () => {
    expect(scoreOf('ortho_10_d2723dcc', 3, 0)).toEqual({ best: 3, ratio: 1, score: 1 });
    const s = scoreOf('ortho_10_d2723dcc', 6, 0);
    expect(s.ratio).toBe(2);
    expect(s.score).toBeCloseTo(0.75);
    expect(scoreOf('ortho_10_d2723dcc', 2, 1).score).toBeCloseTo(0.5 * 0.97);
    expect(scoreOf('unknown_uid', 5, 0)).toEqual({ best: undefined, ratio: undefined, score: undefined });
  });
});

describe('downloadable', () => {
  it('offers only a solution that passed the verifier', () => {
    const it1 = newItem(1, 'f', '{}', drawing);
    expect(downloadable(it1)).toBeUndefined();
    const verified = {
      positions: new Float64Array(),
      edges: new Uint32Array(),
      numInput: 3,
      triangles: new Uint32Array(),
      angles: new Uint8Array(),
      edgeKinds: new Uint8Array(),
    };
    const origin = { kind: 'file', name: 'f' } as const;
    it1.kept = { json: '{}', verified: { ...verified, report: report(false) }, origin };
    expect(downloadable(it1)).toBeUndefined();
    it1.kept = { json: '{"ok":1}', verified: { ...verified, report: report(true) }, origin };
    expect(downloadable(it1)?.json).toBe('{"ok":1}');
  });
});

describe('issue location', () => {
  const positions = new Float64Array([0, 0, 10, 0, 10, 10, 0, 10]);
  const issue = (over: Partial<Issue>): Issue => ({ kind: 'k', message: 'm', points: [], edges: [], at: null, ...over });
  it('prefers the reported location', () => {
    expect(issueAnchor(issue({ at: { x: '1/2', y: '3', approx: [0.5, 3] }, points: [2] }), positions)).toEqual({ x: 0.5, y: 3 });
  });
  it('falls back to the centroid of points and edges, ignoring bad indices', () => {
    expect(issueAnchor(issue({ points: [0, 2, 99] }), positions)).toEqual({ x: 5, y: 5 });
    expect(issueAnchor(issue({ edges: [[1, 2]] }), positions)).toEqual({ x: 10, y: 5 });
    expect(issueAnchor(issue({}), positions)).toBeUndefined();
  });
  it('zoom span covers the issue and is never below the minimum', () => {
    expect(issueSpan(issue({ edges: [[0, 2]] }), positions, 1)).toBeCloseTo(25);
    expect(issueSpan(issue({ points: [1] }), positions, 3)).toBe(3);
  });
});

describe('protocol helpers', () => {
  it('throttles snapshots of live jobs to at most 20 per second', () => {
    expect(SNAPSHOT_INTERVAL_MS).toBeGreaterThanOrEqual(50);
    expect(shouldPost(1000, 990, true, false).post).toBe(false);
    expect(shouldPost(1000, 1000 - SNAPSHOT_INTERVAL_MS, true, false)).toEqual({ post: true, withSnapshot: true });
    expect(shouldPost(1000, 1000 - SNAPSHOT_INTERVAL_MS, false, false).post).toBe(false);
    expect(shouldPost(1000, 1000 - PROGRESS_INTERVAL_MS, false, false)).toEqual({ post: true, withSnapshot: false });
    expect(shouldPost(1000, 999, false, true)).toEqual({ post: true, withSnapshot: true });
  });

  it('lists each snapshot buffer once for transfer', () => {
    const positions = new Float64Array(4);
    const tri = new Uint32Array(3);
    const list = transferables({
      type: 'progress',
      id: 1,
      paused: false,
      progress: { phase: 'construct', steiner: 0, obtuse: 0, bestSteiner: null, elapsedMs: 0, steps: 0, firstFeasibleMs: null, done: false },
      snapshot: { positions, triangles: tri, obtuse: new Uint8Array(1), constrainedEdges: new Uint32Array(2), numInput: 2, changed: tri },
    });
    expect(list).toHaveLength(4);
    expect(list).toContain(positions.buffer);
    expect(transferables({ type: 'ready', version: 'v' })).toEqual([]);
  });

  it('formats durations', () => {
    expect(formatMs(250)).toBe('250 ms');
    expect(formatMs(1500)).toBe('1.5 s');
    expect(formatMs(125_000)).toBe('2 min 5 s');
    expect(elapsedLabel(2400, 8000)).toBe('2.4 / 8.0 s');
    expect(elapsedLabel(61_000, 120_000)).toBe('1 min 1 s / 2 min 0 s');
  });
});
