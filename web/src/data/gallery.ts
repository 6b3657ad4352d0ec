// The gallery: the public CG:SHOP 2025 example instances, bundled with the page (one small chunk
// each, fetched from this origin only when picked), so the app can be tried without a file.

const FILES = import.meta.glob<string>('./examples/*.instance.json', { query: '?raw', import: 'default' });

export interface Example {
  /** file name, e.g. cgshop2025_examples_ortho_10_ff68423e.instance.json */
  name: string;
  /** "ortho", "point-set", ... */
  kind: string;
  points: number;
  load(): Promise<string>;
}

/** Kind and size from the example's file name (for the picker only; the file itself is parsed). */
export function describeExample(name: string): { kind: string; points: number } {
  const m = /^cgshop2025_examples_(.+)_(\d+)_[0-9a-f]+\.instance\.json$/.exec(name);
  return m ? { kind: m[1] ?? name, points: Number(m[2]) } : { kind: name, points: 0 };
}

export function examples(): Example[] {
  return Object.entries(FILES)
    .map(([path, load]) => {
      const name = path.slice(path.lastIndexOf('/') + 1);
      return { name, ...describeExample(name), load };
    })
    .sort((a, b) => a.kind.localeCompare(b.kind) || a.points - b.points);
}
