import { beforeAll, describe, expect, it } from 'vitest';
import { ALL_LAYERS, DARK, LIGHT, ScreenBuffer, type Scene, type View, drawScene } from '../../web/src/render/draw';
import { offscreenSupported } from '../../web/src/render/renderer';
import { FakePath, fakeCtx } from './fake-canvas';

beforeAll(() => {
  (globalThis as unknown as { Path2D: unknown }).Path2D = FakePath;
});

// A 2x1 rectangle split into two triangles by the diagonal 0-2; triangle 1 "obtuse".
const scene: Scene = {
  points: new Float64Array([0, 0, 2, 0, 2, 1, 0, 1]),
  boundary: new Uint32Array([0, 1, 2, 3]),
  constraints: new Uint32Array([]),
  mesh: {
    positions: new Float64Array([0, 0, 2, 0, 2, 1, 0, 1, 1, 0.5]),
    numInput: 4,
    triangles: new Uint32Array([0, 1, 2, 0, 2, 3]),
    obtuse: new Uint8Array([0, 2]),
    constrained: new Uint32Array([0, 1, 1, 2, 2, 3, 3, 0]),
  },
  markers: [],
};
const view: View = { cx: 1, cy: 0.5, scale: 100, width: 300, height: 200, dpr: 2 };

describe('drawScene', () => {
  it('clears with the palette background over the whole device-pixel canvas', () => {
    const { ctx, ops } = fakeCtx();
    drawScene(ctx, view, scene, ALL_LAYERS, DARK, new ScreenBuffer());
    const clear = ops.find((o) => o.op === 'fillRect');
    expect(clear?.style).toBe(DARK.background);
    expect(clear?.args).toEqual([0, 0, 600, 400]);
  });

  it('strokes each triangle edge once and fills only the obtuse triangles', () => {
    const { ctx, ops } = fakeCtx();
    drawScene(ctx, view, scene, ALL_LAYERS, LIGHT, new ScreenBuffer());
    const edges = ops.find((o) => o.op === 'stroke' && o.style === LIGHT.edge);
    expect(edges?.path?.segments).toBe(5); // 4 boundary sides + the diagonal
    const obtuse = ops.find((o) => o.op === 'fill' && o.style === LIGHT.obtuse);
    expect(obtuse?.path?.closes).toBe(1);
    // One Steiner dot (vertex 4) and four input dots.
    expect(ops.find((o) => o.op === 'fill' && o.style === LIGHT.steiner)?.path?.arcs).toBe(1);
    expect(ops.find((o) => o.op === 'fill' && o.style === LIGHT.input)?.path?.arcs).toBe(4);
  });

  it('honours layer toggles and draws the hovered triangle', () => {
    const { ctx, ops } = fakeCtx();
    const layers = { ...ALL_LAYERS, triangles: false, obtuse: false, steiner: false, boundary: false };
    drawScene(ctx, view, scene, layers, LIGHT, new ScreenBuffer(), [0, 0, 2, 0, 2, 1]);
    expect(ops.some((o) => o.style === LIGHT.edge)).toBe(false);
    expect(ops.some((o) => o.style === LIGHT.obtuse)).toBe(false);
    expect(ops.some((o) => o.style === LIGHT.steiner)).toBe(false);
    expect(ops.some((o) => o.style === LIGHT.boundary)).toBe(false);
    const hover = ops.filter((o) => o.style === LIGHT.hover);
    expect(hover.map((o) => o.op).sort()).toEqual(['fill', 'stroke']);
  });

  it('large meshes: only segments on screen are stroked, and dots become squares', () => {
    // A strip of 2 x 1,600 unit right triangles (over LARGE_MESH_TRIANGLES).
    const m = 1601;
    const pos = new Float64Array(4 * m);
    for (let i = 0; i < m; i++) pos.set([i, 0, i, 1], 4 * i);
    const tri: number[] = [];
    for (let i = 0; i + 1 < m; i++) tri.push(2 * i, 2 * i + 2, 2 * i + 3, 2 * i, 2 * i + 3, 2 * i + 1);
    const large: Scene = {
      points: pos.slice(0, 8),
      boundary: new Uint32Array([]),
      constraints: new Uint32Array([]),
      mesh: { positions: pos, numInput: 0, triangles: new Uint32Array(tri) },
      markers: [],
    };
    const edgesOf = (v: View) => {
      const { ctx, ops } = fakeCtx();
      drawScene(ctx, v, large, ALL_LAYERS, LIGHT, new ScreenBuffer());
      return ops.find((o) => o.op === 'stroke' && o.style === LIGHT.edge)?.path?.segments ?? 0;
    };
    // Every inner edge is listed once per direction without `constrained`: 2 per inner edge.
    const all = edgesOf({ cx: 800, cy: 0.5, scale: 1.3, width: 2200, height: 100, dpr: 1 });
    expect(all).toBeGreaterThan(2 * 3 * 1600 * 0.9);
    // Zoomed on units 0-3: a few dozen segments at most.
    const near = edgesOf({ cx: 1.5, cy: 0.5, scale: 100, width: 300, height: 200, dpr: 1 });
    expect(near).toBeGreaterThan(0);
    expect(near).toBeLessThan(60);
    const { ctx, ops } = fakeCtx();
    drawScene(ctx, { cx: 800, cy: 0.5, scale: 1.3, width: 2200, height: 100, dpr: 1 }, large, ALL_LAYERS, LIGHT, new ScreenBuffer());
    const dots = ops.find((o) => o.op === 'fill' && o.style === LIGHT.steiner)?.path;
    expect(dots?.arcs).toBe(0);
    expect(dots?.segments).toBeGreaterThan(0);
  });

  it('maps world to device space with y up (screen buffer)', () => {
    const xy = new ScreenBuffer().fill(new Float64Array([1, 0.5, 2, 1]), view);
    expect([xy[0], xy[1]]).toEqual([150, 100]);
    expect([xy[2], xy[3]]).toEqual([250, 50]);
  });
});

describe('offscreenSupported', () => {
  class Off {}
  const proto = { transferControlToOffscreen() {} };
  it('needs OffscreenCanvas and transferControlToOffscreen', () => {
    expect(offscreenSupported({ OffscreenCanvas: Off, HTMLCanvasElement: { prototype: proto } })).toBe(true);
    expect(offscreenSupported({ HTMLCanvasElement: { prototype: proto } })).toBe(false);
    expect(offscreenSupported({ OffscreenCanvas: Off, HTMLCanvasElement: { prototype: {} } })).toBe(false);
  });
  it('?render=main forces the main-thread fallback', () => {
    const win = { OffscreenCanvas: Off, HTMLCanvasElement: { prototype: proto } };
    expect(offscreenSupported({ ...win, location: { search: '?render=main' } })).toBe(false);
    expect(offscreenSupported({ ...win, location: { search: '?x=1&render=main' } })).toBe(false);
    expect(offscreenSupported({ ...win, location: { search: '?render=offscreen' } })).toBe(true);
  });
});
