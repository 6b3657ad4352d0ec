// This browser's copy of the work (IndexedDB): every loaded instance and its kept solution, so a
// reload, a crash or a closed tab loses nothing. Every call reports failure as a value (private
// mode, quota, disabled storage) and never throws into the page.

import type { HistoryPoint, Origin, Run } from '../state/items';

export interface StoredInstance {
  uid: string;
  name: string;
  /** the instance file as a Blob: storing a Blob costs the page no copy, storing a 60 MB string
   * held the main thread for ~0.4 s */
  instance: Blob;
  /** when the record was written (ms since epoch) */
  savedAt: number;
  /** the kept solution (official JSON) and where it came from; re-verified on restore */
  kept?: { json: string; origin: Origin } | undefined;
  /** solver runs started so far, so that run numbers go on after a reload */
  runs?: number | undefined;
  /** the last run (its counts over time feed the plot) */
  run?: Run | undefined;
}

const DB = 'nonobtuse';
const STORE = 'instances';

export type Result<T> = { ok: true; value: T } | { ok: false; error: string };

function why(err: unknown): string {
  if (err instanceof DOMException) {
    if (err.name === 'QuotaExceededError') return 'the browser storage is full (quota exceeded)';
    return `${err.name}: ${err.message}`;
  }
  return err instanceof Error ? err.message : String(err);
}

function req<T>(r: IDBRequest<T>): Promise<T> {
  return new Promise((res, rej) => {
    r.onsuccess = () => res(r.result);
    r.onerror = () => rej(r.error ?? new Error('request failed'));
  });
}

export class Store {
  private constructor(private readonly db: IDBDatabase) {}

  static async open(): Promise<Result<Store>> {
    try {
      if (typeof indexedDB === 'undefined') return { ok: false, error: 'this browser has no IndexedDB' };
      const open = indexedDB.open(DB, 1);
      open.onupgradeneeded = () => {
        if (!open.result.objectStoreNames.contains(STORE)) open.result.createObjectStore(STORE, { keyPath: 'uid' });
      };
      const db = await req(open);
      return { ok: true, value: new Store(db) };
    } catch (err) {
      return { ok: false, error: why(err) };
    }
  }

  private async tx<T>(mode: IDBTransactionMode, f: (s: IDBObjectStore) => IDBRequest<T>): Promise<Result<T>> {
    try {
      const t = this.db.transaction(STORE, mode);
      // Written data is durable only once the transaction completes (a quota error shows here).
      const done = new Promise<void>((res, rej) => {
        t.oncomplete = () => res();
        t.onerror = () => rej(t.error ?? new Error('transaction failed'));
        t.onabort = () => rej(t.error ?? new Error('transaction aborted'));
      });
      done.catch(() => undefined); // handled below; a failed request also fails the transaction
      const value = await req(f(t.objectStore(STORE)));
      await done;
      return { ok: true, value };
    } catch (err) {
      return { ok: false, error: why(err) };
    }
  }

  put(rec: StoredInstance): Promise<Result<IDBValidKey>> {
    return this.tx('readwrite', (s) => s.put(rec));
  }

  all(): Promise<Result<StoredInstance[]>> {
    return this.tx('readonly', (s) => s.getAll() as IDBRequest<StoredInstance[]>);
  }

  delete(uid: string): Promise<Result<undefined>> {
    return this.tx('readwrite', (s) => s.delete(uid));
  }

  clear(): Promise<Result<undefined>> {
    return this.tx('readwrite', (s) => s.clear());
  }
}

/** Checks a record read back from storage (it is input like any other: another version of the
 * page, or a hand edit, may have written it). */
export function validRecord(v: unknown): v is StoredInstance {
  if (typeof v !== 'object' || v === null) return false;
  const r = v as Record<string, unknown>;
  if (typeof r['uid'] !== 'string' || typeof r['name'] !== 'string' || !(r['instance'] instanceof Blob)) return false;
  if (typeof r['savedAt'] !== 'number') return false;
  if (r['runs'] !== undefined && !(Number.isSafeInteger(r['runs']) && (r['runs'] as number) >= 0)) return false;
  if (r['run'] !== undefined && !validRun(r['run'])) return false;
  const k = r['kept'];
  if (k === undefined) return true;
  if (typeof k !== 'object' || k === null) return false;
  const kr = k as Record<string, unknown>;
  const o = kr['origin'] as Record<string, unknown> | undefined;
  return typeof kr['json'] === 'string' && typeof o === 'object' && o !== null && (o['kind'] === 'run' || o['kind'] === 'file');
}

function finite(v: unknown): v is number {
  return typeof v === 'number' && Number.isFinite(v);
}

function validPoint(v: unknown): v is HistoryPoint {
  if (typeof v !== 'object' || v === null) return false;
  const p = v as Record<string, unknown>;
  return finite(p['ms']) && finite(p['obtuse']) && finite(p['steiner']) && (p['best'] === null || finite(p['best']));
}

function validRun(v: unknown): v is Run {
  if (typeof v !== 'object' || v === null) return false;
  const r = v as Record<string, unknown>;
  const h = r['history'];
  return (
    Number.isSafeInteger(r['n']) &&
    finite(r['jobId']) &&
    finite(r['seed']) &&
    finite(r['budgetMs']) &&
    (r['from'] === undefined || typeof r['from'] === 'string') &&
    (r['firstNonObtuseMs'] === null || finite(r['firstNonObtuseMs'])) &&
    Array.isArray(h) &&
    h.length <= 100_000 &&
    h.every(validPoint)
  );
}
