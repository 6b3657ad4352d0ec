import { afterEach, beforeAll, beforeEach, describe, expect, it, vi } from 'vitest';
import { type Scene, type View, toScreenX, toScreenY } from '../../web/src/render/draw';
import { LARGE_MESH_TRIANGLES } from '../../web/src/render/messages';
import { Painter, SETTLE_MS, type Surface, cacheTransform } from '../../web/src/render/painter';
import { FakePath, type Op, fakeCtx } from './fake-canvas';

beforeAll(() => {
  (globalThis as unknown as { Path2D: unknown }).Path2D = FakePath;
});
beforeEach(() => {
  vi.useFakeTimers();
});
afterEach(() => {
  vi.useRealTimers();
});

/** A strip of `n` right triangles: small below LARGE_MESH_TRIANGLES, large above. */
function strip(n: number): Scene {
  const m = Math.ceil(n / 2) + 1;
  const pos = new Float64Array(4 * m);
  for (let i = 0; i < m; i++) pos.set([i, 0, i, 1], 4 * i);
  const tri = new Uint32Array(3 * n);
  for (let t = 0; t < n; t++) {
    const i = Math.floor(t / 2);
    tri.set(t % 2 === 0 ? [2 * i, 2 * i + 2, 2 * i + 3] : [2 * i, 2 * i + 3, 2 * i + 1], 3 * t);
  }
  return {
    points: pos.slice(0, 8),
    boundary: new Uint32Array([0, 2, 3, 1]),
    constraints: new Uint32Array([]),
    mesh: { positions: pos, numInput: 4, triangles: tri },
    markers: [],
  };
}

function surface(): Surface & { ops: Op[] } {
  const { ctx, ops } = fakeCtx();
  return { canvas: { width: 0, height: 0 }, ctx, ops };
}

function setup() {
  const target = surface();
  const caches: (Surface & { ops: Op[] })[] = [];
  const drawn: number[] = [];
  const painter = new Painter(target, {
    raf: (cb) => setTimeout(cb, 0),
    makeCache: (w, h) => {
      const c = surface();
      c.canvas.width = w;
      c.canvas.height = h;
      caches.push(c);
      return c;
    },
    drawn: (frames) => drawn.push(frames),
    error: (m) => {
      throw new Error(m);
    },
  });
  return { painter, target, caches, drawn };
}

const view: View = { cx: 10, cy: 0.5, scale: 30, width: 400, height: 300, dpr: 2 };
const strokes = (ops: Op[]) => ops.filter((o) => o.op === 'stroke').length;

describe('cacheTransform', () => {
  it('puts every world point of the old frame where the new view draws it', () => {
    const views: View[] = [
      view,
      { ...view, cx: 13.25, cy: -2 },
      { ...view, scale: 75, cx: 9 },
      { ...view, scale: 7.5, cy: 4, dpr: 1 },
    ];
    for (const from of views) {
      for (const to of views) {
        if (from.dpr !== to.dpr) continue;
        const [k, tx, ty] = cacheTransform(from, to);
        for (const [x, y] of [[0, 0], [10, 0.5], [-3, 7], [25, -1]] as const) {
          const X = toScreenX(from, x) * from.dpr;
          const Y = toScreenY(from, y) * from.dpr;
          expect(k * X + tx).toBeCloseTo(toScreenX(to, x) * to.dpr, 6);
          expect(k * Y + ty).toBeCloseTo(toScreenY(to, y) * to.dpr, 6);
        }
      }
    }
  });
});

describe('Painter', () => {
  it('draws small scenes directly, every frame, without a cache', () => {
    const { painter, target, caches, drawn } = setup();
    painter.setView(view);
    painter.setScene(strip(10), true);
    vi.runAllTimers();
    painter.setView({ ...view, cx: 11 });
    vi.runAllTimers();
    expect(caches).toHaveLength(0);
    expect(drawn).toEqual([1, 2]);
    expect(target.ops.filter((o) => o.op === 'drawImage')).toHaveLength(0);
    expect(strokes(target.ops)).toBeGreaterThanOrEqual(2);
  });

  it('moves the cached frame of a large mesh while the camera moves, and draws it exactly once it rests', () => {
    const { painter, target, caches } = setup();
    painter.setView(view);
    painter.setScene(strip(LARGE_MESH_TRIANGLES + 10), true);
    vi.advanceTimersByTime(1);
    expect(caches).toHaveLength(1);
    const cache = caches[0]!;
    const exact = strokes(cache.ops);
    expect(exact).toBeGreaterThan(0);
    expect(strokes(target.ops)).toBe(0);

    // Pan and zoom: the cache is shown moved, nothing is re-stroked.
    const moved: View = { ...view, cx: 12, scale: 45 };
    painter.setView(moved);
    vi.advanceTimersByTime(1);
    expect(strokes(cache.ops)).toBe(exact);
    const [k, tx, ty] = cacheTransform(view, moved);
    const t = target.ops.filter((o) => o.op === 'setTransform').map((o) => o.args);
    expect(t).toContainEqual([k, 0, 0, k, tx, ty]);

    // At rest, one exact frame for the new view.
    vi.advanceTimersByTime(SETTLE_MS + 20);
    expect(strokes(cache.ops)).toBe(2 * exact);
  });

  it('redraws only the highlight over a large cached frame when the hover moves', () => {
    const { painter, target, caches } = setup();
    painter.setView(view);
    painter.setScene(strip(LARGE_MESH_TRIANGLES + 10), true);
    vi.advanceTimersByTime(1);
    const cache = caches[0]!;
    const exact = strokes(cache.ops);
    painter.setHighlight([0, 0, 1, 0, 1, 1]);
    vi.advanceTimersByTime(1);
    expect(strokes(cache.ops)).toBe(exact);
    expect(strokes(target.ops)).toBe(1);
    expect(target.ops.filter((o) => o.op === 'drawImage').length).toBeGreaterThanOrEqual(2);
    // A new scene (a solver snapshot) is drawn exactly again.
    painter.setScene(strip(LARGE_MESH_TRIANGLES + 12), true);
    vi.advanceTimersByTime(1);
    expect(strokes(cache.ops)).toBe(2 * exact);
  });
});
