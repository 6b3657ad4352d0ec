// Turns dropped or picked files (JSON or zip) into classified entries. Never throws: every
// problem becomes an error entry naming the file.

import { type Classified, classify } from './schema';
import { isZip, readZip } from './zip';

export interface Source {
  name: string;
  bytes(): Promise<Uint8Array>;
}

export function fileSource(f: File): Source {
  return { name: f.name, bytes: async () => new Uint8Array(await f.arrayBuffer()) };
}

const decoder = new TextDecoder('utf-8', { fatal: true });

export async function loadSources(sources: Source[]): Promise<Classified[]> {
  const out: Classified[] = [];
  for (const src of sources) {
    let bytes: Uint8Array;
    try {
      bytes = await src.bytes();
    } catch (err) {
      out.push({ kind: 'error', name: src.name, message: `cannot read the file (${String(err)})` });
      continue;
    }
    if (isZip(bytes) || src.name.toLowerCase().endsWith('.zip')) {
      try {
        const z = readZip(src.name, bytes);
        for (const e of z.entries) out.push(classify(e.name, e.text));
        for (const e of z.errors) out.push({ kind: 'error', name: e.name, message: e.message });
        if (z.entries.length === 0 && z.errors.length === 0) {
          out.push({ kind: 'error', name: src.name, message: 'the zip contains no .json files' });
        }
      } catch (err) {
        out.push({ kind: 'error', name: src.name, message: err instanceof Error ? err.message : String(err) });
      }
      continue;
    }
    let text: string;
    try {
      text = decoder.decode(bytes);
    } catch {
      out.push({ kind: 'error', name: src.name, message: 'not UTF-8 text (expected a .json or .zip file)' });
      continue;
    }
    out.push(classify(src.name, text));
  }
  return out;
}
