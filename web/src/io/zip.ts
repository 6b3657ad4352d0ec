// Zip in and out with fflate. Input: every `.json` entry, skipping folders and hidden paths
// (a segment starting with "." or "__", as the official zip reader does). Output: flat
// `<name>` entries at the zip root.

import { strToU8, unzipSync, zipSync } from 'fflate';
import { MAX_JSON_BYTES, MAX_ZIP_ENTRIES, MAX_ZIP_UNCOMPRESSED_BYTES, mib } from './limits';

export interface TextEntry {
  name: string;
  text: string;
}

export interface ZipRead {
  entries: TextEntry[];
  errors: { name: string; message: string }[];
  skipped: string[];
}

const decoder = new TextDecoder('utf-8', { fatal: true });

/** True for the zip signature "PK\x03\x04" (or an empty archive's "PK\x05\x06"). */
export function isZip(bytes: Uint8Array): boolean {
  return (
    bytes.length >= 4 &&
    bytes[0] === 0x50 &&
    bytes[1] === 0x4b &&
    ((bytes[2] === 0x03 && bytes[3] === 0x04) || (bytes[2] === 0x05 && bytes[3] === 0x06))
  );
}

export function isHiddenPath(path: string): boolean {
  return path.split('/').some((seg) => seg.startsWith('.') || seg.startsWith('__'));
}

class CapError extends Error {}

/** Reads the JSON entries of a zip archive; throws an Error if it is corrupt or exceeds the
 * caps (entry count, total uncompressed size: a zip bomb is refused before it is inflated). */
export function readZip(archiveName: string, bytes: Uint8Array): ZipRead {
  let files: Record<string, Uint8Array>;
  let entries = 0;
  let total = 0;
  const tooBig: string[] = [];
  try {
    files = unzipSync(bytes, {
      // Called per central-directory entry before anything is inflated.
      filter: (f) => {
        entries++;
        if (entries > MAX_ZIP_ENTRIES) throw new CapError(`the zip has more than ${MAX_ZIP_ENTRIES} entries (the cap)`);
        const wanted = !f.name.endsWith('/') && !isHiddenPath(f.name) && f.name.toLowerCase().endsWith('.json');
        if (!wanted) return false;
        if (f.originalSize > MAX_JSON_BYTES) {
          tooBig.push(f.name);
          return false;
        }
        total += f.originalSize;
        if (total > MAX_ZIP_UNCOMPRESSED_BYTES) {
          throw new CapError(`the zip would inflate to more than ${mib(MAX_ZIP_UNCOMPRESSED_BYTES)} (the cap; a zip bomb?)`);
        }
        return true;
      },
    });
  } catch (err) {
    if (err instanceof CapError) throw new Error(`refused: ${err.message}`);
    const why = err instanceof Error ? err.message : String(err);
    throw new Error(`not a readable zip archive (${why})`);
  }
  const out: ZipRead = { entries: [], errors: [], skipped: [] };
  for (const path of tooBig) {
    out.errors.push({ name: `${archiveName}/${path}`, message: `too large: over ${mib(MAX_JSON_BYTES)} uncompressed (the cap for one file)` });
  }
  let inflated = 0;
  for (const path of Object.keys(files).sort()) {
    const data = files[path];
    if (!data) continue;
    const name = `${archiveName}/${path}`;
    // The sizes in the directory are the archive's word; the inflated bytes are the truth.
    inflated += data.length;
    if (data.length > MAX_JSON_BYTES || inflated > MAX_ZIP_UNCOMPRESSED_BYTES) {
      out.errors.push({ name, message: `too large once inflated (${mib(data.length)}; caps ${mib(MAX_JSON_BYTES)} per file, ${mib(MAX_ZIP_UNCOMPRESSED_BYTES)} per zip)` });
      continue;
    }
    try {
      out.entries.push({ name, text: decoder.decode(data) });
    } catch {
      out.errors.push({ name, message: 'not UTF-8 text' });
    }
  }
  return out;
}

/** Builds a zip of text files at the archive root (deflate). Duplicate names are an error. */
export function writeZip(files: TextEntry[]): Uint8Array {
  const tree: Record<string, Uint8Array> = {};
  for (const f of files) {
    if (f.name.includes('/') || f.name.startsWith('.')) throw new Error(`bad zip entry name: ${f.name}`);
    if (f.name in tree) throw new Error(`duplicate zip entry: ${f.name}`);
    tree[f.name] = strToU8(f.text);
  }
  return zipSync(tree, { level: 6 });
}
