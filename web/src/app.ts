// The page: file loading, the instance list, search controls, verification panel and canvas.
// All computing happens in workers (solver pool + one worker for parse/verify requests).

import { fileSource, loadSources, type Source } from './io/load';
import { solutionFileName } from './io/schema';
import { writeZip } from './io/zip';
import { DARK, LIGHT } from './render/draw';
import {
  type Inspectable,
  type TriangleInfo,
  angleHistogram,
  findTriangle,
  meshOfVerified,
  triangleInfo,
} from './render/inspect';
import type { Marker, Mesh, Scene } from './render/renderer';
import { Renderer } from './render/renderer';
import { sceneToSvg } from './render/svg';
import { type Action, SHORTCUTS, actionFor } from './ui/shortcuts';
import { type Theme, initialTheme, otherTheme, saveTheme } from './ui/theme';
import {
  type Item,
  countsLabel,
  downloadable,
  elapsedLabel,
  issueAnchor,
  issueSpan,
  newItem,
  scoreOf,
  statusLabel,
} from './state/items';
import { SolverPool, WorkerRpc, type WorkerLike, poolSize } from './worker/pool';
import { PACES, type Reply, type Verified } from './worker/protocol';

function $(id: string): HTMLElement {
  const el = document.getElementById(id);
  if (!el) throw new Error(`missing element #${id}`);
  return el;
}

/** Sets an element's text only when it differs (an unchanged write still invalidates layout). */
function setText(e: HTMLElement, text: string): void {
  if (e.textContent !== text) e.textContent = text;
}

/** Minimum interval between two stats/list refreshes driven by progress messages alone (≤ 4 per second). */
const UI_INTERVAL_MS = 250;

function el<K extends keyof HTMLElementTagNameMap>(tag: K, cls?: string, text?: string): HTMLElementTagNameMap[K] {
  const e = document.createElement(tag);
  if (cls) e.className = cls;
  if (text !== undefined) e.textContent = text;
  return e;
}

function makeWorker(): WorkerLike {
  return new Worker(new URL('./worker/solver.worker.ts', import.meta.url), {
    type: 'module',
    name: 'nonobtuse',
  }) as unknown as WorkerLike;
}

function download(name: string, data: BlobPart, type: string): void {
  const url = URL.createObjectURL(new Blob([data], { type }));
  const a = document.createElement('a');
  a.href = url;
  a.download = name;
  document.body.append(a);
  a.click();
  a.remove();
  setTimeout(() => URL.revokeObjectURL(url), 10_000);
}

interface Row {
  li: HTMLLIElement;
  status: HTMLSpanElement;
  meta: HTMLDivElement;
  bar: HTMLDivElement;
}

export class App {
  private readonly items: Item[] = [];
  private readonly rows = new Map<number, Row>();
  private readonly orphans = new Map<string, { name: string; text: string }[]>();
  private selected: Item | undefined;
  private selectedIssue = -1;
  private nextKey = 1;
  private nextJob = 1;
  private readonly renderer: Renderer;
  private readonly pool: SolverPool;
  private readonly rpc: WorkerRpc;
  private paceIndex = 3;
  private uiFrame = 0;
  private uiTimer: ReturnType<typeof setTimeout> | undefined;
  private lastUi = 0;
  private readonly pendingRows = new Set<Item>();
  /** what is drawn now (for hover, histogram and SVG export) */
  private scene: Scene | undefined;
  private mesh: Inspectable | undefined;
  private pointer: { x: number; y: number } | undefined;
  private hovered = -1;
  private hoverFrame = 0;
  private histTimer: ReturnType<typeof setTimeout> | undefined;
  private lastHist = -Infinity;
  private histBars: HTMLDivElement[] = [];
  private theme: Theme = 'light';

  constructor() {
    this.renderer = new Renderer($('canvas') as HTMLCanvasElement);
    this.renderer.onPointer = (x, y) => {
      setText($('cursor'), `x ${fmtCoord(x)}   y ${fmtCoord(y)}`);
      this.pointer = { x, y };
      this.scheduleHover();
    };
    this.renderer.onLeave = () => {
      this.pointer = undefined;
      this.scheduleHover();
    };
    this.renderer.onError = (message) => this.log('error', undefined, message);
    this.renderer.onDrawn = (frames) => {
      $('canvas').dataset['frames'] = String(frames);
    };
    // `?workers=N` overrides the pool size (e.g. a portfolio of 2 on a 2-core machine).
    const asked = Number(/(?:^|[?&])workers=(\d+)(?:&|$)/.exec(location.search)?.[1]);
    const size = asked >= 1 && asked <= 16 ? asked : poolSize(navigator.hardwareConcurrency);
    this.pool = new SolverPool(
      makeWorker,
      size,
      {
        reply: (jobId, reply) => this.onJobReply(jobId, reply),
        crashed: (jobId, message) => this.onCrash(jobId, message),
      },
      (PACES[this.paceIndex] ?? PACES[0])!.pace,
      // Spare workers join a job with other seeds and exchange solutions (portfolio.ts).
      { portfolio: true },
    );
    this.rpc = new WorkerRpc(makeWorker, (message) => {
      this.log('error', undefined, `the parse/verify worker crashed (${message}); a new one was started`);
    });
    // Ask the helper worker for the engine version (and surface a load failure early).
    this.probeEngine();
    this.installTheme();
    this.installHistogram();
    this.installControls();
    this.installHelp();
    this.installDrop();
    this.refreshControls();
  }

  // --- theme ------------------------------------------------------------------------------

  private storage(): Storage | undefined {
    try {
      return window.localStorage;
    } catch {
      return undefined;
    }
  }

  private installTheme(): void {
    const media = window.matchMedia?.('(prefers-color-scheme: dark)');
    this.applyTheme(initialTheme(this.storage(), media?.matches ?? false));
    media?.addEventListener('change', (e) => {
      // Follow the system only while the user has not chosen.
      if (this.storage()?.getItem('nonobtuse.theme') == null) this.applyTheme(e.matches ? 'dark' : 'light');
    });
    $('theme').addEventListener('click', () => this.toggleTheme());
  }

  private applyTheme(t: Theme): void {
    this.theme = t;
    document.documentElement.dataset['theme'] = t;
    this.renderer.setPalette(t === 'dark' ? DARK : LIGHT);
    $('theme').setAttribute('aria-pressed', String(t === 'dark'));
  }

  private toggleTheme(): void {
    const t = otherTheme(this.theme);
    saveTheme(this.storage(), t);
    this.applyTheme(t);
  }

  // --- help -------------------------------------------------------------------------------

  private installHelp(): void {
    const table = $('help-table');
    for (const s of SHORTCUTS) {
      const tr = el('tr');
      const k = el('td');
      k.append(el('kbd', undefined, s.label));
      tr.append(k, el('td', undefined, s.description));
      table.append(tr);
    }
    $('help').addEventListener('click', () => this.toggleHelp());
    $('help-close').addEventListener('click', () => this.toggleHelp(false));
    $('help-overlay').addEventListener('click', (e) => {
      if (e.target === $('help-overlay')) this.toggleHelp(false);
    });
  }

  private toggleHelp(show?: boolean): void {
    const o = $('help-overlay');
    const open = show ?? o.hidden;
    o.hidden = !open;
    if (open) $('help-close').focus();
  }

  // --- hover inspection ---------------------------------------------------------------------

  private scheduleHover(): void {
    if (this.hoverFrame !== 0) return;
    this.hoverFrame = requestAnimationFrame(() => {
      this.hoverFrame = 0;
      this.updateHover(false);
    });
  }

  /** Finds the triangle under the pointer; `force` re-reads it after the mesh changed. */
  private updateHover(force: boolean): void {
    const m = this.mesh;
    const p = this.pointer;
    const t = m?.triangles && p ? findTriangle(m.positions, m.triangles, p.x, p.y) : -1;
    if (t === this.hovered && !force) return;
    this.hovered = t;
    const info = m && t >= 0 ? triangleInfo(m, t) : undefined;
    this.renderer.setHighlight(info?.coords);
    this.showInspection(info);
  }

  private showInspection(info: TriangleInfo | undefined): void {
    const box = $('inspect');
    if (!info) {
      box.hidden = true;
      box.textContent = '';
      delete box.dataset['triangle'];
      return;
    }
    const numInput = this.mesh?.numInput ?? 0;
    const name = (v: number): string => (v < numInput ? `p${v}` : `s${v - numInput}`);
    box.textContent = '';
    box.dataset['triangle'] = String(info.index);
    box.append(
      el(
        'div',
        'inspect-head',
        `triangle ${name(info.vertices[0])} ${name(info.vertices[1])} ${name(info.vertices[2])}`,
      ),
    );
    const table = el('table');
    for (let k = 0; k < 3; k++) {
      const cls = info.classes[k] as string;
      const tr = el('tr', `corner ${cls}`);
      tr.dataset['class'] = cls;
      tr.append(
        el('td', undefined, `∠${name(info.vertices[k] as number)}`),
        el('td', 'num', `${(info.degrees[k] as number).toFixed(2)}°`),
        el('td', 'cls', cls),
      );
      table.append(tr);
    }
    box.append(table);
    const edges = el('div', 'inspect-edges');
    for (let k = 0; k < 3; k++) {
      const a = name(info.vertices[k] as number);
      const b = name(info.vertices[(k + 1) % 3] as number);
      const kind = info.edges[k] as string;
      const span = el('span', `edge ${kind}`, `${a}–${b} ${kind}`);
      span.dataset['kind'] = kind;
      edges.append(span);
    }
    box.append(edges);
    box.append(
      el(
        'div',
        'inspect-note muted',
        info.full
          ? 'classes exact (verified solution, rational dot products); degrees are floats'
          : 'obtuse corner exact (solver state); acute vs right once verified; degrees are floats',
      ),
    );
    box.hidden = false;
  }

  // --- angle histogram ----------------------------------------------------------------------

  private installHistogram(): void {
    const h = $('histogram');
    for (let i = 0; i < 18; i++) {
      const bar = el('div', i >= 9 ? 'hbar over' : 'hbar');
      bar.title = `${i * 10}–${i * 10 + 10}°`;
      bar.style.transform = 'scaleY(0)';
      h.append(bar);
      this.histBars.push(bar);
    }
  }

  /** The histogram follows the drawn mesh, refreshed at most a few times per second. */
  private scheduleHistogram(): void {
    if (this.histTimer !== undefined) return;
    const wait = Math.max(0, this.lastHist + UI_INTERVAL_MS - performance.now());
    this.histTimer = setTimeout(() => {
      this.histTimer = undefined;
      this.lastHist = performance.now();
      this.updateHistogram();
    }, wait);
  }

  private updateHistogram(): void {
    const h = $('histogram');
    const m = this.mesh;
    const hist = m?.triangles ? angleHistogram(m) : undefined;
    const max = hist ? Math.max(1, ...hist.bins) : 1;
    this.histBars.forEach((bar, i) => {
      const n = hist?.bins[i] ?? 0;
      // scaleY, not height: a transform needs no layout, only compositing.
      const scale = `scaleY(${(n / max).toFixed(3)})`;
      if (bar.style.transform !== scale) bar.style.transform = scale;
      bar.dataset['count'] = String(n);
      bar.title = `${i * 10}–${i * 10 + 10}°: ${n} corner${n === 1 ? '' : 's'}`;
      bar.classList.toggle('nonzero', n > 0);
    });
    h.dataset['obtuse'] = hist ? String(hist.obtuse) : '';
    h.dataset['corners'] = hist ? String(hist.corners) : '';
    setText(
      $('h-summary'),
      hist && hist.corners > 0
        ? `min ${hist.minDeg.toFixed(1)}° · max ${hist.maxDeg.toFixed(1)}° · ${hist.obtuse} > 90°`
        : '',
    );
  }

  // --- engine ---------------------------------------------------------------------------

  private probeEngine(): void {
    const w = makeWorker();
    w.onmessage = (ev) => {
      const r = ev.data;
      const badge = $('engine');
      if (r.type === 'ready') {
        badge.textContent = r.version;
        badge.classList.remove('error');
      } else if (r.type === 'fatal') {
        badge.textContent = 'engine failed to load';
        badge.classList.add('error');
        this.log('error', undefined, r.message);
      }
      w.terminate();
    };
    w.onerror = (ev) => {
      $('engine').textContent = 'engine failed to load';
      $('engine').classList.add('error');
      this.log('error', undefined, `worker failed to start: ${ev.message ?? 'unknown error'}`);
      w.terminate();
    };
  }

  // --- messages ---------------------------------------------------------------------------

  log(kind: 'info' | 'warn' | 'error', file: string | undefined, text: string): void {
    const li = el('li', kind);
    if (file) {
      li.append(el('span', 'file', file), document.createTextNode(': '));
    }
    li.append(document.createTextNode(text));
    const list = $('messages');
    list.prepend(li);
    while (list.childElementCount > 200) list.lastElementChild?.remove();
  }

  // --- loading ----------------------------------------------------------------------------

  private installDrop(): void {
    const input = $('file-input') as HTMLInputElement;
    $('pick').addEventListener('click', () => input.click());
    input.addEventListener('change', () => {
      const files = [...(input.files ?? [])];
      input.value = '';
      void this.load(files.map(fileSource));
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
        this.log('warn', undefined, 'nothing to load in the drop (drop files, not text)');
        return;
      }
      void this.load(files.map(fileSource));
    });
  }

  async load(sources: Source[]): Promise<void> {
    const classified = await loadSources(sources);
    const instances = classified.filter((c) => c.kind === 'instance');
    const solutions = classified.filter((c) => c.kind === 'solution');
    for (const c of classified) {
      if (c.kind === 'error') this.log('error', c.name, c.message);
    }
    let firstNew: Item | undefined;
    await Promise.all(
      instances.map(async (c) => {
        if (this.items.some((it) => it.uid === c.uid)) {
          this.log('warn', c.name, `instance ${c.uid} is already loaded; kept the first one`);
          return;
        }
        let reply: Reply;
        try {
          reply = await this.rpc.request({ type: 'parse', name: c.name, text: c.text });
        } catch (err) {
          this.log('error', c.name, `could not be checked: ${String(err)}`);
          return;
        }
        if (reply.type === 'error') {
          this.log('error', c.name, `invalid instance: ${reply.message}`);
          return;
        }
        if (reply.type !== 'parsed') return;
        if (this.items.some((it) => it.uid === reply.instance.uid)) {
          this.log('warn', c.name, `instance ${reply.instance.uid} is already loaded; kept the first one`);
          return;
        }
        const item = newItem(this.nextKey++, c.name, c.text, reply.instance);
        this.items.push(item);
        this.addRow(item);
        for (const w of reply.instance.warnings) this.log('warn', c.name, w);
        this.log('info', c.name, `loaded instance ${item.uid} (${item.drawing.points.length / 2} points)`);
        firstNew ??= item;
        const waiting = this.orphans.get(item.uid);
        if (waiting) {
          this.orphans.delete(item.uid);
          for (const s of waiting) void this.importSolution(item, s.name, s.text);
        }
      }),
    );
    for (const s of solutions) {
      const item = this.items.find((it) => it.uid === s.uid);
      if (!item) {
        const list = this.orphans.get(s.uid) ?? [];
        list.push({ name: s.name, text: s.text });
        this.orphans.set(s.uid, list);
        this.log('warn', s.name, `no loaded instance has uid ${s.uid}; load its instance file to verify it`);
        continue;
      }
      await this.importSolution(item, s.name, s.text);
    }
    if (firstNew && (!this.selected || instances.length > 0)) this.select(firstNew, true);
    this.refreshControls();
  }

  private async importSolution(item: Item, name: string, text: string): Promise<void> {
    let reply: Reply;
    try {
      reply = await this.rpc.request({ type: 'verify', instanceJson: item.instanceJson, solutionJson: text });
    } catch (err) {
      this.log('error', name, `could not be verified: ${String(err)}`);
      return;
    }
    if (reply.type === 'error') {
      this.log('error', name, `unreadable solution: ${reply.message}`);
      return;
    }
    if (reply.type !== 'verified') return;
    item.imported = { name, json: text, verified: reply.verified };
    item.view = 'imported';
    const r = reply.verified.report;
    if (r.valid) {
      this.log('info', name, `verified: valid, ${countsLabel(r.obtuse_triangles, r.steiner_points)}`);
    } else {
      this.log('error', name, `verification failed with ${plural(r.errors.length, 'error')}`);
    }
    this.select(item, this.selected !== item);
    this.updateRow(item);
  }

  // --- instance list ----------------------------------------------------------------------

  private addRow(item: Item): void {
    const li = el('li', 'inst');
    li.dataset['uid'] = item.uid;
    li.tabIndex = 0;
    const name = el('div', 'name', item.uid);
    name.title = item.name;
    const status = el('span', 'status');
    const meta = el('div', 'meta');
    const mini = el('div', 'mini');
    const bar = el('div');
    mini.append(bar);
    li.append(name, status, meta, mini);
    li.addEventListener('click', () => this.select(item, true));
    li.addEventListener('keydown', (e) => {
      if (e.key === 'Enter' || e.key === ' ') {
        e.preventDefault();
        this.select(item, true);
      }
    });
    $('instances').append(li);
    this.rows.set(item.key, { li, status, meta, bar });
    this.updateRow(item);
    $('count').textContent = `(${this.items.length})`;
    $('empty').hidden = true;
  }

  private updateRow(item: Item): void {
    const row = this.rows.get(item.key);
    if (!row) return;
    row.li.classList.toggle('selected', item === this.selected);
    row.li.dataset['status'] = item.status;
    setText(row.status, statusLabel(item));
    const statusClass = `status ${item.status}`;
    if (row.status.className !== statusClass) row.status.className = statusClass;
    const p = item.progress;
    const best = scoreOf(item.uid, undefined, undefined).best;
    const parts: string[] = [];
    if (item.solution) {
      const r = item.solution.verified.report;
      parts.push(countsLabel(r.obtuse_triangles, r.steiner_points));
    } else if (p) {
      parts.push(countsLabel(p.obtuse, p.steiner));
    } else {
      parts.push(`${item.drawing.points.length / 2} points`);
    }
    if (best !== undefined) parts.push(`best known ${best}`);
    if (item.imported && item.view === 'imported') {
      parts.push(item.imported.verified.report.valid ? 'file: valid' : 'file: INVALID');
    }
    setText(row.meta, parts.join(' · '));
    const frac =
      item.status === 'verified' || item.status === 'failed'
        ? 1
        : p && item.budgetMs > 0
          ? Math.min(1, p.elapsedMs / item.budgetMs)
          : 0;
    const width = `${(frac * 100).toFixed(1)}%`;
    if (row.bar.style.width !== width) row.bar.style.width = width;
    const barClass = item.status === 'verified' ? 'done' : '';
    if (row.bar.className !== barClass) row.bar.className = barClass;
  }

  private select(item: Item, refit: boolean): void {
    const prev = this.selected;
    this.selected = item;
    this.selectedIssue = -1;
    if (prev && prev !== item) this.updateRow(prev);
    this.updateRow(item);
    this.pool.setLive(item.jobId);
    this.redraw(refit || prev !== item);
    this.refreshControls();
  }

  // --- solving ----------------------------------------------------------------------------

  private options(): { seed: number; timeLimitMs: number } {
    const budget = Number(($('budget') as HTMLInputElement).value);
    const seed = Number(($('seed') as HTMLInputElement).value);
    return {
      timeLimitMs: Number.isFinite(budget) && budget > 0 ? budget * 1000 : 10_000,
      seed: Number.isSafeInteger(seed) && seed >= 0 ? seed : 0,
    };
  }

  private start(item: Item, paused: boolean, from?: { json: string; name: string }): void {
    if (item.status === 'running' || item.status === 'paused' || item.status === 'queued') return;
    const opts = this.options();
    item.startedFrom = from?.name;
    item.jobId = this.nextJob++;
    item.budgetMs = opts.timeLimitMs;
    item.status = 'queued';
    item.progress = undefined;
    item.snapshot = undefined;
    item.snapshots = 0;
    item.error = undefined;
    item.view = 'solver';
    if (item === this.selected) this.pool.setLive(item.jobId);
    this.pool.enqueue({
      id: item.jobId,
      instanceJson: item.instanceJson,
      options: opts,
      paused,
      ...(from ? { startJson: from.json } : {}),
    });
    const seeds = this.pool.seedsOf(item.jobId);
    if (seeds && seeds.length > 1) {
      this.log('info', item.uid, `${seeds.length} workers search it (seeds ${seeds.join(', ')}), exchanging their best solutions`);
    }
    this.updateRow(item);
    if (item === this.selected) {
      this.redraw(false);
      this.refreshControls();
    }
  }

  private itemOfJob(jobId: number): Item | undefined {
    return this.items.find((it) => it.jobId === jobId);
  }

  private onJobReply(jobId: number, reply: Reply): void {
    const item = this.itemOfJob(jobId);
    if (!item) return;
    const prevStatus = item.status;
    switch (reply.type) {
      case 'progress':
        if (item.progress === undefined && item.startedFrom !== undefined) {
          this.log(
            'info',
            item.uid,
            `warm start from ${item.startedFrom}: starts at ${countsLabel(reply.progress.obtuse, reply.progress.steiner)}`,
          );
        }
        item.progress = reply.progress;
        item.status = reply.paused ? 'paused' : 'running';
        if (reply.snapshot) {
          item.snapshot = reply.snapshot;
          item.snapshots++;
        }
        break;
      case 'best':
        item.solution = { json: reply.solutionJson, verified: reply.verified };
        break;
      case 'finished': {
        item.view = 'solver';
        item.progress = reply.progress;
        item.snapshot = reply.snapshot;
        item.snapshots++;
        if (reply.solutionJson !== null && reply.verified) {
          item.solution = { json: reply.solutionJson, verified: reply.verified };
          const r = reply.verified.report;
          item.status = r.valid ? 'verified' : 'failed';
          if (r.valid) {
            this.log('info', item.uid, `solved and verified: ${countsLabel(r.obtuse_triangles, r.steiner_points)}`);
          } else {
            this.log('error', item.uid, `the solver's solution FAILED verification (${r.errors.length} errors)`);
          }
        } else {
          item.status = 'failed';
          this.log('warn', item.uid, 'the search ended without a solution');
        }
        break;
      }
      case 'error':
        item.status = 'error';
        item.error = reply.message;
        this.log('error', item.uid, `solver error: ${reply.message}`);
        break;
      default:
        return;
    }
    if (reply.type === 'progress' && item.status === prevStatus) {
      // Plain progress: refresh the text at most a few times per second (the canvas still
      // follows every snapshot).
      this.throttledUi(item);
      if (item === this.selected) this.redraw(false);
      return;
    }
    this.updateRow(item);
    if (item === this.selected) {
      this.redraw(false);
      this.scheduleUi();
    }
  }

  private throttledUi(item: Item): void {
    this.pendingRows.add(item);
    if (this.uiTimer !== undefined) return;
    const wait = Math.max(0, this.lastUi + UI_INTERVAL_MS - performance.now());
    this.uiTimer = setTimeout(() => {
      this.uiTimer = undefined;
      this.lastUi = performance.now();
      for (const it of this.pendingRows) this.updateRow(it);
      if (this.selected && this.pendingRows.has(this.selected)) this.scheduleUi();
      this.pendingRows.clear();
    }, wait);
  }

  private onCrash(jobId: number | undefined, message: string): void {
    const item = jobId === undefined ? undefined : this.itemOfJob(jobId);
    if (item) {
      item.status = 'error';
      item.error = message;
      this.updateRow(item);
      this.log('error', item.uid, `the worker crashed (${message}); it was replaced, start again to retry`);
      if (item === this.selected) this.scheduleUi();
    } else {
      this.log('error', undefined, `a solver worker crashed (${message}); it was replaced`);
    }
  }

  // --- controls ---------------------------------------------------------------------------

  private installControls(): void {
    const speed = $('speed') as HTMLSelectElement;
    PACES.forEach((p, i) => {
      const o = el('option', undefined, p.label);
      o.value = String(i);
      speed.append(o);
    });
    speed.value = String(this.paceIndex);
    speed.addEventListener('change', () => {
      this.paceIndex = Number(speed.value);
      const p = PACES[this.paceIndex];
      if (p) this.pool.setPace(p.pace);
    });
    $('start').addEventListener('click', () => this.selected && this.start(this.selected, false));
    $('pause').addEventListener('click', () => this.control('pause'));
    $('resume').addEventListener('click', () => this.control('resume'));
    $('step').addEventListener('click', () => {
      const it = this.selected;
      if (!it) return;
      if (it.status === 'paused') this.control('step');
      else if (it.status !== 'running' && it.status !== 'queued') {
        this.start(it, true);
        this.control('step');
      }
    });
    $('stop').addEventListener('click', () => this.control('stop'));
    $('solve-all').addEventListener('click', () => {
      for (const it of this.items) {
        if (it.status === 'loaded' || it.status === 'error' || it.status === 'failed') this.start(it, false);
      }
    });
    $('download').addEventListener('click', () => this.downloadSelected());
    $('improve').addEventListener('click', () => this.improve());
    $('svg').addEventListener('click', () => this.exportSvg());
    $('download-all').addEventListener('click', () => this.downloadAll());
    $('fit').addEventListener('click', () => this.renderer.fit());
    $('clear-messages').addEventListener('click', () => {
      $('messages').textContent = '';
    });
    for (const [id, key] of LAYER_BOXES) {
      const box = $(id) as HTMLInputElement;
      box.addEventListener('change', () => {
        this.renderer.setLayer(key, box.checked);
      });
    }
    document.addEventListener('keydown', (e) => {
      const t = e.target as HTMLElement | null;
      const action = actionFor({
        key: e.key,
        ctrlKey: e.ctrlKey,
        metaKey: e.metaKey,
        altKey: e.altKey,
        targetTag: t?.tagName,
        targetType: t instanceof HTMLInputElement ? t.type : undefined,
      });
      if (!action) return;
      // With the help open, only closing it (or toggling it) does anything.
      if (!$('help-overlay').hidden && action !== 'help' && action !== 'close') return;
      e.preventDefault();
      this.runAction(action);
    });
  }

  private runAction(action: Action): void {
    const it = this.selected;
    const toggleLayer = (key: (typeof LAYER_BOXES)[number][1]): void => {
      const entry = LAYER_BOXES.find((l) => l[1] === key);
      if (!entry) return;
      const box = $(entry[0]) as HTMLInputElement;
      box.checked = !box.checked;
      this.renderer.setLayer(key, box.checked);
    };
    const pan = 80;
    switch (action) {
      case 'help':
        this.toggleHelp();
        return;
      case 'close':
        this.toggleHelp(false);
        return;
      case 'open':
        ($('file-input') as HTMLInputElement).click();
        return;
      case 'fit':
        this.renderer.fit();
        return;
      case 'run':
        if (!it) return;
        if (it.status === 'running') this.control('pause');
        else if (it.status === 'paused') this.control('resume');
        else if (it.status !== 'queued') this.start(it, false);
        return;
      case 'step':
        ($('step') as HTMLButtonElement).click();
        return;
      case 'stop':
        this.control('stop');
        return;
      case 'improve':
        this.improve();
        return;
      case 'zoom-in':
        this.renderer.zoom(1.25);
        return;
      case 'zoom-out':
        this.renderer.zoom(0.8);
        return;
      case 'pan-left':
        this.renderer.pan(pan, 0);
        return;
      case 'pan-right':
        this.renderer.pan(-pan, 0);
        return;
      case 'pan-up':
        this.renderer.pan(0, pan);
        return;
      case 'pan-down':
        this.renderer.pan(0, -pan);
        return;
      case 'layer-triangles':
        toggleLayer('triangles');
        return;
      case 'layer-obtuse':
        toggleLayer('obtuse');
        return;
      case 'layer-steiner':
        toggleLayer('steiner');
        return;
      case 'layer-points':
        toggleLayer('points');
        return;
      case 'layer-constraints':
        toggleLayer('constraints');
        return;
      case 'layer-boundary':
        toggleLayer('boundary');
        return;
      case 'theme':
        this.toggleTheme();
        return;
      case 'svg':
        this.exportSvg();
        return;
      case 'download':
        this.downloadSelected();
        return;
    }
  }

  /** Warm start: the solver continues from the shown verified solution. */
  private improve(): void {
    const it = this.selected;
    const v = this.viewed();
    if (!it || !v || !v.verified.report.valid) return;
    const json = it.view === 'imported' && it.imported ? it.imported.json : it.solution?.json;
    if (json === undefined) return;
    const r = v.verified.report;
    this.log('info', it.uid, `improving ${v.label} (${countsLabel(r.obtuse_triangles, r.steiner_points)}) with the solver`);
    this.start(it, false, { json, name: v.label });
  }

  private exportSvg(): void {
    const it = this.selected;
    if (!it || !this.scene) return;
    const svg = sceneToSvg(
      this.scene,
      this.renderer.view(),
      this.renderer.layers,
      this.theme === 'dark' ? DARK : LIGHT,
      `${it.uid} — ${$('view-sub').textContent ?? ''}`,
    );
    download(`${it.uid}.svg`, svg, 'image/svg+xml');
  }

  private control(action: 'pause' | 'resume' | 'step' | 'stop'): void {
    const it = this.selected;
    if (!it || it.jobId === undefined) return;
    if (action === 'stop' && it.status === 'queued') {
      this.pool.stop(it.jobId);
      it.status = 'loaded';
      this.updateRow(it);
      this.refreshControls();
      return;
    }
    this.pool.control(it.jobId, action);
    if (action === 'pause' && it.status === 'running') it.status = 'paused';
    if (action === 'resume' && it.status === 'paused') it.status = 'running';
    this.updateRow(it);
    this.refreshControls();
  }

  private refreshControls(): void {
    const it = this.selected;
    const s = it?.status;
    const active = s === 'running' || s === 'paused' || s === 'queued';
    ($('start') as HTMLButtonElement).disabled = !it || active;
    ($('pause') as HTMLButtonElement).disabled = s !== 'running';
    ($('resume') as HTMLButtonElement).disabled = s !== 'paused';
    ($('step') as HTMLButtonElement).disabled = !it || s === 'running' || s === 'queued';
    ($('stop') as HTMLButtonElement).disabled = !active;
    ($('solve-all') as HTMLButtonElement).disabled = !this.items.some(
      (x) => x.status === 'loaded' || x.status === 'error' || x.status === 'failed',
    );
    ($('download') as HTMLButtonElement).disabled = !it || !downloadable(it);
    const shown = this.viewed();
    ($('improve') as HTMLButtonElement).disabled = !it || active || !shown || !shown.verified.report.valid;
    ($('svg') as HTMLButtonElement).disabled = !it;
    ($('download-all') as HTMLButtonElement).disabled = !this.items.some((x) => downloadable(x));
    ($('start') as HTMLButtonElement).textContent = it && (s === 'verified' || s === 'failed') ? 'Restart' : 'Start';
    this.updateStats();
    this.updateVerification();
  }

  private scheduleUi(): void {
    if (this.uiFrame !== 0) return;
    this.uiFrame = requestAnimationFrame(() => {
      this.uiFrame = 0;
      this.refreshControls();
    });
  }

  private updateStats(): void {
    const it = this.selected;
    const set = (id: string, text: string): void => setText($(id), text);
    const bar = $('bar');
    if (!it) {
      for (const id of ['s-obtuse', 's-steiner', 's-best', 's-ratio', 's-phase', 's-elapsed']) set(id, '–');
      bar.style.width = '0';
      return;
    }
    const p = it.progress;
    const rep = it.view === 'solver' ? it.solution?.verified.report : it.imported?.verified.report;
    const obtuse = rep && rep.valid ? rep.obtuse_triangles : p?.obtuse;
    const steiner = rep && rep.valid ? rep.steiner_points : p?.steiner;
    const sc = scoreOf(it.uid, steiner, obtuse);
    set('s-obtuse', obtuse === undefined ? '–' : String(obtuse));
    set('s-steiner', steiner === undefined ? '–' : String(steiner));
    set('s-best', sc.best === undefined ? 'n/a' : String(sc.best));
    set(
      's-ratio',
      sc.ratio !== undefined && sc.score !== undefined
        ? `${sc.ratio.toFixed(2)}× · ${sc.score.toFixed(3)}`
        : sc.score !== undefined
          ? `score ${sc.score.toFixed(3)}`
          : '–',
    );
    set('s-phase', it.view === 'imported' ? 'file' : p ? (it.status === 'paused' ? `${p.phase} (paused)` : p.phase) : statusLabel(it));
    set('s-elapsed', p ? elapsedLabel(p.elapsedMs, it.budgetMs) : '–');
    const frac =
      it.status === 'verified' || it.status === 'failed' ? 1 : p && it.budgetMs > 0 ? Math.min(1, p.elapsedMs / it.budgetMs) : 0;
    const width = `${(frac * 100).toFixed(1)}%`;
    if (bar.style.width !== width) bar.style.width = width;
    const barClass = it.status === 'verified' ? 'bar done' : it.status === 'failed' || it.status === 'error' ? 'bar failed' : 'bar';
    if (bar.className !== barClass) bar.className = barClass;
  }

  private viewed(): { verified: Verified; label: string } | undefined {
    const it = this.selected;
    if (!it) return undefined;
    if (it.view === 'imported' && it.imported) return { verified: it.imported.verified, label: it.imported.name };
    if (it.solution) return { verified: it.solution.verified, label: 'solver result' };
    return undefined;
  }

  private updateVerification(): void {
    const verdict = $('verdict');
    const list = $('issues');
    const it = this.selected;
    const v = this.viewed();
    if (list.firstChild) list.textContent = '';
    if (!it || !v) {
      verdict.className = 'verdict muted';
      verdict.dataset['state'] = 'none';
      setText(
        verdict,
        it?.status === 'error'
          ? `Error: ${it.error ?? 'unknown'}`
          : it && (it.status === 'running' || it.status === 'paused' || it.status === 'queued')
            ? 'The best solution is verified when the search ends (or is paused).'
            : 'Nothing verified yet.',
      );
      return;
    }
    const r = v.verified.report;
    if (r.valid) {
      verdict.className = 'verdict ok';
      verdict.dataset['state'] = 'verified';
      verdict.textContent = `✓ verified (${v.label}): ${countsLabel(r.obtuse_triangles, r.steiner_points)}, ${r.triangles} triangles${r.obtuse_triangles === 0 ? ', non-obtuse' : ''}`;
    } else {
      verdict.className = 'verdict bad';
      verdict.dataset['state'] = 'invalid';
      verdict.textContent = `✗ invalid (${v.label}): ${plural(r.errors.length, 'error')}`;
    }
    r.errors.forEach((issue, i) => {
      const li = el('li');
      li.append(el('span', 'kind', issue.kind), document.createTextNode(issue.message));
      if (i === this.selectedIssue) li.classList.add('selected');
      li.title = issue.at ? `at (${issue.at.x}, ${issue.at.y})` : 'click to zoom';
      li.addEventListener('click', () => this.focusIssue(i));
      list.append(li);
    });
  }

  private focusIssue(i: number): void {
    const v = this.viewed();
    if (!v) return;
    const issue = v.verified.report.errors[i];
    if (!issue) return;
    this.selectedIssue = i;
    const anchor = issueAnchor(issue, v.verified.positions);
    const b = this.renderer.bounds();
    const extent = b ? Math.max(b.maxX - b.minX, b.maxY - b.minY) : 1;
    this.redraw(false);
    // A located issue (a crossing, a point) gets a close-up; otherwise show its points/edges.
    const span = issue.at ? extent / 6 : issueSpan(issue, v.verified.positions, extent / 12);
    if (anchor) this.renderer.focus(anchor.x, anchor.y, span);
    this.updateVerification();
  }

  // --- drawing ----------------------------------------------------------------------------

  private redraw(refit: boolean): void {
    const it = this.selected;
    const canvas = $('canvas');
    $('placeholder').classList.toggle('hidden', !!it);
    if (!it) {
      this.scene = undefined;
      this.mesh = undefined;
      this.renderer.setScene(undefined, false);
      this.scheduleHistogram();
      return;
    }
    let mesh: Mesh | undefined;
    const markers: Marker[] = [];
    let sub = '';
    const finished = it.status === 'verified' || it.status === 'failed';
    if (it.view === 'imported' && it.imported) {
      const v = it.imported.verified;
      mesh = meshOfVerified(v);
      const r = v.report;
      sub = `${it.imported.name} · ${r.valid ? countsLabel(r.obtuse_triangles, r.steiner_points) : plural(r.errors.length, 'error')}`;
    } else if (finished && it.solution && it.solution.verified.report.valid) {
      // A finished search shows exactly the verified solution that is offered for download.
      mesh = meshOfVerified(it.solution.verified);
      const r = it.solution.verified.report;
      sub = `#obtuse ${r.obtuse_triangles} · #Steiner ${r.steiner_points} · verified`;
    } else if (it.snapshot) {
      const s = it.snapshot;
      mesh = {
        positions: s.positions,
        numInput: s.numInput,
        triangles: s.triangles,
        obtuse: s.obtuse,
        constrained: s.constrainedEdges,
        changed: it.status === 'verified' || it.status === 'failed' ? new Uint32Array() : s.changed,
      };
      const p = it.progress;
      sub = p ? `#obtuse ${p.obtuse} · #Steiner ${p.steiner} · ${p.phase}` : '';
      if (it.solution && (it.status === 'verified' || it.status === 'failed')) {
        const r = it.solution.verified.report;
        sub = `#obtuse ${r.obtuse_triangles} · #Steiner ${r.steiner_points} · ${r.valid ? 'verified' : 'INVALID'}`;
      }
    } else {
      sub = `${it.drawing.points.length / 2} points · ${it.drawing.constraints.length / 2} constraints`;
    }
    const v = this.viewed();
    if (v && !v.verified.report.valid) {
      v.verified.report.errors.forEach((issue, i) => {
        const a = issueAnchor(issue, v.verified.positions);
        if (a) markers.push({ x: a.x, y: a.y, selected: i === this.selectedIssue });
      });
    }
    const scene: Scene = {
      points: it.drawing.points,
      boundary: it.drawing.boundary,
      constraints: it.drawing.constraints,
      mesh,
      markers,
    };
    setText($('view-title'), it.uid);
    setText($('view-sub'), sub);
    canvas.dataset['uid'] = it.uid;
    canvas.dataset['snapshots'] = String(it.snapshots);
    canvas.dataset['mesh'] = mesh ? meshDigest(mesh) : '';
    this.scene = scene;
    const meshChanged = mesh !== this.mesh;
    this.mesh = mesh;
    this.renderer.setScene(scene, refit);
    if (meshChanged) {
      this.scheduleHistogram();
      if (this.pointer || this.hovered >= 0) this.updateHover(true);
    }
  }

  // --- downloads --------------------------------------------------------------------------

  private downloadSelected(): void {
    const it = this.selected;
    const s = it && downloadable(it);
    if (!it || !s) return;
    download(solutionFileName(it.uid), s.json, 'application/json');
  }

  private downloadAll(): void {
    const files = this.items.flatMap((it) => {
      const s = downloadable(it);
      return s ? [{ name: solutionFileName(it.uid), text: s.json }] : [];
    });
    if (files.length === 0) return;
    const zip = writeZip(files);
    download(files.length === 1 ? 'solution.zip' : 'solutions.zip', zip as Uint8Array<ArrayBuffer>, 'application/zip');
    this.log('info', undefined, `downloaded a zip of ${files.length} verified solution${files.length === 1 ? '' : 's'}`);
  }
}

/** Layer checkboxes and the renderer layer each one drives. */
const LAYER_BOXES = [
  ['l-tri', 'triangles'],
  ['l-obtuse', 'obtuse'],
  ['l-steiner', 'steiner'],
  ['l-points', 'points'],
  ['l-constraints', 'constraints'],
  ['l-boundary', 'boundary'],
] as const;

function plural(n: number, word: string): string {
  return `${n} ${word}${n === 1 ? '' : 's'}`;
}

/** Short fingerprint of what is drawn (tests use it to see that the animation changes). */
function meshDigest(m: Mesh): string {
  let h = 0;
  const p = m.positions;
  for (let i = 0; i < p.length; i++) {
    const v = p[i] as number;
    if (Number.isFinite(v)) h = (h * 31 + Math.round(v * 1024)) | 0;
  }
  const t = m.triangles ?? m.edges;
  if (t) for (let i = 0; i < t.length; i++) h = (h * 31 + (t[i] as number)) | 0;
  return `${p.length / 2}:${(m.triangles?.length ?? 0) / 3}:${(h >>> 0).toString(16)}`;
}

function fmtCoord(v: number): string {
  const a = Math.abs(v);
  if (a >= 1e5) return v.toFixed(0);
  if (a >= 100) return v.toFixed(1);
  return v.toPrecision(4);
}
