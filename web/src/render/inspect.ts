// Per-triangle inspection and the angle histogram. Pure functions over a drawn mesh, unit-tested.
//
// Exactness: the class of each corner (acute / right / obtuse) never comes from floats. For a
// verified solution it is the wasm verifier module's exact class (sign of the dot product with
// rational coordinates, `Verified.angles`); for a live solver snapshot it is the solver's exact
// obtuse cache (`Snapshot.obtuse`: which corner is obtuse, so the other corners are exactly not
// obtuse; acute and right are told apart only once the solution is verified). Degrees are
// floats, for reading only. Edge kinds likewise come from the exact side: the verifier module's
// `edgeKinds`, or the solver's constrained flags (a constrained edge with a region triangle on
// one side only is on the boundary, otherwise it is a constraint).

import { ANGLE_ACUTE, ANGLE_OBTUSE, ANGLE_RIGHT, EDGE_BOUNDARY, EDGE_CONSTRAINT, EDGE_INTERIOR } from '../worker/protocol';
import type { Verified } from '../worker/protocol';
import type { Mesh } from './draw';

export type CornerClass = 'acute' | 'right' | 'obtuse' | 'not obtuse';
export type EdgeKind = 'boundary' | 'constraint' | 'interior';

/** What the inspector needs beyond a drawn mesh: exact per-corner classes and edge kinds. */
export interface Inspectable extends Mesh {
  /** exact class per triangle corner (verified solutions) */
  angles?: Uint8Array | undefined;
  /** exact kind per triangle edge (verified solutions) */
  edgeKinds?: Uint8Array | undefined;
}

export interface TriangleInfo {
  index: number;
  vertices: [number, number, number];
  /** x0, y0, x1, y1, x2, y2 (world, floats) */
  coords: number[];
  /** float degrees per corner */
  degrees: [number, number, number];
  classes: [CornerClass, CornerClass, CornerClass];
  /** edge k joins corner k and corner k + 1 */
  edges: [EdgeKind, EdgeKind, EdgeKind];
  /** true when the classes tell acute from right (a verified solution) */
  full: boolean;
}

/** Float angle in degrees at b of the triangle a, b, c. */
export function degreesAt(ax: number, ay: number, bx: number, by: number, cx: number, cy: number): number {
  const ux = ax - bx;
  const uy = ay - by;
  const vx = cx - bx;
  const vy = cy - by;
  return (Math.abs(Math.atan2(ux * vy - uy * vx, ux * vx + uy * vy)) * 180) / Math.PI;
}

/** Index of the triangle containing the world point (x, y), or -1 (float hit test, UI only). */
export function findTriangle(positions: Float64Array, triangles: Uint32Array, x: number, y: number): number {
  for (let t = 0; 3 * t + 2 < triangles.length; t++) {
    const a = 2 * (triangles[3 * t] as number);
    const b = 2 * (triangles[3 * t + 1] as number);
    const c = 2 * (triangles[3 * t + 2] as number);
    const ax = positions[a] as number;
    const ay = positions[a + 1] as number;
    const bx = positions[b] as number;
    const by = positions[b + 1] as number;
    const cx = positions[c] as number;
    const cy = positions[c + 1] as number;
    if (x < Math.min(ax, bx, cx) || x > Math.max(ax, bx, cx) || y < Math.min(ay, by, cy) || y > Math.max(ay, by, cy)) {
      continue;
    }
    const d1 = (bx - ax) * (y - ay) - (by - ay) * (x - ax);
    const d2 = (cx - bx) * (y - by) - (cy - by) * (x - bx);
    const d3 = (ax - cx) * (y - cy) - (ay - cy) * (x - cx);
    const neg = d1 < 0 || d2 < 0 || d3 < 0;
    const pos = d1 > 0 || d2 > 0 || d3 > 0;
    if (!(neg && pos)) return t;
  }
  return -1;
}

const edgeKey = (a: number, b: number): number => (a < b ? a * 0x100000 + b : b * 0x100000 + a);

/** How many region triangles use each undirected edge (to tell boundary from constraint). */
const useCounts = new WeakMap<Uint32Array, Map<number, number>>();
function edgeUses(triangles: Uint32Array): Map<number, number> {
  let m = useCounts.get(triangles);
  if (m) return m;
  m = new Map();
  for (let i = 0; i + 2 < triangles.length; i += 3) {
    for (let k = 0; k < 3; k++) {
      const key = edgeKey(triangles[i + k] as number, triangles[i + ((k + 1) % 3)] as number);
      m.set(key, (m.get(key) ?? 0) + 1);
    }
  }
  useCounts.set(triangles, m);
  return m;
}
const constrainedSets = new WeakMap<Uint32Array, Set<number>>();
function constrainedSet(pairs: Uint32Array): Set<number> {
  let s = constrainedSets.get(pairs);
  if (s) return s;
  s = new Set();
  for (let i = 0; i + 1 < pairs.length; i += 2) s.add(edgeKey(pairs[i] as number, pairs[i + 1] as number));
  constrainedSets.set(pairs, s);
  return s;
}

const CLASS_OF: Record<number, CornerClass> = { [ANGLE_ACUTE]: 'acute', [ANGLE_RIGHT]: 'right', [ANGLE_OBTUSE]: 'obtuse' };
const KIND_OF: Record<number, EdgeKind> = {
  [EDGE_INTERIOR]: 'interior',
  [EDGE_BOUNDARY]: 'boundary',
  [EDGE_CONSTRAINT]: 'constraint',
};

/** Everything the hover panel shows about triangle `t` of `mesh`. */
export function triangleInfo(mesh: Inspectable, t: number): TriangleInfo | undefined {
  const tri = mesh.triangles;
  if (!tri || 3 * t + 2 >= tri.length || t < 0) return undefined;
  const v: [number, number, number] = [tri[3 * t] as number, tri[3 * t + 1] as number, tri[3 * t + 2] as number];
  const p = mesh.positions;
  const coords = v.flatMap((i) => [p[2 * i] as number, p[2 * i + 1] as number]);
  const deg = (k: number): number => {
    const a = (k + 2) % 3;
    const c = (k + 1) % 3;
    return degreesAt(
      coords[2 * a] as number,
      coords[2 * a + 1] as number,
      coords[2 * k] as number,
      coords[2 * k + 1] as number,
      coords[2 * c] as number,
      coords[2 * c + 1] as number,
    );
  };
  const degrees: [number, number, number] = [deg(0), deg(1), deg(2)];
  let classes: [CornerClass, CornerClass, CornerClass];
  let full = false;
  if (mesh.angles && mesh.angles.length >= 3 * t + 3) {
    const a = mesh.angles;
    classes = [0, 1, 2].map((k) => CLASS_OF[a[3 * t + k] as number] ?? 'not obtuse') as typeof classes;
    full = true;
  } else {
    const corner = (mesh.obtuse?.[t] ?? 0) - 1;
    classes = [0, 1, 2].map((k) => (k === corner ? 'obtuse' : 'not obtuse')) as typeof classes;
  }
  let edges: [EdgeKind, EdgeKind, EdgeKind];
  if (mesh.edgeKinds && mesh.edgeKinds.length >= 3 * t + 3) {
    const e = mesh.edgeKinds;
    edges = [0, 1, 2].map((k) => KIND_OF[e[3 * t + k] as number] ?? 'interior') as typeof edges;
  } else {
    const cons = mesh.constrained ? constrainedSet(mesh.constrained) : undefined;
    const uses = edgeUses(tri);
    edges = [0, 1, 2].map((k) => {
      const key = edgeKey(v[k] as number, v[(k + 1) % 3] as number);
      if ((uses.get(key) ?? 0) < 2) return 'boundary';
      return cons?.has(key) ? 'constraint' : 'interior';
    }) as typeof edges;
  }
  return { index: t, vertices: v, coords, degrees, classes, edges, full };
}

export interface Histogram {
  /** 18 bins of 10°: bins[i] counts corners in [10i, 10i + 10) (bin 8 includes 90° exactly) */
  bins: number[];
  /** corners that are exactly obtuse (= the sum of bins 9..17) */
  obtuse: number;
  corners: number;
  minDeg: number;
  maxDeg: number;
}

/**
 * 10° histogram of every corner of every triangle. The side of 90° is decided by the exact
 * class (a right angle that floats put at 90.0000001° stays in the 80–90° bin; an obtuse corner
 * that floats round down to 90° goes to 90–100°), so the > 90° bins count exactly the obtuse
 * corners.
 */
export function angleHistogram(mesh: Inspectable): Histogram {
  const bins = new Array<number>(18).fill(0);
  let obtuse = 0;
  let corners = 0;
  let minDeg = Infinity;
  let maxDeg = -Infinity;
  const tri = mesh.triangles;
  const p = mesh.positions;
  if (!tri) return { bins, obtuse, corners, minDeg: NaN, maxDeg: NaN };
  for (let t = 0; 3 * t + 2 < tri.length; t++) {
    const corner = mesh.angles ? -1 : (mesh.obtuse?.[t] ?? 0) - 1;
    for (let k = 0; k < 3; k++) {
      const a = 2 * (tri[3 * t + ((k + 2) % 3)] as number);
      const b = 2 * (tri[3 * t + k] as number);
      const c = 2 * (tri[3 * t + ((k + 1) % 3)] as number);
      const d = degreesAt(
        p[a] as number,
        p[a + 1] as number,
        p[b] as number,
        p[b + 1] as number,
        p[c] as number,
        p[c + 1] as number,
      );
      if (!Number.isFinite(d)) continue;
      const isObtuse = mesh.angles ? mesh.angles[3 * t + k] === ANGLE_OBTUSE : k === corner;
      let bin = Math.min(17, Math.max(0, Math.floor(d / 10)));
      if (isObtuse) bin = Math.max(bin, 9);
      else bin = Math.min(bin, 8);
      bins[bin] = (bins[bin] ?? 0) + 1;
      if (isObtuse) obtuse++;
      corners++;
      if (d < minDeg) minDeg = d;
      if (d > maxDeg) maxDeg = d;
    }
  }
  return { bins, obtuse, corners, minDeg: corners ? minDeg : NaN, maxDeg: corners ? maxDeg : NaN };
}

/** A verified solution as a drawable, inspectable mesh (triangles when it has them, else its edges). */
export function meshOfVerified(v: Verified): Inspectable {
  if (v.triangles.length > 0) {
    const obtuse = new Uint8Array(v.triangles.length / 3);
    // Boundary edges in their triangle's orientation: with them, forEachEdgeOnce draws every
    // edge exactly once (inner edges appear in two triangles, boundary edges in one).
    const boundary: number[] = [];
    for (let t = 0; t < obtuse.length; t++) {
      for (let k = 0; k < 3; k++) {
        if (v.angles[3 * t + k] === ANGLE_OBTUSE) obtuse[t] = k + 1;
        if (v.edgeKinds[3 * t + k] === EDGE_BOUNDARY) {
          boundary.push(v.triangles[3 * t + k] as number, v.triangles[3 * t + ((k + 1) % 3)] as number);
        }
      }
    }
    return {
      positions: v.positions,
      numInput: v.numInput,
      triangles: v.triangles,
      obtuse,
      constrained: Uint32Array.from(boundary),
      angles: v.angles,
      edgeKinds: v.edgeKinds,
    };
  }
  return {
    positions: v.positions,
    numInput: v.numInput,
    edges: v.edges,
    obtuseTriangles: Uint32Array.from(v.report.obtuse.flat()),
  };
}
