// The frame loop both drawing backends share (the render worker on an OffscreenCanvas, the page
// itself without one): the drawing state, frames coalesced to one per animation frame, solver
// snapshots of large meshes capped at LARGE_MESH_FPS, and for large meshes a cached frame.
//
// A large mesh (over LARGE_MESH_TRIANGLES triangles, or as many points) takes tens of ms to
// draw, more than a 60 Hz frame, so panning and zooming it would drop frames. Its frames are
// drawn without the hover highlight into a cache canvas; while only the camera moves, the cache
// is shown moved and scaled to the new view (cheap), the highlight drawn on top, and the exact
// frame is drawn once the camera has rested for SETTLE_MS.

import {
  ALL_LAYERS,
  type Highlight,
  LIGHT,
  type Layers,
  type Palette,
  type Scene,
  ScreenBuffer,
  type View,
  drawHighlight,
  drawScene,
  isLarge,
} from './draw';
import { LARGE_MESH_FPS } from './messages';

type Ctx2D = CanvasRenderingContext2D | OffscreenCanvasRenderingContext2D;

/** A canvas and its 2D context. */
export interface Surface {
  canvas: { width: number; height: number };
  ctx: Ctx2D;
}

/** After the camera has rested this long, a moved cached frame is replaced by an exact one. */
export const SETTLE_MS = 120;

export interface PainterHost {
  /** runs `cb` before the next repaint */
  raf(cb: () => void): void;
  /** a canvas of this size to cache frames in (undefined: no cache; every frame is drawn) */
  makeCache(width: number, height: number): Surface | undefined;
  /** a frame was drawn: the frame count and how long it took (ms) */
  drawn(frames: number, ms: number): void;
  /** drawing threw (the next frame tries again) */
  error(message: string): void;
}

/**
 * The similarity that moves a frame drawn for view `from` to view `to` (same canvas size):
 * device pixel X of the old frame goes to `k·X + tx` (and Y to `k·Y + ty`). The world point
 * under CSS pixel X was `from.cx + (X − W/2) / from.scale`, now drawn at
 * `W/2 + (that − to.cx) · to.scale`.
 */
export function cacheTransform(from: View, to: View): [k: number, tx: number, ty: number] {
  const k = to.scale / from.scale;
  const tx = to.width / 2 + (from.cx - to.cx) * to.scale - (to.width / 2) * k;
  const ty = to.height / 2 - (from.cy - to.cy) * to.scale - (to.height / 2) * k;
  return [k, tx * to.dpr, ty * to.dpr];
}


export class Painter {
  private view: View = { cx: 0, cy: 0, scale: 1, width: 1, height: 1, dpr: 1 };
  private scene: Scene | undefined;
  private layers: Layers = { ...ALL_LAYERS };
  private palette: Palette = LIGHT;
  private highlight: Highlight;
  private readonly buf = new ScreenBuffer();
  private pending = false;
  private capTimer: ReturnType<typeof setTimeout> | undefined;
  private settleTimer: ReturnType<typeof setTimeout> | undefined;
  private lastDraw = -Infinity;
  private frames = 0;
  private cache: Surface | undefined;
  /** the view the cached frame was drawn for; undefined: no valid cached frame */
  private cachedView: View | undefined;

  constructor(
    private readonly target: Surface,
    private readonly host: PainterHost,
  ) {}

  setScene(scene: Scene | undefined, immediate: boolean): void {
    this.scene = scene;
    this.cachedView = undefined;
    this.request(!immediate && isLarge(scene));
  }
  setView(view: View): void {
    this.view = view;
    this.request(false);
  }
  setLayers(layers: Layers): void {
    this.layers = layers;
    this.cachedView = undefined;
    this.request(false);
  }
  setPalette(palette: Palette): void {
    this.palette = palette;
    this.cachedView = undefined;
    this.request(false);
  }
  setHighlight(highlight: Highlight): void {
    this.highlight = highlight;
    this.request(false);
  }

  private request(capped: boolean): void {
    if (this.pending) return;
    if (capped) {
      if (this.capTimer !== undefined) return;
      const wait = this.lastDraw + 1000 / LARGE_MESH_FPS - performance.now();
      if (wait > 0) {
        this.capTimer = setTimeout(() => {
          this.capTimer = undefined;
          this.request(false);
        }, wait);
        return;
      }
    }
    this.pending = true;
    this.host.raf(() => {
      this.pending = false;
      this.draw();
    });
  }

  private draw(): void {
    const start = performance.now();
    this.lastDraw = start;
    const v = this.view;
    const w = Math.max(1, Math.round(v.width * v.dpr));
    const h = Math.max(1, Math.round(v.height * v.dpr));
    const { canvas, ctx } = this.target;
    if (canvas.width !== w || canvas.height !== h) {
      canvas.width = w;
      canvas.height = h;
      this.cachedView = undefined;
    }
    try {
      if (!isLarge(this.scene)) {
        drawScene(ctx, v, this.scene, this.layers, this.palette, this.buf, this.highlight);
      } else {
        this.drawLarge(w, h);
      }
    } catch (err) {
      this.cachedView = undefined;
      this.host.error(err instanceof Error ? err.message : String(err));
      return;
    }
    this.frames++;
    this.host.drawn(this.frames, performance.now() - start);
  }

  /** A large mesh: the cached frame, moved to the current view if the camera moved (then an
   * exact frame once it rests), with the highlight on top. */
  private drawLarge(w: number, h: number): void {
    const v = this.view;
    const { ctx } = this.target;
    if (!this.cache || this.cache.canvas.width !== w || this.cache.canvas.height !== h) {
      this.cache = this.host.makeCache(w, h);
      this.cachedView = undefined;
    }
    const cache = this.cache;
    if (!cache) {
      drawScene(ctx, v, this.scene, this.layers, this.palette, this.buf, this.highlight);
      return;
    }
    const c = this.cachedView;
    const same = c !== undefined && c.cx === v.cx && c.cy === v.cy && c.scale === v.scale && c.dpr === v.dpr;
    if (c === undefined) {
      drawScene(cache.ctx, v, this.scene, this.layers, this.palette, this.buf);
      this.cachedView = { ...v };
    }
    ctx.setTransform(1, 0, 0, 1, 0, 0);
    if (c === undefined || same) {
      ctx.drawImage(cache.canvas as CanvasImageSource, 0, 0);
    } else {
      const [k, tx, ty] = cacheTransform(c, v);
      ctx.fillStyle = this.palette.background;
      ctx.fillRect(0, 0, w, h);
      ctx.setTransform(k, 0, 0, k, tx, ty);
      ctx.drawImage(cache.canvas as CanvasImageSource, 0, 0);
      if (this.settleTimer !== undefined) clearTimeout(this.settleTimer);
      this.settleTimer = setTimeout(() => {
        this.settleTimer = undefined;
        this.cachedView = undefined;
        this.request(false);
      }, SETTLE_MS);
    }
    ctx.setTransform(v.dpr, 0, 0, v.dpr, 0, 0);
    drawHighlight(ctx, v, this.highlight, this.palette);
  }
}
