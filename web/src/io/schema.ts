// First look at a dropped file: is it a CG:SHOP 2025 instance, a solution, or neither?
// Only the shape is checked here (cheap, on the page); the exact validation of an instance and
// the verification of a solution happen in the worker (wasm).

import { MAX_JSON_BYTES, MAX_POINTS, mib } from './limits';

export type Classified =
  | { kind: 'instance'; name: string; uid: string; text: string; warnings?: string[]; blob?: Blob }
  | { kind: 'solution'; name: string; uid: string; text: string }
  | { kind: 'error'; name: string; message: string };

const INSTANCE_KEYS = ['instance_uid', 'num_points', 'points_x', 'points_y', 'region_boundary'];
const SOLUTION_KEYS = ['instance_uid', 'steiner_points_x', 'steiner_points_y', 'edges'];

function isRecord(v: unknown): v is Record<string, unknown> {
  return typeof v === 'object' && v !== null && !Array.isArray(v);
}

function missing(obj: Record<string, unknown>, keys: string[]): string[] {
  return keys.filter((k) => !(k in obj));
}

/** Classifies one file by its JSON content (the file name is only used in messages). */
export function classify(name: string, text: string): Classified {
  // UTF-16 length is at most the UTF-8 byte count, so this never rejects a file under the cap.
  if (text.length > MAX_JSON_BYTES) {
    return { kind: 'error', name, message: `too large: over ${mib(MAX_JSON_BYTES)} of JSON (the cap for one file)` };
  }
  let value: unknown;
  try {
    value = JSON.parse(text);
  } catch (err) {
    const why = err instanceof Error ? err.message : String(err);
    return { kind: 'error', name, message: `not valid JSON (${why})` };
  }
  if (!isRecord(value)) {
    return { kind: 'error', name, message: 'expected a JSON object at the top level' };
  }
  const looksSolution =
    value['content_type'] === 'CG_SHOP_2025_Solution' || 'steiner_points_x' in value || 'edges' in value;
  const looksInstance = 'points_x' in value || 'region_boundary' in value;
  if (looksSolution && !looksInstance) {
    const miss = missing(value, SOLUTION_KEYS);
    if (miss.length > 0) {
      return { kind: 'error', name, message: `solution file lacks ${miss.map((k) => `"${k}"`).join(', ')}` };
    }
    const uid = value['instance_uid'];
    if (typeof uid !== 'string' || uid === '') {
      return { kind: 'error', name, message: '"instance_uid" must be a non-empty string' };
    }
    return { kind: 'solution', name, uid, text };
  }
  if (looksInstance) {
    const miss = missing(value, INSTANCE_KEYS);
    if (miss.length > 0) {
      return { kind: 'error', name, message: `instance file lacks ${miss.map((k) => `"${k}"`).join(', ')}` };
    }
    const uid = value['instance_uid'];
    if (typeof uid !== 'string' || uid === '') {
      return { kind: 'error', name, message: '"instance_uid" must be a non-empty string' };
    }
    const xs = value['points_x'];
    if (Array.isArray(xs) && xs.length > MAX_POINTS) {
      return { kind: 'error', name, message: `too many points: ${xs.length} (at most ${MAX_POINTS} per instance)` };
    }
    const ct = value['content_type'];
    const warnings: string[] = [];
    if (ct !== undefined && ct !== 'CG_SHOP_2025_Instance') {
      warnings.push(`"content_type" is ${JSON.stringify(ct).slice(0, 60)}, but the file has instance fields; read as an instance`);
    }
    return { kind: 'instance', name, uid, text, ...(warnings.length > 0 ? { warnings } : {}) };
  }
  return {
    kind: 'error',
    name,
    message: 'neither a CG:SHOP 2025 instance (points_x, points_y, region_boundary) nor a solution (steiner_points_x, edges)',
  };
}

/** Parses a CG:SHOP coordinate (`int | "p/q"` string) to a float, for display only. */
export function coordinateToFloat(v: number | string): number {
  if (typeof v === 'number') return v;
  const s = v.replace(/\s+/g, '').replace(/^\+/, '');
  const slash = s.indexOf('/');
  if (slash < 0) return Number(s);
  return Number(s.slice(0, slash)) / Number(s.slice(slash + 1));
}
