// Keeps this tab's work in the browser (io/store.ts): stores each instance when it is loaded and
// its kept solution whenever that changes; restores both after a reload (re-verifying every
// solution) and says so; clears on request. Storage failures are reported once and change
// nothing else. Owns #store-status.

import { type StoredInstance, Store, validRecord } from '../io/store';
import type { Item } from '../state/items';
import { restore, restoreRuns } from '../state/job';
import { $, plural, setText } from './dom';
import type { Host } from './host';
import type { Loading } from './loading';

export class Persistence {
  private store: Store | undefined;
  private warned = false;
  /** one Blob per stored instance text (made once, however often its solution changes) */
  private readonly blobs = new WeakMap<object, Blob>();

  constructor(
    private readonly host: Host,
    private readonly loading: Loading,
  ) {}

  private status(text: string, error = false): void {
    setText($('store-status'), text);
    $('store-status').classList.toggle('error', error);
  }

  private failed(what: string, error: string): void {
    this.status(`not stored: ${error}`, true);
    if (this.warned) return;
    this.warned = true;
    this.host.log('warn', undefined, `${what}: ${error}. Everything still works, but a reload will lose this tab's work.`);
  }

  /** Opens the store and restores what it holds. */
  async open(): Promise<void> {
    const s = await Store.open();
    if (!s.ok) {
      this.failed('browser storage is unavailable', s.error);
      return;
    }
    this.store = s.value;
    this.status('work is kept in this browser');
    const all = await s.value.all();
    if (!all.ok) {
      this.failed('could not read the stored work', all.error);
      return;
    }
    await this.restoreAll(all.value.filter(validRecord));
  }

  save(item: Item, made?: Blob): void {
    const store = this.store;
    if (!store || !this.host.item(item.key)) return;
    let blob = made ?? this.blobs.get(item.drawing);
    if (!blob) blob = new Blob([item.instanceJson], { type: 'application/json' });
    this.blobs.set(item.drawing, blob);
    const rec: StoredInstance = {
      uid: item.uid,
      name: item.name,
      instance: blob,
      savedAt: Date.now(),
      kept: item.kept ? { json: item.kept.json, origin: item.kept.origin } : undefined,
      runs: item.runs,
      run: item.run,
    };
    void store.put(rec).then((r) => {
      if (!r.ok) this.failed(`could not store ${item.uid}`, r.error);
    });
  }

  forget(uid: string): void {
    void this.store?.delete(uid);
  }

  private async restoreAll(records: StoredInstance[]): Promise<void> {
    if (records.length === 0) return;
    let instances = 0;
    let solutions = 0;
    for (const rec of records) {
      let text: string;
      try {
        text = await rec.instance.text();
      } catch (err) {
        this.host.log('warn', rec.name, `the stored copy cannot be read (${String(err)}); not restored`);
        continue;
      }
      const item = await this.loading.addInstance(rec.name, text, false);
      if (typeof item === 'string') continue;
      this.blobs.set(item.drawing, rec.instance);
      instances++;
      const withRuns = this.host.item(item.key);
      if (withRuns) this.host.put(restoreRuns(withRuns, rec.runs, rec.run));
      if (!rec.kept) continue;
      const v = await this.loading.verify(rec.name, item, rec.kept.json);
      if (!v || !v.report.valid) {
        this.host.log('warn', item.uid, 'the stored solution no longer verifies; it was not restored');
        continue;
      }
      const cur = this.host.item(item.key);
      if (!cur) continue;
      this.host.put(restore(cur, { json: rec.kept.json, verified: v, origin: rec.kept.origin }));
      solutions++;
    }
    const newest = Math.max(...records.map((r) => r.savedAt));
    this.host.log(
      'info',
      undefined,
      `restored ${plural(instances, 'instance')} and ${plural(solutions, 'verified solution')} from this browser's storage (last saved ${new Date(newest).toLocaleString()})`,
    );
    this.status(`restored ${plural(instances, 'instance')}, ${plural(solutions, 'solution')} from this browser`);
    const first = this.host.items[0];
    if (first && this.host.selectedKey === undefined) this.host.select(first.key, true);
    this.host.refresh();
  }

  async clear(): Promise<void> {
    if (!this.store) {
      this.host.log('warn', undefined, 'nothing to clear: browser storage is unavailable');
      return;
    }
    const r = await this.store.clear();
    if (!r.ok) {
      this.failed('could not clear the stored work', r.error);
      return;
    }
    this.host.log(
      'info',
      undefined,
      "cleared this browser's stored instances and solutions (the ones loaded now stay until you remove them or reload; new results are stored again)",
    );
    this.status('stored work cleared');
  }
}
