// The canvas front end on the main thread: camera, pan/zoom input, resize, and a drawing
// backend. With OffscreenCanvas (the normal case) the canvas is transferred to a render worker
// and every frame is rasterised there, so the main thread only handles input and the page;
// without it (old browsers, or `?render=main`) the same drawScene runs here on rAF.

import { type Bounds, Camera, boundsOf, screen } from './camera';
import { ALL_LAYERS, type Highlight, type Layers, type Palette, type Scene, type View } from './draw';
import type { RenderReply, RenderRequest } from './messages';
import { Painter } from './painter';

export type { Layers, Marker, Mesh, Scene } from './draw';

export type RenderMode = 'offscreen' | 'main';

interface Backend {
  readonly mode: RenderMode;
  scene(scene: Scene | undefined, immediate: boolean): void;
  view(view: View): void;
  layers(layers: Layers): void;
  palette(p: Palette): void;
  highlight(h: Highlight): void;
}

/** Draws in a render worker on the transferred canvas. */
class WorkerBackend implements Backend {
  readonly mode = 'offscreen';
  constructor(
    private readonly worker: Worker,
    canvas: OffscreenCanvas,
    view: View,
  ) {
    this.send({ type: 'init', canvas, view }, [canvas]);
  }
  private send(m: RenderRequest, transfer: Transferable[] = []): void {
    this.worker.postMessage(m, transfer);
  }
  scene(scene: Scene | undefined, immediate: boolean): void {
    // Copied (structured clone), not transferred: the page keeps the mesh for hover and export.
    this.send({ type: 'scene', scene, immediate });
  }
  view(view: View): void {
    this.send({ type: 'view', view });
  }
  layers(layers: Layers): void {
    this.send({ type: 'layers', layers });
  }
  palette(palette: Palette): void {
    this.send({ type: 'palette', palette });
  }
  highlight(highlight: Highlight): void {
    this.send({ type: 'highlight', highlight });
  }
}

/** Fallback: draws on the main thread with the same frame loop as the render worker. */
class MainBackend implements Backend {
  readonly mode = 'main';
  private readonly painter: Painter;
  onDrawn: ((frames: number, ms: number) => void) | undefined;
  onError: ((message: string) => void) | undefined;

  constructor(canvas: HTMLCanvasElement) {
    const ctx = canvas.getContext('2d', { alpha: false });
    if (!ctx) throw new Error('2D canvas is not available');
    this.painter = new Painter(
      { canvas, ctx },
      {
        raf: (cb) => requestAnimationFrame(() => cb()),
        makeCache: (w, h) => {
          const c = document.createElement('canvas');
          c.width = w;
          c.height = h;
          const cctx = c.getContext('2d', { alpha: false });
          return cctx ? { canvas: c, ctx: cctx } : undefined;
        },
        drawn: (frames, ms) => this.onDrawn?.(frames, ms),
        error: (message) => this.onError?.(`drawing failed: ${message}`),
      },
    );
  }
  scene(scene: Scene | undefined, immediate: boolean): void {
    this.painter.setScene(scene, immediate);
  }
  view(view: View): void {
    this.painter.setView(view);
  }
  layers(layers: Layers): void {
    this.painter.setLayers(layers);
  }
  palette(p: Palette): void {
    this.painter.setPalette(p);
  }
  highlight(h: Highlight): void {
    this.painter.setHighlight(h);
  }
}

/** Whether this browser can draw in a worker (and the page did not ask for the fallback). */
export function offscreenSupported(win: {
  OffscreenCanvas?: unknown;
  HTMLCanvasElement?: { prototype: object };
  location?: { search: string };
}): boolean {
  if (win.location && /(?:^|[?&])render=main(?:&|$)/.test(win.location.search)) return false;
  return (
    typeof win.OffscreenCanvas === 'function' &&
    !!win.HTMLCanvasElement &&
    'transferControlToOffscreen' in win.HTMLCanvasElement.prototype
  );
}

export class Renderer {
  readonly camera = new Camera();
  private layerState: Layers = { ...ALL_LAYERS };
  private scene: Scene | undefined;
  private readonly backend: Backend;
  private dpr = 1;
  private fitted = false;
  private viewFrame = 0;
  /** last pointer position over the canvas (CSS px), to re-read the world point after a camera change */
  private pointerAt: { x: number; y: number } | undefined;
  /** called with the world coordinates under the pointer (or undefined when it leaves) */
  onPointer: ((x: number, y: number) => void) | undefined;
  onLeave: (() => void) | undefined;
  /** frames drawn so far (from whichever backend draws) and the last one's drawing time (ms) */
  onDrawn: ((frames: number, ms: number) => void) | undefined;
  /** called after any camera change (pan, zoom, fit, resize) */
  onView: (() => void) | undefined;
  /** drawing problems (render worker errors) */
  onError: ((message: string) => void) | undefined;

  constructor(private readonly canvas: HTMLCanvasElement) {
    this.measure();
    let backend: Backend | undefined;
    if (offscreenSupported(window as never)) {
      try {
        const worker = new Worker(new URL('./render.worker.ts', import.meta.url), {
          type: 'module',
          name: 'render',
        });
        const off = canvas.transferControlToOffscreen();
        const wb = new WorkerBackend(worker, off, this.view());
        worker.onmessage = (ev: MessageEvent<RenderReply>) => {
          const r = ev.data;
          if (r.type === 'drawn') this.onDrawn?.(r.frames, r.ms);
          else this.onError?.(`drawing failed: ${r.message}`);
        };
        worker.onerror = (ev) => {
          // The canvas now belongs to the dead worker; say so rather than show a frozen picture.
          this.onError?.(`the render worker failed (${ev.message || 'unknown error'}); reload the page, or add ?render=main`);
        };
        backend = wb;
      } catch (err) {
        console.warn(`OffscreenCanvas unavailable, drawing on the main thread: ${String(err)}`);
        backend = undefined;
      }
    }
    if (!backend) {
      const mb = new MainBackend(canvas);
      mb.onDrawn = (n, ms) => this.onDrawn?.(n, ms);
      mb.onError = (message) => this.onError?.(message);
      backend = mb;
    }
    this.backend = backend;
    canvas.dataset['render'] = backend.mode;
    new ResizeObserver(() => this.resize()).observe(canvas);
    this.backend.view(this.view());
    this.installInput();
  }

  get mode(): RenderMode {
    return this.backend.mode;
  }

  get layers(): Readonly<Layers> {
    return this.layerState;
  }

  setLayer(key: keyof Layers, on: boolean): void {
    this.layerState = { ...this.layerState, [key]: on };
    this.backend.layers(this.layerState);
  }

  setPalette(p: Palette): void {
    this.backend.palette(p);
  }

  setHighlight(h: Highlight): void {
    this.backend.highlight(h);
  }

  /** The current camera in drawing terms. */
  view(): View {
    const c = this.camera;
    return { cx: c.cx, cy: c.cy, scale: c.scale, width: c.width, height: c.height, dpr: this.dpr };
  }

  setScene(scene: Scene | undefined, refit: boolean, immediate = refit): void {
    this.scene = scene;
    if (refit || !this.fitted) this.fitCamera();
    this.backend.scene(scene, immediate);
  }

  bounds(): Bounds | undefined {
    return this.scene ? boundsOf(this.scene.points) : undefined;
  }

  private fitCamera(): void {
    const b = this.bounds();
    if (!b) return;
    this.camera.fit(b, Math.min(64, Math.max(16, Math.min(this.camera.width, this.camera.height) * 0.08)));
    this.fitted = true;
    this.viewChanged();
  }

  fit(): void {
    this.fitCamera();
  }

  /** Zooms by `factor` about the centre of the view (keyboard shortcuts). */
  zoom(factor: number): void {
    this.camera.zoomAt(screen(this.camera.width / 2, this.camera.height / 2), factor);
    this.viewChanged();
  }

  /** Moves the view by (dx, dy) CSS pixels (keyboard shortcuts). */
  pan(dx: number, dy: number): void {
    this.camera.pan(dx, dy);
    this.viewChanged();
  }

  /** Centres on (x, y) showing about `span` world units across the smaller side. */
  focus(x: number, y: number, span: number): void {
    this.camera.cx = x;
    this.camera.cy = y;
    this.camera.scale = Math.min(this.camera.width, this.camera.height) / Math.max(span, 1e-9);
    this.viewChanged();
  }

  /** Redraw with the current state (e.g. after a layer change in the fallback). */
  requestDraw(): void {
    this.backend.view(this.view());
  }

  /** Camera changes are sent at most once per animation frame. */
  private viewChanged(): void {
    this.onView?.();
    // The pointer did not move but the world under it did (zoom key, fit, resize).
    if (this.pointerAt) {
      const w = this.camera.toWorld(screen(this.pointerAt.x, this.pointerAt.y));
      this.onPointer?.(w.x, w.y);
    }
    if (this.viewFrame !== 0) return;
    this.viewFrame = requestAnimationFrame(() => {
      this.viewFrame = 0;
      this.backend.view(this.view());
    });
  }

  private measure(): void {
    const rect = this.canvas.getBoundingClientRect();
    this.dpr = window.devicePixelRatio || 1;
    this.camera.resize(rect.width, rect.height);
  }

  private resize(): void {
    this.measure();
    if (!this.fitted && this.scene) this.fitCamera();
    this.viewChanged();
  }

  private installInput(): void {
    const c = this.canvas;
    // Active pointers (mouse: one; touch: one finger pans, two pinch-zoom about their midpoint).
    const down = new Map<number, { x: number; y: number }>();
    const mid = (): { x: number; y: number; d: number } => {
      const ps = [...down.values()];
      const a = ps[0] ?? { x: 0, y: 0 };
      const b = ps[1] ?? a;
      return { x: (a.x + b.x) / 2, y: (a.y + b.y) / 2, d: Math.hypot(a.x - b.x, a.y - b.y) };
    };
    let gesture: { x: number; y: number; d: number } | undefined;
    c.addEventListener('pointerdown', (e) => {
      if (e.pointerType === 'mouse' && e.button !== 0) return;
      down.set(e.pointerId, { x: e.clientX, y: e.clientY });
      gesture = mid();
      c.setPointerCapture(e.pointerId);
      c.classList.add('dragging');
    });
    c.addEventListener('pointermove', (e) => {
      const r = c.getBoundingClientRect();
      const p = down.get(e.pointerId);
      if (p && gesture) {
        p.x = e.clientX;
        p.y = e.clientY;
        const g = mid();
        this.camera.pan(g.x - gesture.x, g.y - gesture.y);
        if (down.size >= 2 && gesture.d > 0 && g.d > 0) {
          this.camera.zoomAt(screen(g.x - r.left, g.y - r.top), g.d / gesture.d);
        }
        gesture = g;
        this.viewChanged();
      }
      this.pointerAt = { x: e.clientX - r.left, y: e.clientY - r.top };
      const w = this.camera.toWorld(screen(this.pointerAt.x, this.pointerAt.y));
      this.onPointer?.(w.x, w.y);
    });
    c.addEventListener('pointerleave', () => {
      this.pointerAt = undefined;
      this.onLeave?.();
    });
    const end = (e: PointerEvent): void => {
      if (!down.delete(e.pointerId)) return;
      gesture = down.size > 0 ? mid() : undefined;
      if (down.size === 0) c.classList.remove('dragging');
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
        this.viewChanged();
      },
      { passive: false },
    );
    c.addEventListener('dblclick', () => this.fit());
  }
}
