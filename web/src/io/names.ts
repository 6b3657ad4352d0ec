// File and zip-entry names derived from instance uids. The rule is crates/model's
// `file_name::solution_file_name`, the one the CLI uses, called through the wasm module, so a
// download is named exactly as `solve` names its file (vectors: tests/fixtures/file-names.json).
// The module is initialised once on the main thread (`initNames`) before the app starts.

import init, { solutionFileName as rustFileName } from '../wasm/nonobtuse_wasm.js';

type FileName = { stem: string; name: string; changed: string | null };

let ready: Promise<void> | undefined;

/** Loads the wasm module for the name rule (idempotent). `source`: the .wasm bytes (tests). */
export function initNames(source?: BufferSource): Promise<void> {
  ready ??= init(source ? { module_or_path: source } : undefined).then(() => undefined);
  return ready;
}

function rule(uid: string, k = 1): FileName {
  return rustFileName(uid, k) as FileName;
}

/** A safe stem for `uid`, and whether the name differs from `<uid>.solution.json`. */
export function safeStem(uid: string): { stem: string; changed: boolean } {
  const r = rule(uid);
  return { stem: r.stem, changed: r.changed !== null };
}

/** `<safe uid>.solution.json`; `k` ≥ 2: the k-th different uid with that name in one zip. */
export function solutionFileName(uid: string, k = 1): string {
  return rule(uid, k).name;
}
