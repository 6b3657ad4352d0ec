// World (CG:SHOP coordinates, y up) <-> screen (CSS pixels, y down). The y flip happens here and
// nowhere else. Pure, unit-tested.

export type WorldPoint = { readonly x: number; readonly y: number; readonly __space: 'world' };
export type ScreenPoint = { readonly x: number; readonly y: number; readonly __space: 'screen' };

export const world = (x: number, y: number): WorldPoint => ({ x, y }) as WorldPoint;
export const screen = (x: number, y: number): ScreenPoint => ({ x, y }) as ScreenPoint;

export interface Bounds {
  minX: number;
  minY: number;
  maxX: number;
  maxY: number;
}

export function boundsOf(xy: ArrayLike<number>): Bounds | undefined {
  let minX = Infinity;
  let minY = Infinity;
  let maxX = -Infinity;
  let maxY = -Infinity;
  for (let i = 0; i + 1 < xy.length; i += 2) {
    const x = xy[i] as number;
    const y = xy[i + 1] as number;
    if (!Number.isFinite(x) || !Number.isFinite(y)) continue;
    if (x < minX) minX = x;
    if (x > maxX) maxX = x;
    if (y < minY) minY = y;
    if (y > maxY) maxY = y;
  }
  return minX <= maxX ? { minX, minY, maxX, maxY } : undefined;
}

export class Camera {
  /** world point shown at the centre of the view */
  cx = 0;
  cy = 0;
  /** CSS pixels per world unit */
  scale = 1;
  /** viewport size in CSS pixels */
  width = 1;
  height = 1;

  resize(width: number, height: number): void {
    this.width = Math.max(1, width);
    this.height = Math.max(1, height);
  }

  toScreen(p: WorldPoint): ScreenPoint {
    return screen(this.width / 2 + (p.x - this.cx) * this.scale, this.height / 2 - (p.y - this.cy) * this.scale);
  }

  toWorld(p: ScreenPoint): WorldPoint {
    return world(this.cx + (p.x - this.width / 2) / this.scale, this.cy - (p.y - this.height / 2) / this.scale);
  }

  /** Shows `b` with `margin` CSS pixels around it. */
  fit(b: Bounds, margin = 24): void {
    const w = Math.max(b.maxX - b.minX, 1e-9);
    const h = Math.max(b.maxY - b.minY, 1e-9);
    const sx = Math.max(1, this.width - 2 * margin) / w;
    const sy = Math.max(1, this.height - 2 * margin) / h;
    this.scale = Math.min(sx, sy);
    this.cx = (b.minX + b.maxX) / 2;
    this.cy = (b.minY + b.maxY) / 2;
  }

  /** Moves the view by a drag of (dx, dy) CSS pixels. */
  pan(dx: number, dy: number): void {
    this.cx -= dx / this.scale;
    this.cy += dy / this.scale;
  }

  /** Zooms by `factor` keeping the world point under `at` fixed on screen. */
  zoomAt(at: ScreenPoint, factor: number): void {
    const before = this.toWorld(at);
    this.scale = Math.min(Math.max(this.scale * factor, 1e-12), 1e12);
    const after = this.toWorld(at);
    this.cx += before.x - after.x;
    this.cy += before.y - after.y;
  }

  /** Affine map for CanvasRenderingContext2D.setTransform (device pixels, dpr included). */
  transform(dpr: number): [number, number, number, number, number, number] {
    const s = this.scale * dpr;
    return [s, 0, 0, -s, (this.width / 2 - this.cx * this.scale) * dpr, (this.height / 2 + this.cy * this.scale) * dpr];
  }
}
