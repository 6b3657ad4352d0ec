// Comparing two solutions of one instance (pure, unit-tested): their counts side by side and
// which Steiner points they share. Points are matched by their float coordinates, which is
// enough for telling them apart on screen (the exact check is the verifier's job).

import type { Verified } from '../worker/protocol';

export interface Side {
  obtuse: number;
  steiner: number;
  triangles: number;
  valid: boolean;
  /** Steiner points not in the other solution */
  own: number;
}

export interface Comparison {
  a: Side;
  b: Side;
  /** Steiner points in both */
  shared: number;
}

function steinerKeys(v: Verified): string[] {
  const out: string[] = [];
  for (let i = v.numInput; 2 * i + 1 < v.positions.length; i++) out.push(`${v.positions[2 * i]},${v.positions[2 * i + 1]}`);
  return out;
}

export function compareSolutions(a: Verified, b: Verified): Comparison {
  const ka = steinerKeys(a);
  const kb = new Set(steinerKeys(b));
  const sa = new Set(ka);
  let shared = 0;
  for (const k of sa) if (kb.has(k)) shared++;
  const side = (v: Verified, own: number): Side => ({
    obtuse: v.report.obtuse_triangles,
    steiner: v.report.steiner_points,
    triangles: v.report.triangles,
    valid: v.report.valid,
    own,
  });
  return { a: side(a, sa.size - shared), b: side(b, kb.size - shared), shared };
}
