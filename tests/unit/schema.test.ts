import { readFileSync } from 'node:fs';
import { beforeAll, describe, expect, it } from 'vitest';
import { classify, coordinateToFloat } from '../../web/src/io/schema';
import { initNames, solutionFileName } from '../../web/src/io/names';

beforeAll(() => initNames(readFileSync(new URL('../../web/src/wasm/nonobtuse_wasm_bg.wasm', import.meta.url))));

const instanceText = readFileSync(new URL('../web-fixtures/point-set_10_c04b0024.instance.json', import.meta.url), 'utf8');

describe('classify', () => {
  it('recognises an official instance file', () => {
    const c = classify('a.instance.json', instanceText);
    expect(c.kind).toBe('instance');
    if (c.kind === 'instance') expect(c.uid).toBe('point-set_10_c04b0024');
  });

  it('recognises a solution file and its instance uid', () => {
    const text = JSON.stringify({
      content_type: 'CG_SHOP_2025_Solution',
      instance_uid: 'x_1',
      steiner_points_x: [],
      steiner_points_y: [],
      edges: [],
    });
    const c = classify('s.json', text);
    expect(c).toMatchObject({ kind: 'solution', uid: 'x_1', name: 's.json' });
  });

  it('reports invalid JSON with the parser message', () => {
    const c = classify('bad.json', '{"instance_uid": ');
    expect(c.kind).toBe('error');
    if (c.kind === 'error') {
      expect(c.name).toBe('bad.json');
      expect(c.message).toMatch(/not valid JSON/);
    }
  });

  it('rejects foreign JSON and names the expected keys', () => {
    const c = classify('package.json', '{"name": "x", "version": "1"}');
    expect(c.kind).toBe('error');
    if (c.kind === 'error') expect(c.message).toMatch(/neither .*instance.*solution/);
    const arr = classify('arr.json', '[1, 2]');
    expect(arr.kind).toBe('error');
  });

  it('lists missing keys of an incomplete instance or solution', () => {
    const inst = classify('i.json', '{"instance_uid": "a", "points_x": [1]}');
    expect(inst.kind).toBe('error');
    if (inst.kind === 'error') expect(inst.message).toContain('"points_y"');
    const sol = classify('s.json', '{"instance_uid": "a", "edges": []}');
    expect(sol.kind).toBe('error');
    if (sol.kind === 'error') expect(sol.message).toContain('"steiner_points_x"');
  });

  it('requires a string uid', () => {
    const c = classify('s.json', '{"instance_uid": 5, "steiner_points_x": [], "steiner_points_y": [], "edges": []}');
    expect(c.kind).toBe('error');
  });
});

describe('helpers', () => {
  it('builds the official solution file name', () => {
    expect(solutionFileName('ortho_10_d2723dcc')).toBe('ortho_10_d2723dcc.solution.json');
    expect(solutionFileName('a/b c')).toBe('a_b_c.solution.json');
  });

  it('reads CG:SHOP coordinates for display', () => {
    expect(coordinateToFloat(12)).toBe(12);
    expect(coordinateToFloat('52383/10')).toBeCloseTo(5238.3);
    expect(coordinateToFloat(' -7/3 ')).toBeCloseTo(-7 / 3);
    expect(coordinateToFloat('2/-1')).toBe(-2);
    expect(coordinateToFloat('+4975')).toBe(4975);
  });
});

describe('instance caps and content type', () => {
  it('refuses more than 200,000 points with the numbers', () => {
    const xs = new Array(200_001).fill(0);
    const c = classify('big.json', JSON.stringify({ instance_uid: 'b', num_points: xs.length, points_x: xs, points_y: xs, region_boundary: [0, 1, 2] }));
    expect(c.kind).toBe('error');
    if (c.kind === 'error') expect(c.message).toBe('too many points: 200001 (at most 200000 per instance)');
  });
  it('says so when content_type disagrees with the instance fields', () => {
    const c = classify('i.json', JSON.stringify({ content_type: 'CG_SHOP_2025_Solution', instance_uid: 'a', num_points: 3, points_x: [0, 1, 0], points_y: [0, 0, 1], region_boundary: [0, 1, 2] }));
    expect(c.kind).toBe('instance');
    if (c.kind === 'instance') expect(c.warnings?.[0]).toMatch(/"content_type" is "CG_SHOP_2025_Solution", but the file has instance fields/);
  });
});
