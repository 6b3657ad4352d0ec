// Canvas renderer: one rAF per change, devicePixelRatio-correct, points transformed to screen
// space in float64 on the CPU (large CG:SHOP coordinates would jitter in a float32 canvas
// transform when zoomed in). Pan by dragging, zoom to the pointer with the wheel.

import { type Bounds, Camera, boundsOf, screen, world } from './camera';
import { forEachEdgeOnce } from './edges';

export interface Mesh {
  /** x, y per vertex (NaN = dead) */
  positions: Float64Array;
  numInput: number;
  /** 3 ids per triangle (solver snapshots) */
  triangles?: Uint32Array;
  /** per triangle: 0 or obtuse corner + 1 */
  obtuse?: Uint8Array;
  /** edge pairs (dropped solutions) */
  edges?: Uint32Array;
  /** 3 ids per obtuse triangle (dropped solutions, from the verifier) */
  obtuseTriangles?: Uint32Array;
  /** vertices touched by the last step */
  changed?: Uint32Array;
  /** constrained (boundary/constraint) edge pairs of a solver snapshot; lets each triangle edge be drawn once */
  constrained?: Uint32Array;
}

export interface Marker {
  x: number;
  y: number;
  selected: boolean;
}

export interface Scene {
  points: Float64Array;
  boundary: Uint32Array;
  constraints: Uint32Array;
  mesh?: Mesh | undefined;
  markers: Marker[];
}

export interface Layers {
  triangles: boolean;
  obtuse: boolean;
  points: boolean;
  steiner: boolean;
  constraints: boolean;
}

export const COLORS = {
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
};

/** Above this many triangles, new scenes (solver snapshots) are drawn at most LARGE_MESH_FPS times a second. */
export const LARGE_MESH_TRIANGLES = 2000;
const LARGE_MESH_FPS = 12;

export class Renderer {
  readonly camera = new Camera();
  layers: Layers = { triangles: true, obtuse: true, points: true, steiner: true, constraints: true };
  private scene: Scene | undefined;
  private readonly ctx: CanvasRenderingContext2D;
  private frame = 0;
  private dpr = 1;
  private fitted = false;
  private lastDraw = -Infinity;
  private capTimer: ReturnType<typeof setTimeout> | undefined;
  /** screen x, y per vertex, reused between frames */
  private screenXY = new Float64Array(0);
  /** called with the world coordinates under the pointer (or undefined when it leaves) */
  onPointer: ((x: number, y: number) => void) | undefined;
  onDraw: (() => void) | undefined;

  constructor(private readonly canvas: HTMLCanvasElement) {
    const ctx = canvas.getContext('2d', { alpha: false });
    if (!ctx) throw new Error('2D canvas is not available');
    this.ctx = ctx;
    new ResizeObserver(() => this.resize()).observe(canvas);
    this.resize();
    this.installInput();
  }

  setScene(scene: Scene | undefined, refit: boolean): void {
    this.scene = scene;
    if (refit || !this.fitted) this.fit();
    const triangles = (scene?.mesh?.triangles?.length ?? 0) / 3;
    if (triangles > LARGE_MESH_TRIANGLES) this.requestDrawCapped();
    else this.requestDraw();
  }

  /** Like requestDraw, but no sooner than 1 / LARGE_MESH_FPS s after the previous frame. */
  private requestDrawCapped(): void {
    if (this.frame !== 0 || this.capTimer !== undefined) return;
    const wait = this.lastDraw + 1000 / LARGE_MESH_FPS - performance.now();
    if (wait <= 0) {
      this.requestDraw();
      return;
    }
    this.capTimer = setTimeout(() => {
      this.capTimer = undefined;
      this.requestDraw();
    }, wait);
  }

  bounds(): Bounds | undefined {
    return this.scene ? boundsOf(this.scene.points) : undefined;
  }

  fit(): void {
    const b = this.bounds();
    if (!b) return;
    this.camera.fit(b, Math.min(64, Math.max(16, Math.min(this.camera.width, this.camera.height) * 0.08)));
    this.fitted = true;
    this.requestDraw();
  }

  /** Centres on (x, y) showing about `span` world units across the smaller side. */
  focus(x: number, y: number, span: number): void {
    this.camera.cx = x;
    this.camera.cy = y;
    this.camera.scale = Math.min(this.camera.width, this.camera.height) / Math.max(span, 1e-9);
    this.requestDraw();
  }

  requestDraw(): void {
    if (this.frame !== 0) return;
    this.frame = requestAnimationFrame(() => {
      this.frame = 0;
      this.draw();
    });
  }

  private resize(): void {
    const rect = this.canvas.getBoundingClientRect();
    this.dpr = window.devicePixelRatio || 1;
    const w = Math.max(1, Math.round(rect.width * this.dpr));
    const h = Math.max(1, Math.round(rect.height * this.dpr));
    if (this.canvas.width !== w || this.canvas.height !== h) {
      this.canvas.width = w;
      this.canvas.height = h;
    }
    this.camera.resize(rect.width, rect.height);
    if (!this.fitted && this.scene) this.fit();
    this.requestDraw();
  }

  private installInput(): void {
    const c = this.canvas;
    let drag: { x: number; y: number; id: number } | undefined;
    c.addEventListener('pointerdown', (e) => {
      if (e.button !== 0) return;
      drag = { x: e.clientX, y: e.clientY, id: e.pointerId };
      c.setPointerCapture(e.pointerId);
      c.classList.add('dragging');
    });
    c.addEventListener('pointermove', (e) => {
      const r = c.getBoundingClientRect();
      const w = this.camera.toWorld(screen(e.clientX - r.left, e.clientY - r.top));
      this.onPointer?.(w.x, w.y);
      if (drag && drag.id === e.pointerId) {
        this.camera.pan(e.clientX - drag.x, e.clientY - drag.y);
        drag.x = e.clientX;
        drag.y = e.clientY;
        this.requestDraw();
      }
    });
    const end = (e: PointerEvent): void => {
      if (drag && drag.id === e.pointerId) {
        drag = undefined;
        c.classList.remove('dragging');
      }
    };
    c.addEventListener('pointerup', end);
    c.addEventListener('pointercancel', end);
    c.addEventListener(
      'wheel',
      (e) => {
        e.preventDefault();
        const r = c.getBoundingClientRect();
        const unit = e.deltaMode === 1 ? 16 : e.deltaMode === 2 ? 400 : 1;
        const factor = Math.exp(-e.deltaY * unit * 0.0015);
        this.camera.zoomAt(screen(e.clientX - r.left, e.clientY - r.top), factor);
        this.requestDraw();
      },
      { passive: false },
    );
    c.addEventListener('dblclick', () => this.fit());
  }

  private draw(): void {
    this.lastDraw = performance.now();
    const ctx = this.ctx;
    const cam = this.camera;
    ctx.setTransform(1, 0, 0, 1, 0, 0);
    ctx.fillStyle = COLORS.background;
    ctx.fillRect(0, 0, this.canvas.width, this.canvas.height);
    const scene = this.scene;
    if (!scene) return;
    ctx.setTransform(this.dpr, 0, 0, this.dpr, 0, 0);
    ctx.lineJoin = 'round';
    ctx.lineCap = 'round';

    const s = cam.scale;
    const ox = cam.width / 2 - cam.cx * s;
    const oy = cam.height / 2 + cam.cy * s;
    const sx = (x: number): number => ox + x * s;
    const sy = (y: number): number => oy - y * s;

    const mesh = scene.mesh;
    const pos = mesh ? mesh.positions : scene.points;
    // Screen coordinates of every vertex, once per frame (NaN stays NaN for dead ids).
    const nc = pos.length;
    if (this.screenXY.length < nc) this.screenXY = new Float64Array(Math.max(nc, 2 * this.screenXY.length));
    const xy = this.screenXY;
    for (let i = 0; i + 1 < nc; i += 2) {
      xy[i] = ox + (pos[i] as number) * s;
      xy[i + 1] = oy - (pos[i + 1] as number) * s;
    }
    const seg = (p: Path2D, a: number, b: number): void => {
      p.moveTo(xy[2 * a] as number, xy[2 * a + 1] as number);
      p.lineTo(xy[2 * b] as number, xy[2 * b + 1] as number);
    };

    // Obtuse triangles (filled), then all triangle edges.
    if (mesh) {
      const obt = new Path2D();
      const tri = mesh.triangles;
      const obtuse = mesh.obtuse;
      let anyObtuse = false;
      const addTri = (p: Path2D, a: number, b: number, c: number): void => {
        p.moveTo(xy[2 * a] as number, xy[2 * a + 1] as number);
        p.lineTo(xy[2 * b] as number, xy[2 * b + 1] as number);
        p.lineTo(xy[2 * c] as number, xy[2 * c + 1] as number);
        p.closePath();
      };
      if (tri && obtuse && this.layers.obtuse) {
        for (let t = 0; 3 * t + 2 < tri.length; t++) {
          if ((obtuse[t] ?? 0) > 0) {
            addTri(obt, tri[3 * t] as number, tri[3 * t + 1] as number, tri[3 * t + 2] as number);
            anyObtuse = true;
          }
        }
      }
      if (mesh.obtuseTriangles && this.layers.obtuse) {
        const o = mesh.obtuseTriangles;
        for (let i = 0; i + 2 < o.length; i += 3) {
          addTri(obt, o[i] as number, o[i + 1] as number, o[i + 2] as number);
          anyObtuse = true;
        }
      }
      if (anyObtuse) {
        ctx.fillStyle = COLORS.obtuse;
        ctx.fill(obt);
        ctx.strokeStyle = COLORS.obtuseStroke;
        ctx.lineWidth = 0.8;
        ctx.stroke(obt);
      }
      if (this.layers.triangles) {
        // Each edge once, as a separate segment: with round caps the union of the segments is
        // exactly the round-joined outline of every triangle (one closed contour per triangle
        // made Chromium's stroking superlinear: ~100 ms for 3,200 triangles).
        const edges = new Path2D();
        const cons = mesh.constrained;
        if (tri) forEachEdgeOnce(tri, cons, (a, b) => seg(edges, a, b));
        if (mesh.edges) {
          const e = mesh.edges;
          for (let i = 0; i + 1 < e.length; i += 2) seg(edges, e[i] as number, e[i + 1] as number);
        }
        ctx.strokeStyle = COLORS.edge;
        ctx.lineWidth = 0.8;
        ctx.stroke(edges);
        // Below one device pixel the canvas draws hairlines whose overlaps add up, so the old
        // two copies of every inner edge showed darker: a second pass keeps that look (cheap,
        // the costly part was building and stroking one closed contour per triangle).
        if (cons && 0.8 * this.dpr < 1) ctx.stroke(edges);
      }
    }

    // Input geometry: constraints, then the boundary on top.
    const ip = scene.points;
    if (this.layers.constraints && scene.constraints.length > 0) {
      const p = new Path2D();
      const c = scene.constraints;
      for (let i = 0; i + 1 < c.length; i += 2) {
        const a = c[i] as number;
        const b = c[i + 1] as number;
        p.moveTo(sx(ip[2 * a] as number), sy(ip[2 * a + 1] as number));
        p.lineTo(sx(ip[2 * b] as number), sy(ip[2 * b + 1] as number));
      }
      ctx.strokeStyle = COLORS.constraint;
      ctx.lineWidth = 2.2;
      ctx.stroke(p);
    }
    if (scene.boundary.length > 0) {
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
      ctx.strokeStyle = COLORS.boundary;
      ctx.lineWidth = 2.6;
      ctx.stroke(p);
    }

    // Vertices.
    const n = pos.length / 2;
    const numInput = mesh ? mesh.numInput : n;
    const r = Math.max(1.6, Math.min(4, 40 / Math.sqrt(n + 1)));
    const dots = (from: number, to: number, color: string): void => {
      const p = new Path2D();
      for (let v = from; v < to; v++) {
        const X = xy[2 * v] as number;
        const Y = xy[2 * v + 1] as number;
        if (!Number.isFinite(X) || !Number.isFinite(Y)) continue;
        p.moveTo(X + r, Y);
        p.arc(X, Y, r, 0, 2 * Math.PI);
      }
      ctx.fillStyle = color;
      ctx.fill(p);
    };
    if (this.layers.steiner && mesh) dots(numInput, n, COLORS.steiner);
    if (this.layers.points) dots(0, Math.min(numInput, n), COLORS.input);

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
      ctx.strokeStyle = COLORS.changed;
      ctx.lineWidth = 1.6;
      ctx.stroke(p);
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
      ctx.strokeStyle = COLORS.marker;
      ctx.lineWidth = m.selected ? 2.5 : 1.6;
      ctx.stroke();
    }
    this.onDraw?.();
  }
}

/** World point of a screen position (exported for hit tests). */
export function worldAt(cam: Camera, x: number, y: number): { x: number; y: number } {
  const w = cam.toWorld(screen(x, y));
  return { x: w.x, y: w.y };
}

export { world };
