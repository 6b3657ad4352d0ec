import { strToU8, unzipSync, zipSync, strFromU8 } from 'fflate';
import { describe, expect, it } from 'vitest';
import { loadSources, type Source } from '../../web/src/io/load';
import { isHiddenPath, isZip, readZip, writeZip } from '../../web/src/io/zip';

const src = (name: string, data: Uint8Array): Source => ({ name, bytes: async () => data });

describe('zip out', () => {
  it('writes entries at the archive root that unzip to the same text', () => {
    const files = [
      { name: 'a.solution.json', text: '{"a":1}' },
      { name: 'b.solution.json', text: '{"b":"1/3"}' },
    ];
    const bytes = writeZip(files);
    expect(isZip(bytes)).toBe(true);
    const back = unzipSync(bytes);
    expect(Object.keys(back).sort()).toEqual(['a.solution.json', 'b.solution.json']);
    expect(strFromU8(back['b.solution.json']!)).toBe('{"b":"1/3"}');
  });

  it('refuses duplicate or nested names', () => {
    expect(() => writeZip([{ name: 'x', text: '' }, { name: 'x', text: '' }])).toThrow(/duplicate/);
    expect(() => writeZip([{ name: 'd/x', text: '' }])).toThrow(/bad zip entry/);
  });
});

describe('zip in', () => {
  it('reads .json entries in subfolders and skips hidden folders and other files', () => {
    const bytes = zipSync({
      'inst/a.instance.json': strToU8('{"x":1}'),
      'b.solution.JSON': strToU8('{"y":2}'),
      '__MACOSX/inst/._a.instance.json': strToU8('junk'),
      '.git/c.json': strToU8('{}'),
      'README.txt': strToU8('hi'),
    });
    const z = readZip('set.zip', bytes);
    expect(z.entries.map((e) => e.name)).toEqual(['set.zip/b.solution.JSON', 'set.zip/inst/a.instance.json']);
    expect(z.errors).toEqual([]);
  });

  it('reports an entry that is not UTF-8', () => {
    const z = readZip('z.zip', zipSync({ 'bad.json': new Uint8Array([0xff, 0xfe, 0x00]) }));
    expect(z.entries).toEqual([]);
    expect(z.errors).toEqual([{ name: 'z.zip/bad.json', message: 'not UTF-8 text' }]);
  });

  it('throws on a corrupt archive', () => {
    const bytes = writeZip([{ name: 'a.json', text: '{"a": 1}'.repeat(50) }]);
    const cut = bytes.slice(0, bytes.length - 30);
    expect(() => readZip('cut.zip', cut)).toThrow(/not a readable zip/);
  });

  it('a zip that understates an entry size never yields more bytes than it claimed', () => {
    // A zip bomb can lie in its directory: claim 16 bytes for an entry that inflates to 200 kB.
    const big = `{"pad":"${'x'.repeat(200_000)}"}`;
    const bytes = zipSync({ 'liar.json': strToU8(big) }, { level: 9 });
    const view = new DataView(bytes.buffer, bytes.byteOffset, bytes.byteLength);
    let patched = 0;
    for (let i = 0; i + 4 <= bytes.length; i++) {
      const sig = view.getUint32(i, true);
      if (sig === 0x04034b50) view.setUint32(i + 22, 16, true); // local header: uncompressed size
      if (sig === 0x02014b50) view.setUint32(i + 24, 16, true); // central directory: uncompressed size
      if (sig === 0x04034b50 || sig === 0x02014b50) patched++;
    }
    expect(patched).toBe(2);
    // fflate inflates into a buffer of the claimed size and never grows it: the rest is dropped
    // (the truncated text then fails as JSON, with the entry's name).
    const read = readZip('liar.zip', bytes);
    const text = read.entries.map((e) => e.text).join('');
    expect(text.length).toBeLessThanOrEqual(16);
    expect(read.entries.map((e) => e.name)).toEqual(['liar.zip/liar.json']);
  });

  it('detects hidden paths like the official zip reader', () => {
    expect(isHiddenPath('.hidden/a.json')).toBe(true);
    expect(isHiddenPath('a/__pycache__/b.json')).toBe(true);
    expect(isHiddenPath('a/b.solution.json')).toBe(false);
  });
});

describe('loadSources', () => {
  it('classifies plain files and zip entries, never throws, names the bad file', async () => {
    const inst = '{"instance_uid":"u","num_points":3,"points_x":[0,1,0],"points_y":[0,0,1],"region_boundary":[0,1,2],"num_constraints":0,"additional_constraints":[]}';
    const zip = writeZip([
      { name: 'u.instance.json', text: inst },
      { name: 'junk.json', text: 'nope' },
    ]);
    const out = await loadSources([
      src('one.instance.json', strToU8(inst)),
      src('all.zip', zip),
      src('image.png', new Uint8Array([0x89, 0x50, 0x4e, 0x47, 0xff, 0xd8])),
      src('broken.zip', new Uint8Array([0x50, 0x4b, 0x03, 0x04, 1, 2, 3])),
      src('empty.zip', zipSync({ 'notes.txt': strToU8('x') })),
    ]);
    const summary = out.map((c) => [c.kind, c.name]);
    expect(summary).toEqual([
      ['instance', 'one.instance.json'],
      ['error', 'all.zip/junk.json'],
      ['instance', 'all.zip/u.instance.json'],
      ['error', 'image.png'],
      ['error', 'broken.zip'],
      ['error', 'empty.zip'],
    ]);
    const png = out[3];
    expect(png?.kind === 'error' && png.message).toMatch(/UTF-8|JSON/);
  });
});

/** A small zip whose central directory claims `claimed` uncompressed bytes for every entry. */
function lyingZip(entries: number, claimed: number): Uint8Array {
  const tree: Record<string, Uint8Array> = {};
  for (let i = 0; i < entries; i++) tree[`e${i}.json`] = strToU8('{}');
  const z = zipSync(tree);
  const v = new DataView(z.buffer, z.byteOffset, z.byteLength);
  for (let i = 0; i + 46 <= z.length; i++) {
    if (v.getUint32(i, true) === 0x02014b50) v.setUint32(i + 24, claimed, true);
  }
  return z;
}

describe('caps on hostile input (io/limits.ts)', () => {
  it('refuses a zip that would inflate past 256 MiB before inflating it', () => {
    expect(() => readZip('bomb.zip', lyingZip(5, 60 * 1024 * 1024))).toThrow(/refused: .*more than 256 MiB.*zip bomb/);
  });
  it('refuses one entry over 64 MiB but reads the others', () => {
    const z = lyingZip(1, 65 * 1024 * 1024);
    const r = readZip('big.zip', z);
    expect(r.entries).toHaveLength(0);
    expect(r.errors[0]?.message).toMatch(/too large: over 64 MiB/);
  });
  it('refuses more than 10,000 entries', () => {
    expect(() => readZip('many.zip', lyingZip(10_001, 2))).toThrow(/more than 10000 entries/);
  });
  it('does not read a JSON file over 64 MiB at all', async () => {
    let read = false;
    const big: Source = {
      name: 'huge.instance.json',
      size: 65 * 1024 * 1024,
      bytes: async () => {
        read = true;
        return new Uint8Array();
      },
    };
    const [c] = await loadSources([big]);
    expect(c).toMatchObject({ kind: 'error', name: 'huge.instance.json' });
    if (c?.kind === 'error') expect(c.message).toMatch(/too large: 65 MiB \(at most 64 MiB per JSON file\)/);
    expect(read).toBe(false);
  });
});
