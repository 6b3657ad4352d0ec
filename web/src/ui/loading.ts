// Loading: drop zone, file picker and gallery feed files to the reader worker (io/loader.ts);
// instances are parsed and validated in the wasm worker, solutions verified there and offered to
// their instance (state/job.ts `importFile`). Errors go to the messages AND to the alert box at
// the top of the panel. Owns #drop, #pick, #file-input, #gallery*, #load-status and #alerts.

import { examples } from '../data/gallery';
import type { Source } from '../io/load';
import { Loader } from '../io/loader';
import type { Classified } from '../io/schema';
import { type Item, newItem } from '../state/items';
import { importFile } from '../state/job';
import type { WorkerRpc } from '../worker/pool';
import type { InstanceDrawing, Reply, Verified } from '../worker/protocol';
import { $, el, input, plural, setText } from './dom';
import type { Host } from './host';

export class Loading {
  private readonly loader = new Loader();
  private readonly orphans = new Map<string, { name: string; text: string }[]>();

  constructor(
    private readonly host: Host,
    private readonly rpc: WorkerRpc,
  ) {
    this.installDrop();
    this.installGallery();
  }

  private installDrop(): void {
    const pick = input('file-input');
    $('pick').addEventListener('click', () => pick.click());
    pick.addEventListener('change', () => {
      const files = [...(pick.files ?? [])];
      pick.value = '';
      void this.files(files);
    });
    let depth = 0;
    document.addEventListener('dragenter', (e) => {
      e.preventDefault();
      depth++;
      document.body.classList.add('drag-over');
    });
    document.addEventListener('dragleave', () => {
      depth = Math.max(0, depth - 1);
      if (depth === 0) document.body.classList.remove('drag-over');
    });
    document.addEventListener('dragover', (e) => {
      e.preventDefault();
      if (e.dataTransfer) e.dataTransfer.dropEffect = 'copy';
    });
    document.addEventListener('drop', (e) => {
      e.preventDefault();
      depth = 0;
      document.body.classList.remove('drag-over');
      const files = [...(e.dataTransfer?.files ?? [])];
      if (files.length === 0) {
        this.host.log('warn', undefined, 'nothing to load in the drop (drop files, not text)');
        return;
      }
      void this.files(files);
    });
  }

  private installGallery(): void {
    const sel = $('gallery') as HTMLSelectElement;
    const list = examples();
    for (const ex of list) {
      const o = el('option', undefined, `${ex.kind} · ${ex.points} points`);
      o.value = ex.name;
      sel.append(o);
    }
    $('gallery-load').addEventListener('click', () => {
      const ex = list.find((e) => e.name === sel.value);
      if (!ex) return;
      const src: Source = { name: ex.name, bytes: async () => new TextEncoder().encode(await ex.load()) };
      void this.loader.sources([src]).then((c) => this.load(c));
    });
  }

  async files(files: File[]): Promise<void> {
    setText($('load-status'), `reading ${plural(files.length, 'file')}…`);
    const classified = await this.loader.files(files);
    setText($('load-status'), '');
    await this.load(classified);
  }

  /** Errors of one load, shown at the top of the panel (not only in the messages below). */
  alert(errors: string[]): void {
    const box = $('alerts');
    box.textContent = '';
    box.hidden = errors.length === 0;
    if (errors.length === 0) return;
    const ul = el('ul');
    for (const e of errors.slice(0, 5)) ul.append(el('li', undefined, e));
    if (errors.length > 5) ul.append(el('li', 'muted', `and ${errors.length - 5} more (see Messages)`));
    const close = el('button', 'btn tiny', 'Dismiss');
    close.type = 'button';
    close.addEventListener('click', () => this.alert([]));
    box.append(el('strong', undefined, plural(errors.length, 'file problem')), ul, close);
  }

  private async parse(name: string, text: string): Promise<InstanceDrawing | string> {
    let reply: Reply;
    try {
      reply = await this.rpc.request({ type: 'parse', name, text });
    } catch (err) {
      return `could not be checked: ${String(err)}`;
    }
    // The engine's message may already say "invalid instance:"; say it once.
    if (reply.type === 'error') return `invalid instance: ${reply.message.replace(/^(invalid instance:\s*)+/i, '')}`;
    if (reply.type !== 'parsed') return 'unexpected reply from the parser';
    return reply.instance;
  }

  async verify(name: string, item: Item, text: string): Promise<Verified | undefined> {
    let reply: Reply;
    try {
      reply = await this.rpc.request({ type: 'verify', instanceJson: item.instanceJson, solutionJson: text });
    } catch (err) {
      this.host.log('error', name, `could not be verified: ${String(err)}`);
      return undefined;
    }
    if (reply.type === 'error') {
      this.host.log('error', name, `unreadable solution: ${reply.message}`);
      return undefined;
    }
    return reply.type === 'verified' ? reply.verified : undefined;
  }

  /** Parses and adds an instance; an error string when it is invalid or a duplicate. */
  async addInstance(name: string, text: string, fresh: boolean, warnings: string[] = [], blob?: Blob): Promise<Item | string> {
    const parsed = await this.parse(name, text);
    if (typeof parsed === 'string') {
      this.host.log('error', name, parsed);
      return parsed;
    }
    if (this.host.items.some((it) => it.uid === parsed.uid)) {
      this.host.log('warn', name, `instance ${parsed.uid} is already loaded; kept the first one`);
      return 'duplicate';
    }
    const item = newItem(this.host.nextKey(), name, text, parsed);
    this.host.add(item);
    for (const w of [...warnings, ...parsed.warnings]) this.host.log('warn', name, w);
    if (fresh) {
      this.host.log('info', name, `loaded instance ${item.uid} (${item.drawing.points.length / 2} points)`);
      this.host.persist(item, blob);
    }
    const waiting = this.orphans.get(item.uid);
    if (waiting) {
      this.orphans.delete(item.uid);
      for (const s of waiting) await this.importSolution(item.key, s.name, s.text);
    }
    return item;
  }

  async load(classified: Classified[]): Promise<void> {
    const errors: string[] = [];
    for (const c of classified) {
      if (c.kind !== 'error') continue;
      this.host.log('error', c.name, c.message);
      errors.push(`${c.name}: ${c.message}`);
    }
    let firstNew: Item | undefined;
    for (const c of classified) {
      if (c.kind !== 'instance') continue;
      const r = await this.addInstance(c.name, c.text, true, c.warnings ?? [], c.blob);
      if (typeof r !== 'string') firstNew ??= r;
      else if (r !== 'duplicate') errors.push(`${c.name}: ${r}`);
    }
    for (const s of classified) {
      if (s.kind !== 'solution') continue;
      const item = this.host.items.find((it) => it.uid === s.uid);
      if (!item) {
        const list = this.orphans.get(s.uid) ?? [];
        list.push({ name: s.name, text: s.text });
        this.orphans.set(s.uid, list);
        this.host.log('warn', s.name, `no loaded instance has uid ${s.uid}; load its instance file to verify it`);
        continue;
      }
      await this.importSolution(item.key, s.name, s.text);
    }
    this.alert(errors);
    if (firstNew) this.host.select(firstNew.key, true);
    this.host.refresh();
  }

  private async importSolution(key: number, name: string, text: string): Promise<void> {
    const item = this.host.item(key);
    if (!item) return;
    const v = await this.verify(name, item, text);
    const cur = this.host.item(key);
    if (!v || !cur) return;
    const t = importFile(cur, name, text, v);
    this.host.put(t.item);
    for (const n of t.notes) this.host.log(n.kind, name, n.text);
    if (t.keptChanged) this.host.persist(t.item);
    this.host.select(key, this.host.selectedKey !== key);
  }
}
