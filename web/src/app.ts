// The page's wiring: owns the list of items and the selection, and connects the views (ui/*),
// the job controller (ui/jobs.ts), loading (io/*) and storage (io/store.ts). Every state change
// of an item goes through the pure transitions of state/job.ts; what is drawn is chosen by
// state/scene.ts.

import { bestKnown } from './data/best_known';
import type { Inspectable } from './render/inspect';
import { Renderer } from './render/renderer';
import { sceneToSvg } from './render/svg';
import { type Item, countsLabel, isActive, issueAnchor, issueSpan } from './state/items';
import { type Transition, originLabel, reachedBest } from './state/job';
import { compareSolutions } from './state/compare';
import { type Shown, badgeOf, chooseShown, meshDigest, sceneOf } from './state/scene';
import { type Commands, actionTable, installControls, readOptions, refreshButtons, stopAtBest } from './ui/controls';
import { $, el, setText } from './ui/dom';
import { saveKept, saveOther, saveSvg, saveZip } from './ui/downloads';
import { Help } from './ui/help';
import type { Host, LogKind } from './ui/host';
import { Inspector } from './ui/inspector';
import { Jobs, probeEngine } from './ui/jobs';
import { installKeys } from './ui/keys';
import { InstanceList } from './ui/list';
import { Loading } from './ui/loading';
import { Panel } from './ui/panel';
import { Persistence } from './ui/persistence';
import { ThemeControl } from './ui/themeControl';
import { WorkerRpc, poolSize } from './worker/pool';
import { PACES } from './worker/protocol';

export class App implements Host, Commands {
  items: Item[] = [];
  selectedKey: number | undefined;
  private selectedIssue = -1;
  /** draw the other solution over the kept one */
  private comparing = false;
  private keys = 1;
  private readonly renderer: Renderer;
  private readonly inspector: Inspector;
  private readonly panel = new Panel();
  private readonly list: InstanceList;
  private readonly help = new Help();
  private readonly theme: ThemeControl;
  private readonly jobs: Jobs;
  private readonly rpc: WorkerRpc;
  private readonly loading: Loading;
  private readonly storage: Persistence;
  private shown: Shown | undefined;
  private meshKey: unknown;
  private mesh: Inspectable | undefined;
  private scene: ReturnType<typeof sceneOf>['scene'] | undefined;

  constructor() {
    this.renderer = new Renderer($('canvas') as HTMLCanvasElement);
    this.renderer.onError = (message) => this.log('error', undefined, message);
    this.renderer.onDrawn = (frames, ms) => {
      const c = $('canvas');
      c.dataset['drawMs'] = ms.toFixed(2);
      c.dataset['frames'] = String(frames);
    };
    this.inspector = new Inspector(this.renderer);
    this.theme = new ThemeControl(this.renderer);
    this.list = new InstanceList({ select: (it) => this.select(it.key, true), remove: (it) => this.remove([it]) });
    this.panel.onIssue = (i) => this.focusIssue(i);
    // `?workers=N` overrides the pool size (e.g. a portfolio of 2 on a 2-core machine).
    const asked = Number(/(?:^|[?&])workers=(\d+)(?:&|$)/.exec(location.search)?.[1]);
    const size = asked >= 1 && asked <= 16 ? asked : poolSize(navigator.hardwareConcurrency);
    this.jobs = new Jobs(size, PACES[3]!.pace, {
      item: (key) => this.items.find((it) => it.key === key),
      changed: (t, before) => this.changed(t, before),
      log: (kind, file, text) => this.log(kind, file, text),
    });
    this.rpc = new WorkerRpc(Jobs.worker, (message) => {
      this.log('error', undefined, `the parse/verify worker crashed (${message}); a new one was started`);
    });
    this.loading = new Loading(this, this.rpc);
    this.storage = new Persistence(this, this.loading);
    probeEngine((k, f, t) => this.log(k, f, t));
    installControls(this, this.renderer);
    installKeys(actionTable(this, this.renderer), () => this.help.open);
    window.addEventListener('beforeunload', (e) => {
      // Leaving ends running searches; their best so far is stored, the rest of the run is not.
      if (this.items.some(isActive)) {
        e.preventDefault();
        e.returnValue = '';
      }
    });
    this.refresh();
    void this.storage.open();
  }

  private get selected(): Item | undefined {
    return this.item(this.selectedKey ?? -1);
  }

  item(key: number): Item | undefined {
    return this.items.find((it) => it.key === key);
  }

  nextKey(): number {
    return this.keys++;
  }

  add(item: Item): void {
    this.items.push(item);
    this.list.add(item, this.items.length);
    this.list.update(item, false);
  }

  /** Replaces the item with the same key (silently: no row refresh). */
  private replace(item: Item): void {
    const i = this.items.findIndex((it) => it.key === item.key);
    if (i >= 0) this.items[i] = item;
  }

  put(item: Item): void {
    this.replace(item);
    this.list.update(item, item.key === this.selectedKey);
    if (item.key === this.selectedKey) this.redraw(false);
  }

  persist(item: Item, blob?: Blob): void {
    this.storage.save(item, blob);
  }

  // --- messages ---------------------------------------------------------------------------

  log(kind: LogKind, file: string | undefined, text: string): void {
    const li = el('li', kind);
    if (file) li.append(el('span', 'file', file), document.createTextNode(': '));
    li.append(document.createTextNode(text));
    const list = $('messages');
    list.prepend(li);
    while (list.childElementCount > 200) list.lastElementChild?.remove();
  }

  // --- item changes -----------------------------------------------------------------------

  private changed(t: Transition, before: Item): void {
    let item = t.item;
    this.replace(item);
    for (const n of t.notes) this.log(n.kind, item.uid, n.text);
    if (t.keptChanged) this.persist(item);
    const best = bestKnown(item.uid);
    if (stopAtBest() && reachedBest(item, before, best)) {
      this.log('info', item.uid, `reached the best known count (${best}); stopping`);
      item = this.jobs.stop(item);
      this.replace(item);
    }
    if (item.status === before.status && !t.keptChanged && t.notes.length === 0) {
      // Plain progress: the row at most a few times per second; the canvas follows every snapshot.
      this.list.later(item, () => this.items, this.selectedKey, this.jobs.pool.size);
      if (item.key === this.selectedKey) this.redraw(false);
      return;
    }
    this.list.update(item, item.key === this.selectedKey);
    if (item.key === this.selectedKey) this.redraw(false);
    // At once, not on the next frame: the row, the verdict and Download change together.
    this.refresh();
  }

  // --- selection and removal ---------------------------------------------------------------

  select(key: number, refit: boolean): void {
    const prev = this.selected;
    this.selectedKey = key;
    this.selectedIssue = -1;
    if (prev && prev.key !== key) this.list.update(prev, false);
    const it = this.selected;
    if (!it) return;
    this.list.update(it, true);
    this.jobs.setLive(it);
    this.redraw(refit || prev?.key !== key);
    this.refresh();
  }

  private remove(which: Item[]): void {
    for (const it of which) {
      this.jobs.drop(it);
      this.items = this.items.filter((x) => x.key !== it.key);
      this.list.delete(it, this.items.length);
      this.storage.forget(it.uid);
      this.log('info', it.uid, 'removed (and forgotten by this browser)');
    }
    if (this.selected === undefined) {
      this.selectedKey = undefined;
      const first = this.items[0];
      if (first) this.select(first.key, true);
      else this.redraw(true);
    }
    this.refresh();
  }

  // --- commands (ui/controls.ts wires buttons and keys to them) -----------------------------

  private startItem(item: Item, paused: boolean, from?: { json: string; name: string }): Item | undefined {
    if (isActive(item)) return undefined;
    const opts = readOptions((k, f, t) => this.log(k, f, t));
    if (!opts) return undefined;
    const next = this.jobs.start(item, opts, paused, item.key === this.selectedKey, from);
    this.put(next);
    this.refresh();
    return next;
  }

  /** Applies `f` to the selected item. */
  private apply(f: (it: Item) => Item): void {
    const it = this.selected;
    if (!it) return;
    this.put(f(it));
    this.refresh();
  }

  start(): void {
    if (this.selected) this.startItem(this.selected, false);
  }

  run(): void {
    const s = this.selected?.status;
    if (s === 'running') this.pause();
    else if (s === 'paused') this.resume();
    else if (s !== 'queued') this.start();
  }

  pause(): void {
    this.apply((x) => this.jobs.control(x, 'pause'));
  }

  resume(): void {
    this.apply((x) => this.jobs.control(x, 'resume'));
  }

  step(): void {
    const it = this.selected;
    if (!it) return;
    if (it.status === 'paused') this.jobs.control(it, 'step');
    else if (!isActive(it)) {
      const next = this.startItem(it, true);
      if (next) this.jobs.control(next, 'step');
    }
  }

  stop(): void {
    this.apply((x) => this.jobs.stop(x));
  }

  /** Warm start: the solver continues from the shown verified solution. */
  improve(): void {
    const it = this.selected;
    const s = this.shown;
    if (!it || isActive(it) || s?.kind !== 'solution' || !s.cand.verified.report.valid) return;
    const r = s.cand.verified.report;
    const label = originLabel(s.cand);
    this.log('info', it.uid, `improving ${label} (${countsLabel(r.obtuse_triangles, r.steiner_points)}) with the solver`);
    this.startItem(it, false, { json: s.cand.json, name: s.cand.origin.kind === 'file' ? s.cand.origin.name : label });
  }

  solveAll(): void {
    for (const it of this.items) if (!isActive(it) && it.status !== 'verified' && !this.startItem(it, false)) return;
  }

  stopAll(): void {
    for (const it of this.items) this.put(this.jobs.stop(it));
    this.refresh();
  }

  removeAll(): void {
    this.remove([...this.items]);
  }

  toggleCompare(): void {
    this.comparing = !this.comparing;
    // Compare draws the other solution over the kept one.
    this.apply((x) => ({ ...x, view: 'kept' }));
  }

  toggleOther(): void {
    if (this.selected?.other) this.apply((x) => ({ ...x, view: x.view === 'other' ? 'kept' : 'other' }));
  }

  downloadKept(): void {
    saveKept((k, f, t) => this.log(k, f, t), this.selected);
  }

  downloadOther(): void {
    saveOther((k, f, t) => this.log(k, f, t), this.selected);
  }

  downloadZip(): void {
    saveZip((k, f, t) => this.log(k, f, t), this.items);
  }

  forgetStored(): void {
    void this.storage.clear();
  }

  setPace(index: number): void {
    const p = PACES[index];
    if (p) this.jobs.pool.setPace(p.pace);
  }

  toggleTheme(): void {
    this.theme.toggle();
  }

  toggleHelp(show?: boolean): void {
    this.help.toggle(show);
  }

  refresh(): void {
    const it = this.selected;
    const shown = this.shown;
    refreshButtons(this.items, it, shown);
    this.panel.stats(it, shown);
    this.panel.verification(it, shown, this.selectedIssue);
    this.list.totals(this.items, this.jobs.pool.size);
  }

  private focusIssue(i: number): void {
    const it = this.selected;
    const o = it?.other;
    if (!it || !o) return;
    const issue = o.verified.report.errors[i];
    if (!issue) return;
    if (it.view !== 'other') this.replace({ ...it, view: 'other' });
    this.selectedIssue = i;
    const anchor = issueAnchor(issue, o.verified.positions);
    const b = this.renderer.bounds();
    const extent = b ? Math.max(b.maxX - b.minX, b.maxY - b.minY) : 1;
    this.redraw(false);
    // A located issue (a crossing, a point) gets a close-up; otherwise show its points/edges.
    const span = issue.at ? extent / 6 : issueSpan(issue, o.verified.positions, extent / 12);
    if (anchor) this.renderer.focus(anchor.x, anchor.y, span);
    this.refresh();
  }

  exportSvg(): void {
    const it = this.selected;
    if (!it || !this.scene) return;
    saveSvg(it.uid, sceneToSvg(this.scene, this.renderer.view(), this.renderer.layers, this.theme.palette, `${it.uid} — ${$('view-sub').textContent ?? ''}`));
  }

  // --- drawing ----------------------------------------------------------------------------

  private redraw(refit: boolean): void {
    const it = this.selected;
    const canvas = $('canvas');
    $('placeholder').classList.toggle('hidden', !!it);
    $('stage').classList.toggle('empty', !it);
    if (!it) {
      this.shown = undefined;
      this.scene = undefined;
      this.mesh = undefined;
      this.meshKey = undefined;
      setText($('view-title'), '');
      setText($('view-sub'), '');
      this.renderer.setScene(undefined, false);
      this.inspector.setMesh(undefined);
      this.panel.describe(undefined, undefined, '');
      return;
    }
    const shown = chooseShown(it);
    const built = sceneOf(it, shown, this.selectedIssue);
    const cmp = this.comparing && it.kept && it.other && shown.kind === 'solution' ? it.other.verified : undefined;
    if (cmp) built.scene.compare = { positions: cmp.positions, edges: cmp.edges, numInput: cmp.numInput };
    this.panel.comparison(cmp && it.kept ? compareSolutions(it.kept.verified, cmp) : undefined);
    // Same snapshot or solution as last time: keep the mesh object (hover, histogram caches).
    const key = shown.kind === 'live' ? it.snapshot : shown.kind === 'solution' ? shown.cand : undefined;
    if (key !== undefined && key === this.meshKey && this.mesh) built.scene.mesh = this.mesh;
    else this.mesh = built.mesh;
    this.meshKey = key;
    const badge = cmp && it.other ? `compare: ${badgeOf(it, shown)} vs not kept ${originLabel(it.other)} (dashed)` : badgeOf(it, shown);
    setText($('view-title'), it.uid);
    setText($('view-sub'), badge);
    canvas.dataset['uid'] = it.uid;
    canvas.dataset['shown'] = shown.kind === 'solution' ? shown.which : shown.kind;
    canvas.dataset['snapshots'] = String(it.snapshots);
    canvas.dataset['mesh'] = this.mesh ? meshDigest(this.mesh) : '';
    this.shown = shown;
    this.scene = built.scene;
    this.renderer.setScene(built.scene, refit);
    this.inspector.setMesh(this.mesh);
    this.panel.stats(it, shown);
    this.panel.describe(it, shown, badge);
  }
}
