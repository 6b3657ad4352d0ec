import { describe, expect, it } from 'vitest';
import { Camera, boundsOf, screen, world } from '../../web/src/render/camera';

describe('Camera', () => {
  it('flips y: larger world y is higher on screen', () => {
    const c = new Camera();
    c.resize(200, 100);
    c.fit({ minX: 0, minY: 0, maxX: 10, maxY: 10 }, 0);
    const lo = c.toScreen(world(5, 0));
    const hi = c.toScreen(world(5, 10));
    expect(hi.y).toBeLessThan(lo.y);
    expect(lo.y).toBeCloseTo(100);
    expect(hi.y).toBeCloseTo(0);
  });

  it('fit shows the whole box with the margin and centres it', () => {
    const c = new Camera();
    c.resize(400, 300);
    c.fit({ minX: -1_000_000, minY: 0, maxX: 1_000_000, maxY: 500_000 }, 20);
    const a = c.toScreen(world(-1_000_000, 0));
    const b = c.toScreen(world(1_000_000, 500_000));
    expect(a.x).toBeCloseTo(20);
    expect(b.x).toBeCloseTo(380);
    expect((a.y + b.y) / 2).toBeCloseTo(150);
  });

  it('toWorld inverts toScreen', () => {
    const c = new Camera();
    c.resize(640, 480);
    c.fit({ minX: 3, minY: -7, maxX: 90, maxY: 40 });
    c.pan(13, -4);
    const w = c.toWorld(c.toScreen(world(17.25, -3.5)));
    expect(w.x).toBeCloseTo(17.25, 9);
    expect(w.y).toBeCloseTo(-3.5, 9);
  });

  it('zoomAt keeps the world point under the pointer fixed', () => {
    const c = new Camera();
    c.resize(500, 500);
    c.fit({ minX: 0, minY: 0, maxX: 100, maxY: 100 });
    const at = screen(123, 321);
    const before = c.toWorld(at);
    c.zoomAt(at, 3.7);
    const after = c.toWorld(at);
    expect(after.x).toBeCloseTo(before.x, 9);
    expect(after.y).toBeCloseTo(before.y, 9);
    expect(c.scale).toBeGreaterThan(0);
  });

  it('pan moves the picture with the pointer', () => {
    const c = new Camera();
    c.resize(100, 100);
    c.fit({ minX: 0, minY: 0, maxX: 10, maxY: 10 });
    const p = world(5, 5);
    const s0 = c.toScreen(p);
    c.pan(10, 20);
    const s1 = c.toScreen(p);
    expect(s1.x - s0.x).toBeCloseTo(10);
    expect(s1.y - s0.y).toBeCloseTo(20);
  });

  it('transform agrees with toScreen including devicePixelRatio', () => {
    const c = new Camera();
    c.resize(300, 200);
    c.fit({ minX: 1, minY: 2, maxX: 30, maxY: 20 });
    const [a, , , d, e, f] = c.transform(2);
    const p = world(7, 11);
    const s = c.toScreen(p);
    expect(a * p.x + e).toBeCloseTo(2 * s.x);
    expect(d * p.y + f).toBeCloseTo(2 * s.y);
  });
});

describe('boundsOf', () => {
  it('skips NaN (dead vertex) entries', () => {
    expect(boundsOf(new Float64Array([1, 2, Number.NaN, Number.NaN, -3, 5]))).toEqual({ minX: -3, minY: 2, maxX: 1, maxY: 5 });
    expect(boundsOf(new Float64Array())).toBeUndefined();
  });
});
