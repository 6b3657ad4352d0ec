import { describe, expect, it } from 'vitest';
import { forEachEdgeOnce } from '../../web/src/render/edges';

/** An n×n grid cut into CCW triangles (diagonals chosen by a seeded LCG), vertex ids permuted. */
function grid(n: number, seed: number): { triangles: Uint32Array; constrained: Uint32Array; inner: number } {
  let s = seed;
  const rnd = (): number => {
    s = (s * 1103515245 + 12345) & 0x7fffffff;
    return s / 0x7fffffff;
  };
  const nv = (n + 1) * (n + 1);
  const perm = Array.from({ length: nv }, (_, i) => i);
  for (let i = nv - 1; i > 0; i--) {
    const j = Math.floor(rnd() * (i + 1));
    [perm[i], perm[j]] = [perm[j] as number, perm[i] as number];
  }
  const id = (i: number, j: number): number => perm[i * (n + 1) + j] as number;
  const tris: number[] = [];
  for (let i = 0; i < n; i++) {
    for (let j = 0; j < n; j++) {
      const a = id(i, j);
      const b = id(i + 1, j);
      const c = id(i + 1, j + 1);
      const d = id(i, j + 1);
      if (rnd() < 0.5) tris.push(a, b, c, a, c, d);
      else tris.push(a, b, d, b, c, d);
    }
  }
  // Directed edges, to find the boundary (no reverse) and pick some inner constraints.
  const directed = new Set<string>();
  for (let t = 0; t < tris.length; t += 3) {
    for (let k = 0; k < 3; k++) directed.add(`${tris[t + k]},${tris[t + ((k + 1) % 3)]}`);
  }
  const cons: number[] = [];
  let inner = 0;
  for (let t = 0; t < tris.length; t += 3) {
    for (let k = 0; k < 3; k++) {
      const a = tris[t + k] as number;
      const b = tris[t + ((k + 1) % 3)] as number;
      const alone = !directed.has(`${b},${a}`);
      if (!alone) inner++;
      // like the solver's snapshot: each constrained edge once, from the lower id side or when alone
      if (alone || (a < b && rnd() < 0.2)) cons.push(a, b);
    }
  }
  return { triangles: Uint32Array.from(tris), constrained: Uint32Array.from(cons), inner: inner / 2 };
}

function undirected(triangles: Uint32Array): Set<string> {
  const out = new Set<string>();
  for (let t = 0; t < triangles.length; t += 3) {
    for (let k = 0; k < 3; k++) {
      const a = triangles[t + k] as number;
      const b = triangles[t + ((k + 1) % 3)] as number;
      out.add(`${Math.min(a, b)},${Math.max(a, b)}`);
    }
  }
  return out;
}

describe('forEachEdgeOnce', () => {
  for (const [n, seed] of [
    [1, 1],
    [3, 2],
    [12, 3],
  ] as const) {
    it(`reports every edge of a ${n}×${n} grid triangulation exactly once`, () => {
      const g = grid(n, seed);
      const want = undirected(g.triangles);
      const seen = new Map<string, number>();
      forEachEdgeOnce(g.triangles, g.constrained, (a, b) => {
        const key = `${Math.min(a, b)},${Math.max(a, b)}`;
        seen.set(key, (seen.get(key) ?? 0) + 1);
      });
      expect([...seen.keys()].sort()).toEqual([...want].sort());
      for (const [key, count] of seen) expect(count, key).toBe(1);
      // the boundary of an n×n grid has 4n edges; the count checks the test's own triangulation
      expect(want.size).toBe(4 * n + g.inner);
    });
  }

  it('without constrained edges reports every directed edge (inner edges twice)', () => {
    const g = grid(5, 7);
    let count = 0;
    forEachEdgeOnce(g.triangles, undefined, () => count++);
    expect(count).toBe(g.triangles.length);
    expect(undirected(g.triangles).size).toBe(4 * 5 + g.inner);
  });
});
