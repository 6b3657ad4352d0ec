// Drawing a scene on a 2D context. Pure (no DOM, no globals): the render worker calls it on an
// OffscreenCanvas, the main thread calls it on a plain canvas when OffscreenCanvas is missing.
// Points are transformed to screen space in float64 on the CPU (large CG:SHOP coordinates would
// jitter in a float32 canvas transform when zoomed in).

import { forEachEdgeOnce } from './edges';
import { LARGE_MESH_TRIANGLES } from './messages';

export interface Mesh {
  /** x, y per vertex (NaN = dead) */
  positions: Float64Array;
  numInput: number;
  /** 3 ids per triangle (solver snapshots, verified solutions) */
  triangles?: Uint32Array | undefined;
  /** per triangle: 0 or obtuse corner + 1 */
  obtuse?: Uint8Array | undefined;
  /** edge pairs (dropped solutions that could not be triangulated) */
  edges?: Uint32Array | undefined;
  /** 3 ids per obtuse triangle (dropped solutions, from the verifier) */
  obtuseTriangles?: Uint32Array | undefined;
  /** vertices touched by the last step */
  changed?: Uint32Array | undefined;
  /** constrained (boundary/constraint) edge pairs of a solver snapshot; lets each triangle edge be drawn once */
  constrained?: Uint32Array | undefined;
}

export interface Marker {
  x: number;
  y: number;
  selected: boolean;
}

/** A second solution drawn over the first (compare): its edges dashed, its Steiner points as
 * squares, so the two sets of Steiner points are told apart where they differ. */
export interface Overlay {
  positions: Float64Array;
  edges: Uint32Array;
  numInput: number;
}

export interface Scene {
  points: Float64Array;
  boundary: Uint32Array;
  constraints: Uint32Array;
  mesh?: Mesh | undefined;
  markers: Marker[];
  compare?: Overlay | undefined;
}

export interface Layers {
  triangles: boolean;
  obtuse: boolean;
  points: boolean;
  steiner: boolean;
  constraints: boolean;
  boundary: boolean;
}

export const ALL_LAYERS: Layers = {
  triangles: true,
  obtuse: true,
  points: true,
  steiner: true,
  constraints: true,
  boundary: true,
};

/** The camera as the drawing needs it: CSS pixels per world unit, centre, viewport, dpr. */
export interface View {
  cx: number;
  cy: number;
  scale: number;
  /** CSS pixels */
  width: number;
  height: number;
  dpr: number;
}

export interface Palette {
  background: string;
  edge: string;
  obtuse: string;
  obtuseStroke: string;
  boundary: string;
  constraint: string;
  input: string;
  steiner: string;
  changed: string;
  marker: string;
  hover: string;
  /** the compared (second) solution */
  compare: string;
}

export const LIGHT: Palette = {
  background: '#ffffff',
  edge: '#8a98ab',
  obtuse: 'lightcoral',
  obtuseStroke: '#c2413b',
  boundary: '#1b2333',
  constraint: '#0b8f55',
  input: '#000000',
  steiner: '#e0261b',
  changed: '#f59e0b',
  marker: '#c026d3',
  compare: '#2563eb',
  hover: '#2f5bea',
};

export const DARK: Palette = {
  background: '#11151c',
  edge: '#5d6b80',
  obtuse: '#8a2f2f',
  obtuseStroke: '#f07a72',
  boundary: '#e6ebf3',
  constraint: '#34d399',
  input: '#f2f4f8',
  steiner: '#ff6b5e',
  changed: '#fbbf24',
  marker: '#e879f9',
  compare: '#60a5fa',
  hover: '#7aa2ff',
};

/** Hovered triangle, world coordinates x0, y0, x1, y1, x2, y2. */
export type Highlight = readonly number[] | undefined;

type Ctx2D = CanvasRenderingContext2D | OffscreenCanvasRenderingContext2D;

/** Screen position of a vertex given the view (exported for hit tests and SVG export). */
export function toScreenX(v: View, x: number): number {
  return v.width / 2 + (x - v.cx) * v.scale;
}
export function toScreenY(v: View, y: number): number {
  return v.height / 2 - (y - v.cy) * v.scale;
}

/** Radius of a vertex dot for a mesh of `n` vertices (CSS pixels). */
export function dotRadius(n: number): number {
  return Math.max(1.6, Math.min(4, 40 / Math.sqrt(n + 1)));
}

/** Reusable per-frame buffer of screen coordinates. */
export class ScreenBuffer {
  xy = new Float64Array(0);
  fill(pos: Float64Array, v: View): Float64Array {
    const nc = pos.length;
    if (this.xy.length < nc) this.xy = new Float64Array(Math.max(nc, 2 * this.xy.length));
    const xy = this.xy;
    const s = v.scale;
    const ox = v.width / 2 - v.cx * s;
    const oy = v.height / 2 + v.cy * s;
    for (let i = 0; i + 1 < nc; i += 2) {
      xy[i] = ox + (pos[i] as number) * s;
      xy[i + 1] = oy - (pos[i + 1] as number) * s;
    }
    return xy;
  }
}

/** Over LARGE_MESH_TRIANGLES triangles or as many points: drawn with less detail, from a cached
 * frame while the camera moves (painter.ts), and solver snapshots capped. */
export function isLarge(scene: Scene | undefined): boolean {
  const triangles = (scene?.mesh?.triangles?.length ?? 0) / 3;
  const points = (scene?.mesh?.positions.length ?? scene?.points.length ?? 0) / 2;
  return triangles > LARGE_MESH_TRIANGLES || points > LARGE_MESH_TRIANGLES;
}

/** The hovered triangle (world coordinates, 6 numbers), on a context set to CSS pixels. */
export function drawHighlight(ctx: Ctx2D, view: View, highlight: Highlight, colors: Palette): void {
  if (!highlight || highlight.length < 6) return;
  const p = new Path2D();
  p.moveTo(toScreenX(view, highlight[0] as number), toScreenY(view, highlight[1] as number));
  p.lineTo(toScreenX(view, highlight[2] as number), toScreenY(view, highlight[3] as number));
  p.lineTo(toScreenX(view, highlight[4] as number), toScreenY(view, highlight[5] as number));
  p.closePath();
  ctx.globalAlpha = 0.22;
  ctx.fillStyle = colors.hover;
  ctx.fill(p);
  ctx.globalAlpha = 1;
  ctx.strokeStyle = colors.hover;
  ctx.lineWidth = 2;
  ctx.stroke(p);
}

/**
 * Draws `scene` on `ctx` whose backing store is `view.width * dpr` x `view.height * dpr`.
 * Path2D must exist in the calling realm (windows and workers both have it).
 */
export function drawScene(
  ctx: Ctx2D,
  view: View,
  scene: Scene | undefined,
  layers: Layers,
  colors: Palette,
  buf: ScreenBuffer,
  highlight: Highlight = undefined,
): void {
  const dpr = view.dpr;
  ctx.setTransform(1, 0, 0, 1, 0, 0);
  ctx.fillStyle = colors.background;
  ctx.fillRect(0, 0, Math.round(view.width * dpr), Math.round(view.height * dpr));
  if (!scene) return;
  ctx.setTransform(dpr, 0, 0, dpr, 0, 0);
  ctx.lineJoin = 'round';
  ctx.lineCap = 'round';
  const sx = (x: number): number => toScreenX(view, x);
  const sy = (y: number): number => toScreenY(view, y);

  const mesh = scene.mesh;
  const pos = mesh ? mesh.positions : scene.points;
  const xy = buf.fill(pos, view);
  // Large meshes: segments wholly off screen or shorter than a fifth of a pixel are skipped, and
  // segments get butt caps (round caps cost as much as the lines; at this density the look of
  // joined outlines they give is lost anyway). Zoomed in, only what is visible is stroked.
  const large = isLarge(scene);
  const [W, H] = [view.width, view.height];
  const visible = (x0: number, y0: number, x1: number, y1: number): boolean =>
    !((x0 < -2 && x1 < -2) || (x0 > W + 2 && x1 > W + 2) || (y0 < -2 && y1 < -2) || (y0 > H + 2 && y1 > H + 2));
  const seg = (p: Path2D, a: number, b: number): void => {
    const x0 = xy[2 * a] as number;
    const y0 = xy[2 * a + 1] as number;
    const x1 = xy[2 * b] as number;
    const y1 = xy[2 * b + 1] as number;
    if (large && (!visible(x0, y0, x1, y1) || Math.abs(x1 - x0) + Math.abs(y1 - y0) < 0.2)) return;
    p.moveTo(x0, y0);
    p.lineTo(x1, y1);
  };
  if (large) ctx.lineCap = 'butt';

  // Obtuse triangles (filled), then all triangle edges.
  if (mesh) {
    const tri = mesh.triangles;
    const obtuse = mesh.obtuse;
    // Filled in batches and outlined as separate segments (as the edges below): with one path
    // of closed triangles, frames of a 10,000-point construction with 9,800 obtuse triangles
    // took 880 ms, now 400 ms (bench:large, loaded machine).
    const OBTUSE_BATCH = 256;
    const fills: Path2D[] = [];
    const outline = new Path2D();
    let inBatch = OBTUSE_BATCH;
    const addTri = (a: number, b: number, c: number): void => {
      const x0 = xy[2 * a] as number;
      const y0 = xy[2 * a + 1] as number;
      const x1 = xy[2 * b] as number;
      const y1 = xy[2 * b + 1] as number;
      const x2 = xy[2 * c] as number;
      const y2 = xy[2 * c + 1] as number;
      if (large && Math.max(x0, x1, x2) < -2) return;
      if (large && (Math.min(x0, x1, x2) > W + 2 || Math.max(y0, y1, y2) < -2 || Math.min(y0, y1, y2) > H + 2)) return;
      if (inBatch === OBTUSE_BATCH) {
        fills.push(new Path2D());
        inBatch = 0;
      }
      const p = fills[fills.length - 1] as Path2D;
      p.moveTo(x0, y0);
      p.lineTo(x1, y1);
      p.lineTo(x2, y2);
      p.closePath();
      inBatch++;
      seg(outline, a, b);
      seg(outline, b, c);
      seg(outline, c, a);
    };
    if (tri && obtuse && layers.obtuse) {
      for (let t = 0; 3 * t + 2 < tri.length; t++) {
        if ((obtuse[t] ?? 0) > 0) addTri(tri[3 * t] as number, tri[3 * t + 1] as number, tri[3 * t + 2] as number);
      }
    }
    if (mesh.obtuseTriangles && layers.obtuse && !(tri && obtuse)) {
      const o = mesh.obtuseTriangles;
      for (let i = 0; i + 2 < o.length; i += 3) addTri(o[i] as number, o[i + 1] as number, o[i + 2] as number);
    }
    if (fills.length > 0) {
      ctx.fillStyle = colors.obtuse;
      for (const p of fills) ctx.fill(p);
      ctx.strokeStyle = colors.obtuseStroke;
      ctx.lineWidth = 0.8;
      ctx.stroke(outline);
    }
    if (layers.triangles) {
      // Each edge once, as a separate segment: with round caps the union of the segments is
      // exactly the round-joined outline of every triangle (one closed contour per triangle
      // made Chromium's stroking superlinear: ~100 ms for 3,200 triangles).
      const edges = new Path2D();
      const cons = mesh.constrained;
      if (tri && !mesh.edges) forEachEdgeOnce(tri, cons, (a, b) => seg(edges, a, b));
      if (mesh.edges) {
        const e = mesh.edges;
        for (let i = 0; i + 1 < e.length; i += 2) seg(edges, e[i] as number, e[i + 1] as number);
      }
      ctx.strokeStyle = colors.edge;
      ctx.lineWidth = 0.8;
      ctx.stroke(edges);
      // Below one device pixel the canvas draws hairlines whose overlaps add up, so the old
      // two copies of every inner edge showed darker: a second pass keeps that look.
      if (cons && 0.8 * dpr < 1) ctx.stroke(edges);
    }
  }

  drawHighlight(ctx, view, highlight, colors);

  // Input geometry: constraints, then the boundary on top.
  const ip = scene.points;
  if (layers.constraints && scene.constraints.length > 0) {
    const p = new Path2D();
    const c = scene.constraints;
    for (let i = 0; i + 1 < c.length; i += 2) {
      const a = c[i] as number;
      const b = c[i + 1] as number;
      p.moveTo(sx(ip[2 * a] as number), sy(ip[2 * a + 1] as number));
      p.lineTo(sx(ip[2 * b] as number), sy(ip[2 * b + 1] as number));
    }
    ctx.strokeStyle = colors.constraint;
    ctx.lineWidth = 2.2;
    ctx.stroke(p);
  }
  if (layers.boundary && scene.boundary.length > 0) {
    const p = new Path2D();
    const bd = scene.boundary;
    for (let i = 0; i < bd.length; i++) {
      const v = bd[i] as number;
      const x = sx(ip[2 * v] as number);
      const y = sy(ip[2 * v + 1] as number);
      if (i === 0) p.moveTo(x, y);
      else p.lineTo(x, y);
    }
    p.closePath();
    ctx.strokeStyle = colors.boundary;
    ctx.lineWidth = 2.6;
    ctx.stroke(p);
  }

  // Vertices.
  const n = pos.length / 2;
  const numInput = mesh ? mesh.numInput : n;
  const r = dotRadius(n);
  const dots = (from: number, to: number, color: string): void => {
    const p = new Path2D();
    for (let v = from; v < to; v++) {
      const X = xy[2 * v] as number;
      const Y = xy[2 * v + 1] as number;
      if (!Number.isFinite(X) || !Number.isFinite(Y)) continue;
      if (large) {
        // Squares: at under two pixels they look like the round dots and fill far faster.
        if (X < -r || Y < -r || X > W + r || Y > H + r) continue;
        p.rect(X - r, Y - r, 2 * r, 2 * r);
      } else {
        p.moveTo(X + r, Y);
        p.arc(X, Y, r, 0, 2 * Math.PI);
      }
    }
    ctx.fillStyle = color;
    ctx.fill(p);
  };
  if (layers.steiner && mesh) dots(numInput, n, colors.steiner);
  if (layers.points) dots(0, Math.min(numInput, n), colors.input);

  if (mesh?.changed && mesh.changed.length > 0) {
    const p = new Path2D();
    for (const v of mesh.changed) {
      if (v >= n) continue;
      const X = xy[2 * v] as number;
      const Y = xy[2 * v + 1] as number;
      if (!Number.isFinite(X) || !Number.isFinite(Y)) continue;
      p.moveTo(X + r + 3, Y);
      p.arc(X, Y, r + 3, 0, 2 * Math.PI);
    }
    ctx.strokeStyle = colors.changed;
    ctx.lineWidth = 1.6;
    ctx.stroke(p);
  }

  const cmp = scene.compare;
  if (cmp) {
    const cxy = new Float64Array(cmp.positions.length);
    for (let i = 0; i + 1 < cmp.positions.length; i += 2) {
      cxy[i] = sx(cmp.positions[i] as number);
      cxy[i + 1] = sy(cmp.positions[i + 1] as number);
    }
    const e = new Path2D();
    for (let i = 0; i + 1 < cmp.edges.length; i += 2) {
      const a = cmp.edges[i] as number;
      const b = cmp.edges[i + 1] as number;
      e.moveTo(cxy[2 * a] as number, cxy[2 * a + 1] as number);
      e.lineTo(cxy[2 * b] as number, cxy[2 * b + 1] as number);
    }
    ctx.setLineDash([5, 4]);
    ctx.strokeStyle = colors.compare;
    ctx.lineWidth = 1.2;
    ctx.stroke(e);
    ctx.setLineDash([]);
    const q = new Path2D();
    const h = r + 2.5;
    for (let v = cmp.numInput; 2 * v + 1 < cxy.length; v++) q.rect((cxy[2 * v] as number) - h, (cxy[2 * v + 1] as number) - h, 2 * h, 2 * h);
    ctx.lineWidth = 1.6;
    ctx.stroke(q);
  }

  for (const m of scene.markers) {
    const X = sx(m.x);
    const Y = sy(m.y);
    const R = m.selected ? 11 : 7;
    ctx.beginPath();
    ctx.arc(X, Y, R, 0, 2 * Math.PI);
    ctx.moveTo(X - R - 4, Y);
    ctx.lineTo(X + R + 4, Y);
    ctx.moveTo(X, Y - R - 4);
    ctx.lineTo(X, Y + R + 4);
    ctx.strokeStyle = colors.marker;
    ctx.lineWidth = m.selected ? 2.5 : 1.6;
    ctx.stroke();
  }
}
