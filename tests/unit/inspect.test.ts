import { describe, expect, it } from 'vitest';
import { angleHistogram, degreesAt, findTriangle, meshOfVerified, triangleInfo } from '../../web/src/render/inspect';
import type { Verified } from '../../web/src/worker/protocol';

// The square 0..4 split by its centre (vertex 4): four right isosceles triangles, CCW.
const positions = new Float64Array([0, 0, 4, 0, 4, 4, 0, 4, 2, 2]);
const triangles = new Uint32Array([0, 1, 4, 1, 2, 4, 2, 3, 4, 3, 0, 4]);

function verified(angles: number[], edgeKinds: number[]): Verified {
  return {
    report: {
      instance_uid: 'sq',
      valid: true,
      steiner_points: 1,
      triangles: 4,
      obtuse_triangles: angles.filter((a) => a === 2).length,
      obtuse: [],
      errors: [],
    },
    positions,
    edges: new Uint32Array([0, 4, 1, 4, 2, 4, 3, 4]),
    numInput: 4,
    triangles,
    angles: Uint8Array.from(angles),
    edgeKinds: Uint8Array.from(edgeKinds),
  };
}

// Corners of (a, b, centre): 45°, 45°, 90°; edges (a,b) boundary, (b,c) (c,a) interior.
const exactAngles = [0, 0, 1, 0, 0, 1, 0, 0, 1, 0, 0, 1];
const kinds = [1, 0, 0, 1, 0, 0, 1, 0, 0, 1, 0, 0];

describe('degreesAt', () => {
  it('measures the angle at the middle vertex', () => {
    expect(degreesAt(1, 0, 0, 0, 0, 1)).toBeCloseTo(90);
    expect(degreesAt(1, 0, 0, 0, 1, 1)).toBeCloseTo(45);
    expect(degreesAt(1, 0, 0, 0, -1, 0.0001)).toBeCloseTo(180, 1);
  });
});

describe('findTriangle', () => {
  it('finds the triangle under a point, or -1 outside', () => {
    expect(findTriangle(positions, triangles, 2, 0.5)).toBe(0);
    expect(findTriangle(positions, triangles, 3.5, 2)).toBe(1);
    expect(findTriangle(positions, triangles, 2, 3.5)).toBe(2);
    expect(findTriangle(positions, triangles, 0.5, 2)).toBe(3);
    expect(findTriangle(positions, triangles, 5, 5)).toBe(-1);
  });
});

describe('triangleInfo', () => {
  it('takes exact classes and edge kinds from a verified solution', () => {
    const mesh = meshOfVerified(verified(exactAngles, kinds));
    const info = triangleInfo(mesh, 0);
    expect(info?.vertices).toEqual([0, 1, 4]);
    expect(info?.classes).toEqual(['acute', 'acute', 'right']);
    expect(info?.edges).toEqual(['boundary', 'interior', 'interior']);
    expect(info?.full).toBe(true);
    expect(info?.degrees[2]).toBeCloseTo(90);
  });

  it('shows the exact class even where floats would say otherwise', () => {
    // The wasm module says corner 2 of triangle 0 is obtuse: the panel believes it, not the floats.
    const a = [...exactAngles];
    a[2] = 2;
    const info = triangleInfo(meshOfVerified(verified(a, kinds)), 0);
    expect(info?.classes[2]).toBe('obtuse');
  });

  it('uses the solver obtuse flags and constrained edges for a live snapshot', () => {
    const info = triangleInfo(
      {
        positions,
        numInput: 4,
        triangles,
        obtuse: new Uint8Array([3, 0, 0, 0]),
        // boundary edges, plus the inner edge 0-4 marked as a constraint
        constrained: new Uint32Array([0, 1, 1, 2, 2, 3, 3, 0, 0, 4]),
      },
      0,
    );
    expect(info?.classes).toEqual(['not obtuse', 'not obtuse', 'obtuse']);
    expect(info?.edges).toEqual(['boundary', 'interior', 'constraint']);
    expect(info?.full).toBe(false);
  });

  it('is undefined for a missing triangle', () => {
    expect(triangleInfo({ positions, numInput: 4, triangles }, 9)).toBeUndefined();
    expect(triangleInfo({ positions, numInput: 4 }, 0)).toBeUndefined();
  });
});

describe('angleHistogram', () => {
  it('bins every corner in 10° bins and keeps right angles out of the > 90° bins', () => {
    const h = angleHistogram(meshOfVerified(verified(exactAngles, kinds)));
    expect(h.corners).toBe(12);
    expect(h.bins[4]).toBe(8); // 45°
    expect(h.bins[8]).toBe(4); // 90° exactly: the last non-obtuse bin
    expect(h.bins.slice(9).reduce((s, x) => s + x, 0)).toBe(0);
    expect(h.obtuse).toBe(0);
    expect(h.minDeg).toBeCloseTo(45);
    expect(h.maxDeg).toBeCloseTo(90);
  });

  it('puts exactly the obtuse corners above 90° (exact classes decide the side)', () => {
    const a = [...exactAngles];
    a[2] = 2;
    const h = angleHistogram(meshOfVerified(verified(a, kinds)));
    expect(h.obtuse).toBe(1);
    expect(h.bins[9]).toBe(1);
    expect(h.bins[8]).toBe(3);
  });

  it('uses the snapshot obtuse flags when there are no exact classes', () => {
    // A flat obtuse triangle: 126.87° at vertex 2, 26.57° at the others.
    const pos = new Float64Array([0, 0, 2, 0, 1, 0.5]);
    const h = angleHistogram({ positions: pos, numInput: 3, triangles: new Uint32Array([0, 1, 2]), obtuse: new Uint8Array([3]) });
    expect(h.obtuse).toBe(1);
    expect(h.bins[12]).toBe(1);
    expect(h.bins[2]).toBe(2);
  });
});

describe('meshOfVerified', () => {
  it('derives obtuse flags and boundary edges so each edge is drawn once', () => {
    const a = [...exactAngles];
    a[2] = 2;
    const m = meshOfVerified(verified(a, kinds));
    expect([...(m.obtuse ?? [])]).toEqual([3, 0, 0, 0]);
    expect([...(m.constrained ?? [])]).toEqual([0, 1, 1, 2, 2, 3, 3, 0]);
  });

  it('falls back to edges when the solution has no triangles', () => {
    const v = verified([], []);
    v.triangles = new Uint32Array();
    const m = meshOfVerified(v);
    expect(m.triangles).toBeUndefined();
    expect(m.edges?.length).toBe(8);
  });
});
