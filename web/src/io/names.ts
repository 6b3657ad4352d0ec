// File and zip-entry names derived from instance uids: the one place that turns hostile data
// into a name that stays inside its folder. Until the wasm export of crates/model's
// `solution_file_name` lands, this is the page's copy of that rule (tests/unit/names.test.ts).

/** Longest stem kept from a uid (the full uid stays inside the JSON). */
export const MAX_STEM = 120;

const RESERVED = /^(con|prn|aux|nul|com[0-9¹²³]|lpt[0-9¹²³])$/i;

function fnv1a(s: string): string {
  let h = 0x811c9dc5;
  for (let i = 0; i < s.length; i++) {
    h ^= s.charCodeAt(i);
    h = Math.imul(h, 0x01000193);
  }
  return (h >>> 0).toString(16).padStart(8, '0');
}

/** A safe stem for `uid`, and whether it differs from the uid (then say so to the user). */
export function safeStem(uid: string): { stem: string; changed: boolean } {
  // Only portable characters; separators, control characters, spaces and the rest become "_".
  let stem = uid.replace(/[^A-Za-z0-9._-]/g, '_');
  // No ".." anywhere, no leading dots: no hidden files, no "." or "..".
  stem = stem.replace(/\.{2,}/g, '.').replace(/^\.+/, '');
  if (stem === '') stem = 'unnamed';
  // Windows device names stay reserved with any extension ("CON.solution.json").
  const base = stem.split('.')[0] ?? '';
  if (RESERVED.test(base)) stem = `_${stem}`;
  if (stem.length > MAX_STEM) stem = `${stem.slice(0, MAX_STEM - 9)}~${fnv1a(uid)}`;
  // Some file systems drop trailing dots and spaces.
  stem = stem.replace(/[. ]+$/, '_');
  return { stem, changed: stem !== uid };
}

/** `<safe uid>.solution.json`. */
export function solutionFileName(uid: string): string {
  return `${safeStem(uid).stem}.solution.json`;
}
