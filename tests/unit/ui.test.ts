import { describe, expect, it } from 'vitest';
import { ALL_LAYERS, DARK, LIGHT, type Scene } from '../../web/src/render/draw';
import { sceneToSvg } from '../../web/src/render/svg';
import { SHORTCUTS, actionFor } from '../../web/src/ui/shortcuts';
import { THEME_KEY, initialTheme, otherTheme, saveTheme, storedTheme } from '../../web/src/ui/theme';

describe('keyboard shortcuts', () => {
  it('maps keys to actions, each key to one action', () => {
    expect(actionFor({ key: '?' })).toBe('help');
    expect(actionFor({ key: ' ' })).toBe('run');
    expect(actionFor({ key: 'f' })).toBe('fit');
    expect(actionFor({ key: '+' })).toBe('zoom-in');
    expect(actionFor({ key: '1' })).toBe('layer-triangles');
    expect(actionFor({ key: 'e' })).toBe('svg');
    expect(actionFor({ key: 'q' })).toBeUndefined();
    const keys = SHORTCUTS.flatMap((s) => s.keys);
    expect(new Set(keys).size).toBe(keys.length);
  });

  it('leaves typing in fields, modifier chords and Space on buttons alone', () => {
    expect(actionFor({ key: 'f', targetTag: 'INPUT' })).toBeUndefined();
    expect(actionFor({ key: 'Escape', targetTag: 'INPUT' })).toBe('close');
    expect(actionFor({ key: 'f', ctrlKey: true })).toBeUndefined();
    expect(actionFor({ key: 'e', metaKey: true })).toBeUndefined();
    expect(actionFor({ key: ' ', targetTag: 'BUTTON' })).toBeUndefined();
    expect(actionFor({ key: 'f', targetTag: 'BUTTON' })).toBe('fit');
    expect(actionFor({ key: 'f', targetTag: 'INPUT', targetType: 'number' })).toBeUndefined();
    expect(actionFor({ key: '?', targetTag: 'INPUT', targetType: 'checkbox' })).toBe('help');
    expect(actionFor({ key: ' ', targetTag: 'INPUT', targetType: 'checkbox' })).toBeUndefined();
  });
});

class MemStorage {
  m = new Map<string, string>();
  getItem(k: string): string | null {
    return this.m.get(k) ?? null;
  }
  setItem(k: string, v: string): void {
    this.m.set(k, v);
  }
}

describe('theme', () => {
  it('follows the system until the user chooses, then keeps the choice', () => {
    const st = new MemStorage();
    expect(initialTheme(st, true)).toBe('dark');
    expect(initialTheme(st, false)).toBe('light');
    saveTheme(st, 'light');
    expect(st.getItem(THEME_KEY)).toBe('light');
    expect(initialTheme(st, true)).toBe('light');
    expect(otherTheme('light')).toBe('dark');
  });

  it('ignores junk and broken storage', () => {
    const st = new MemStorage();
    st.setItem(THEME_KEY, 'purple');
    expect(storedTheme(st)).toBeUndefined();
    const broken = {
      getItem: (): string => {
        throw new Error('denied');
      },
      setItem: (): void => {
        throw new Error('denied');
      },
    };
    expect(initialTheme(broken, true)).toBe('dark');
    expect(() => saveTheme(broken, 'dark')).not.toThrow();
  });
});

describe('sceneToSvg', () => {
  const scene: Scene = {
    points: new Float64Array([0, 0, 2, 0, 2, 1, 0, 1]),
    boundary: new Uint32Array([0, 1, 2, 3]),
    constraints: new Uint32Array([0, 2]),
    mesh: {
      positions: new Float64Array([0, 0, 2, 0, 2, 1, 0, 1, 1, 0.5]),
      numInput: 4,
      triangles: new Uint32Array([0, 1, 4, 1, 2, 4, 2, 3, 4, 3, 0, 4]),
      obtuse: new Uint8Array([3, 0, 3, 0]),
      constrained: new Uint32Array([0, 1, 1, 2, 2, 3, 3, 0]),
    },
    markers: [],
  };
  const view = { cx: 1, cy: 0.5, scale: 100, width: 300, height: 200, dpr: 2 };

  it('draws the view in CSS pixels with the same layers as the canvas', () => {
    const svg = sceneToSvg(scene, view, ALL_LAYERS, LIGHT, 'a <title>');
    expect(svg.startsWith('<svg xmlns="http://www.w3.org/2000/svg" width="300" height="200"')).toBe(true);
    expect(svg).toContain('<title>a &lt;title&gt;</title>');
    // y flips: world (0, 0) is the bottom-left corner of the box, at (50, 150).
    expect(svg).toContain('<polygon class="boundary" points="50,150 250,150 250,50 50,50"');
    const edges = /<path class="edges" d="([^"]*)"/.exec(svg)?.[1] ?? '';
    expect(edges.match(/M/g)?.length).toBe(8); // 4 sides + 4 spokes, each once
    const obtuse = /<path class="obtuse" d="([^"]*)"/.exec(svg)?.[1] ?? '';
    expect(obtuse.match(/Z/g)?.length).toBe(2);
    expect(svg.match(/<circle/g)?.length).toBe(5);
    expect(svg).toContain(`fill="${LIGHT.background}"`);
    expect(svg.trim().endsWith('</svg>')).toBe(true);
  });

  it('draws a compared solution dashed, one square per Steiner point of it', () => {
    const compare = { positions: new Float64Array([0, 0, 2, 0, 2, 1, 0, 1, 1, 0, 1, 1]), edges: new Uint32Array([0, 4, 4, 1, 4, 5]), numInput: 4 };
    const svg = sceneToSvg({ ...scene, compare }, view, ALL_LAYERS, LIGHT);
    expect(/<path class="compare" d="([^"]*)"/.exec(svg)?.[1]).toBe('M50 150L150 150M150 150L250 150M150 150L150 50');
    expect(svg.match(/<rect x=/g)?.length).toBe(2);
    expect(sceneToSvg(scene, view, ALL_LAYERS, LIGHT)).not.toContain('class="compare');
  });

  it('leaves out hidden layers and uses the dark palette', () => {
    const svg = sceneToSvg(scene, view, { ...ALL_LAYERS, triangles: false, steiner: false }, DARK);
    expect(svg).not.toContain('class="edges"');
    expect(svg).not.toContain('class="steiner"');
    expect(svg).toContain(`fill="${DARK.background}"`);
  });
});
