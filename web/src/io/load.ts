// Turns dropped or picked files (JSON or zip) into classified entries. Never throws: every
// problem becomes an error entry naming the file.

import { MAX_JSON_BYTES, MAX_ZIP_UNCOMPRESSED_BYTES, mib } from './limits';
import { type Classified, classify } from './schema';
import { isZip, readZip } from './zip';

export interface Source {
  name: string;
  /** bytes, when known before reading (a File's size): oversized files are never read */
  size?: number | undefined;
  bytes(): Promise<Uint8Array>;
}

export function fileSource(f: File): Source {
  return { name: f.name, size: f.size, bytes: async () => new Uint8Array(await f.arrayBuffer()) };
}

const decoder = new TextDecoder('utf-8', { fatal: true });

export async function loadSources(sources: Source[]): Promise<Classified[]> {
  const out: Classified[] = [];
  for (const src of sources) {
    const zipName = src.name.toLowerCase().endsWith('.zip');
    const cap = zipName ? MAX_ZIP_UNCOMPRESSED_BYTES : MAX_JSON_BYTES;
    if (src.size !== undefined && src.size > cap) {
      out.push({ kind: 'error', name: src.name, message: `too large: ${mib(src.size)} (at most ${mib(cap)} per ${zipName ? 'zip' : 'JSON file'}); not read` });
      continue;
    }
    let bytes: Uint8Array;
    try {
      bytes = await src.bytes();
    } catch (err) {
      out.push({ kind: 'error', name: src.name, message: `cannot read the file (${String(err)})` });
      continue;
    }
    if (isZip(bytes) || zipName) {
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
    if (bytes.length > MAX_JSON_BYTES) {
      out.push({ kind: 'error', name: src.name, message: `too large: ${mib(bytes.length)} (at most ${mib(MAX_JSON_BYTES)} per JSON file)` });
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
