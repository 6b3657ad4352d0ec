import { readFileSync } from 'node:fs';
import { beforeAll, describe, expect, it } from 'vitest';
import { describeExample } from '../../web/src/data/gallery';
import { initNames, safeStem, solutionFileName } from '../../web/src/io/names';
import { batchTotals, totalsLabel } from '../../web/src/state/batch';
import { newItem } from '../../web/src/state/items';
import { startRun } from '../../web/src/state/job';
import { MIN_BAR, barScales, cornerClass } from '../../web/src/ui/inspector';
import { dispatch, type ActionTable } from '../../web/src/ui/keys';
import { parseOptions } from '../../web/src/ui/options';
import { plotPath } from '../../web/src/ui/panel';
import { SHORTCUTS } from '../../web/src/ui/shortcuts';
import type { InstanceDrawing } from '../../web/src/worker/protocol';

describe('search options', () => {
  it('accepts a positive budget and a u32 seed', () => {
    expect(parseOptions('8', '1')).toEqual({ ok: true, options: { seed: 1, timeLimitMs: 8000 } });
    expect(parseOptions(' 0.5 ', '4294967295')).toEqual({ ok: true, options: { seed: 4294967295, timeLimitMs: 500 } });
  });
  it('refuses what used to be silently replaced, saying what is wrong', () => {
    const neg = parseOptions('-5', '1');
    expect(neg.ok).toBe(false);
    if (!neg.ok) expect(neg.errors[0]).toMatch(/budget -5 s must be more than 0/);
    const zero = parseOptions('0', '1');
    expect(zero.ok).toBe(false);
    const seed = parseOptions('10', '-3');
    expect(seed.ok).toBe(false);
    if (!seed.ok) expect(seed.errors[0]).toMatch(/seed -3 must be a whole number/);
    expect(parseOptions('', '1.5')).toMatchObject({ ok: false, errors: [expect.stringMatching(/budget/), expect.stringMatching(/seed 1.5/)] });
    expect(parseOptions('1e9', '0').ok).toBe(false);
  });
});

describe('file names from uids', () => {
  beforeAll(() => initNames(readFileSync(new URL('../../web/src/wasm/nonobtuse_wasm_bg.wasm', import.meta.url))));
  const hostile = ['../../evil/x y', '../x', '/abs/x', 'a/b', '', 'x'.repeat(5000), 'tab\there', 'nul\u0000byte', '..', 'CON', 'com1.txt', 'a\\b', 'trailing.'];
  it('keeps every name flat, visible, short and non-empty', () => {
    for (const uid of hostile) {
      const name = solutionFileName(uid);
      expect(name).toMatch(/^[A-Za-z0-9_~-][A-Za-z0-9._~-]*\.solution\.json$/);
      expect(name).not.toContain('/');
      expect(name).not.toContain('..');
      expect(solutionFileName(uid).length).toBeLessThanOrEqual(128);
      expect(safeStem(uid).changed).toBe(true);
      expect(/^(con|prn|aux|nul|com\d|lpt\d)(\.|$)/i.test(name)).toBe(false);
    }
  });
  it('leaves ordinary uids alone and keeps long ones apart', () => {
    expect(safeStem('ortho_10_d2723dcc')).toEqual({ stem: 'ortho_10_d2723dcc', changed: false });
    expect(safeStem(`${'a'.repeat(200)}1`).stem).not.toBe(safeStem(`${'a'.repeat(200)}2`).stem);
  });
  it('agrees with the shared vectors of crates/model when they exist', () => {
    const file = new URL('../fixtures/file-names.json', import.meta.url);
    const { vectors } = JSON.parse(readFileSync(file, 'utf8')) as { vectors: { uid: string; name: string; changed: boolean }[] };
    expect(vectors.length).toBeGreaterThan(10);
    for (const v of vectors) {
      expect(solutionFileName(v.uid)).toBe(v.name);
      expect(safeStem(v.uid).changed).toBe(v.changed);
    }
  });
});

describe('histogram bars', () => {
  it('never hides a small non-empty bin next to a large one', () => {
    const bins = new Array<number>(18).fill(0);
    bins[5] = 3000;
    bins[10] = 24;
    const s = barScales(bins);
    expect(s[5]).toBe(1);
    expect(s[10]).toBeGreaterThanOrEqual(MIN_BAR);
    expect(s[11]).toBe(0);
  });
  it('does not style "not obtuse" corners as obtuse', () => {
    expect(cornerClass('not obtuse').split(' ')).not.toContain('obtuse');
    expect(cornerClass('obtuse')).toBe('obtuse');
  });
});

describe('plot of the count over time', () => {
  const h = [
    { ms: 0, obtuse: 5, steiner: 10, best: null },
    { ms: 500, obtuse: 0, steiner: 20, best: 20 },
    { ms: 1000, obtuse: 0, steiner: 15, best: 15 },
  ];
  it('draws step lines of every state and of the best so far, scaled into the box', () => {
    expect(plotPath(h, 100, 50, false)).toBe('M0.0,50.0H50.0V0.0H100.0V25.0');
    expect(plotPath(h, 100, 50, true)).toBe('M50.0,0.0H100.0V25.0');
    expect(plotPath([...h, { ms: 2000, obtuse: 0, steiner: 30, best: 15 }], 100, 50, true)).toBe('M25.0,25.0H50.0V37.5H100.0V37.5');
    expect(plotPath([], 100, 50, false)).toBe('');
  });
});

describe('batch totals', () => {
  const d = (uid: string): InstanceDrawing => ({ uid, warnings: [], points: new Float64Array(6), boundary: new Uint32Array(), constraints: new Uint32Array() });
  it('sums the kept non-obtuse Steiner counts and estimates the time left', () => {
    const v = (steiner: number, obtuse: number) => ({
      report: { instance_uid: 'x', valid: true, steiner_points: steiner, triangles: 1, obtuse_triangles: obtuse, obtuse: [], errors: [] },
      positions: new Float64Array(),
      edges: new Uint32Array(),
      numInput: 3,
      triangles: new Uint32Array(),
      angles: new Uint8Array(),
      edgeKinds: new Uint8Array(),
    });
    const a = { ...newItem(1, 'a', '{}', d('ortho_10_d2723dcc')), kept: { json: '', verified: v(3, 0), origin: { kind: 'file', name: 'a' } as const } };
    const b = { ...newItem(2, 'b', '{}', d('b')), kept: { json: '', verified: v(7, 2), origin: { kind: 'file', name: 'b' } as const } };
    const c = startRun(newItem(3, 'c', '{}', d('c')), { jobId: 1, seed: 1, budgetMs: 10_000 });
    const e = startRun(newItem(4, 'e', '{}', d('e')), { jobId: 2, seed: 1, budgetMs: 10_000 });
    const t = batchTotals([a, b, c, e], 1);
    expect(t).toMatchObject({ instances: 4, nonObtuse: 1, steiner: 3, queued: 2, etaMs: 20_000 });
    expect(t.score).toBeCloseTo(1 + 0.5 * 0.97 ** 2);
    expect(batchTotals([a, b, c, e], 2).etaMs).toBe(10_000);
    expect(totalsLabel(t)).toMatch(/1\/4 non-obtuse · Σ Steiner 3 · Σ score 1\.\d+ · 0 running, 2 queued, ETA 20\.0 s/);
  });
});

describe('actions and gallery', () => {
  it('every shortcut action has a handler and a modal lets only help/close through', () => {
    const ran: string[] = [];
    const table = Object.fromEntries(SHORTCUTS.map((s) => [s.action, () => ran.push(s.action)])) as unknown as ActionTable;
    expect(dispatch(table, 'step', false)).toBe(true);
    expect(dispatch(table, 'step', true)).toBe(false);
    expect(dispatch(table, 'close', true)).toBe(true);
    expect(ran).toEqual(['step', 'close']);
  });
  it('reads kind and size from example names', () => {
    expect(describeExample('cgshop2025_examples_simple-polygon-exterior-20_150_b988b15c.instance.json')).toEqual({ kind: 'simple-polygon-exterior-20', points: 150 });
  });
});

describe('stored records', () => {
  it('accepts what the page writes and nothing malformed', async () => {
    const { validRecord } = await import('../../web/src/io/store');
    const ok = { uid: 'a', name: 'a.json', instance: new Blob(['{}']), savedAt: 1, kept: { json: '{}', origin: { kind: 'run', run: 1, seed: 1, budgetMs: 1000 } } };
    expect(validRecord(ok)).toBe(true);
    expect(validRecord({ ...ok, kept: undefined })).toBe(true);
    expect(validRecord({ ...ok, kept: { json: 5, origin: ok.kept.origin } })).toBe(false);
    expect(validRecord({ ...ok, kept: { json: '{}', origin: { kind: 'evil' } } })).toBe(false);
    expect(validRecord({ ...ok, uid: 3 })).toBe(false);
    expect(validRecord({ ...ok, instance: '{}' })).toBe(false);
    expect(validRecord(null)).toBe(false);
    const run = { n: 2, jobId: 5, seed: 1, budgetMs: 1000, from: undefined, firstNonObtuseMs: 12, history: [{ ms: 1, obtuse: 2, steiner: 3, best: null }] };
    expect(validRecord({ ...ok, runs: 2, run })).toBe(true);
    expect(validRecord({ ...ok, runs: -1 })).toBe(false);
    expect(validRecord({ ...ok, runs: 1.5 })).toBe(false);
    expect(validRecord({ ...ok, run: { ...run, history: [{ ms: 'x', obtuse: 0, steiner: 0, best: null }] } })).toBe(false);
    expect(validRecord({ ...ok, run: { ...run, history: 'many' } })).toBe(false);
    expect(validRecord({ ...ok, run: { ...run, n: null } })).toBe(false);
  });
});
