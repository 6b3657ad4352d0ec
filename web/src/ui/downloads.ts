// Downloads: the kept solution (exactly its verified bytes), the not-kept one on request, a zip
// of every kept solution, and the SVG of the view. Names come from io/names.ts, and a renamed
// uid is said in the messages.

import { safeStem, solutionFileName } from '../io/names';
import { writeZip } from '../io/zip';
import { type Candidate, type Item, downloadable } from '../state/items';
import { download, plural } from './dom';
import type { LogKind } from './host';

type Log = (kind: LogKind, file: string | undefined, text: string) => void;

export function saveSolution(log: Log, uid: string, c: Candidate, suffix = ''): void {
  const { stem, changed } = safeStem(uid);
  const name = `${stem}${suffix}.solution.json`;
  if (changed) log('warn', uid, `the file is named ${name}: the uid has characters that are unsafe in file names (the JSON keeps the uid)`);
  // Exactly the verified text, byte for byte.
  download(name, c.json, 'application/json');
}

export function saveKept(log: Log, item: Item | undefined): void {
  const s = item && downloadable(item);
  if (item && s) saveSolution(log, item.uid, s);
}

export function saveOther(log: Log, item: Item | undefined): void {
  const o = item?.other;
  if (item && o && o.verified.report.valid) saveSolution(log, item.uid, o, '.not-kept');
}

export function saveZip(log: Log, items: readonly Item[]): void {
  const used = new Set<string>();
  const files = items.flatMap((it) => {
    const s = downloadable(it);
    if (!s) return [];
    const { changed } = safeStem(it.uid);
    let name = solutionFileName(it.uid);
    // Two uids can share a safe name; neither may overwrite the other.
    for (let n = 2; used.has(name); n++) name = solutionFileName(it.uid, n);
    used.add(name);
    if (changed) log('warn', it.uid, `zip entry named ${name} (the uid is unsafe as a file name; the JSON keeps it)`);
    return [{ name, text: s.json }];
  });
  if (files.length === 0) return;
  const zip = writeZip(files);
  download(files.length === 1 ? 'solution.zip' : 'solutions.zip', zip as Uint8Array<ArrayBuffer>, 'application/zip');
  log('info', undefined, `downloaded a zip of ${plural(files.length, 'kept verified solution')}`);
}

export function saveSvg(uid: string, svg: string): void {
  download(`${safeStem(uid).stem}.svg`, svg, 'image/svg+xml');
}
