// The stats and verification cards, the best-count plot and the screen-reader table. Every number
// here comes from the same `Shown` as the canvas badge (state/scene.ts), and the verdict names
// the kept solution, which is exactly what Download saves.

import { type HistoryPoint, type Item, elapsedLabel, formatMs, isActive, issueAnchor, scoreOf } from '../state/items';
import { originLabel, verdictOf } from '../state/job';
import type { Comparison } from '../state/compare';
import type { Shown } from '../state/scene';
import { $, el, plural, setText } from './dom';

/** SVG path over time (x: ms) of the Steiner count of every state, or (`best`) of the best
 * non-obtuse count so far, scaled into w × h. A step line. Pure. */
export function plotPath(history: readonly HistoryPoint[], w: number, h: number, best: boolean): string {
  const pts = best
    ? history.flatMap((p) => (p.best === null ? [] : [{ ms: p.ms, steiner: p.best }]))
    : history.map((p) => ({ ms: p.ms, steiner: p.steiner }));
  if (pts.length === 0) return '';
  const t1 = Math.max(1, ...history.map((p) => p.ms));
  const all = history.flatMap((p) => (p.best === null ? [p.steiner] : [p.steiner, p.best]));
  const lo = Math.min(...all);
  const hi = Math.max(lo + 1, ...all);
  const x = (ms: number): string => ((ms / t1) * w).toFixed(1);
  const y = (s: number): string => (h - ((s - lo) / (hi - lo)) * h).toFixed(1);
  // A step line: the count holds until the next change.
  let d = `M${x(pts[0]!.ms)},${y(pts[0]!.steiner)}`;
  for (let i = 1; i < pts.length; i++) d += `H${x(pts[i]!.ms)}V${y(pts[i]!.steiner)}`;
  return d;
}

export class Panel {
  onIssue: ((i: number) => void) | undefined;

  stats(item: Item | undefined, shown: Shown | undefined): void {
    const set = (id: string, text: string): void => setText($(id), text);
    const bar = $('bar');
    if (!item || !shown) {
      for (const id of ['s-source', 's-obtuse', 's-steiner', 's-best', 's-ratio', 's-phase', 's-elapsed', 's-first']) set(id, '–');
      bar.style.width = '0';
      return;
    }
    const obtuse = shown.kind === 'instance' ? undefined : shown.obtuse;
    const steiner = shown.kind === 'instance' ? undefined : shown.steiner;
    const sc = scoreOf(item.uid, steiner, obtuse);
    set('s-source', shown.label);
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
    const p = item.progress;
    const live = shown.kind === 'live';
    set('s-phase', live && p ? (item.status === 'paused' ? `${p.phase} (paused)` : p.phase) : shown.kind === 'solution' ? 'solution' : '–');
    const budget = item.run?.budgetMs ?? 0;
    set('s-elapsed', p && item.run ? elapsedLabel(p.elapsedMs, budget) : '–');
    const first = item.run?.firstNonObtuseMs;
    set('s-first', first === null || first === undefined ? (item.run ? 'not yet' : '–') : formatMs(first));
    const done = item.status === 'verified' || item.status === 'obtuse' || item.status === 'failed';
    const frac = done ? 1 : p && budget > 0 && isActive(item) ? Math.min(1, p.elapsedMs / budget) : 0;
    const width = `${(frac * 100).toFixed(1)}%`;
    if (bar.style.width !== width) bar.style.width = width;
    const barClass = item.status === 'verified' ? 'bar done' : item.status === 'failed' || item.status === 'error' ? 'bar failed' : 'bar';
    if (bar.className !== barClass) bar.className = barClass;
    this.plot(item);
  }

  private plot(item: Item): void {
    const svg = $('plot');
    const h = item.run?.history ?? [];
    const all = plotPath(h, 200, 60, false);
    const ok = plotPath(h, 200, 60, true);
    const lines = svg.querySelectorAll('path');
    lines[0]?.setAttribute('d', all);
    lines[1]?.setAttribute('d', ok);
    svg.dataset['points'] = String(h.length);
    const last = h[h.length - 1];
    setText(
      $('plot-caption'),
      last
        ? `run ${item.run?.n} over ${formatMs(last.ms)}: now ${last.steiner} Steiner${last.obtuse > 0 ? `, ${last.obtuse} obtuse` : ''}; best non-obtuse ${last.best ?? 'none yet'}`
        : 'no run yet',
    );
  }

  verification(item: Item | undefined, shown: Shown | undefined, selectedIssue: number): void {
    const verdict = $('verdict');
    const k = item?.kept;
    if (!item || !k) {
      verdict.className = 'verdict muted';
      verdict.dataset['state'] = 'none';
      setText(
        verdict,
        item?.status === 'error'
          ? `Error: ${item.error ?? 'unknown'}`
          : item && isActive(item)
            ? 'Nothing kept yet: the best solution is verified while the search runs and when it ends.'
            : 'Nothing verified yet.',
      );
    } else {
      const r = k.verified.report;
      const v = verdictOf(r);
      verdict.className = `verdict ${v.state === 'verified' ? 'ok' : 'warn'}`;
      verdict.dataset['state'] = v.state;
      verdict.dataset['source'] = originLabel(k);
      verdict.dataset['steiner'] = String(r.steiner_points);
      verdict.dataset['obtuse'] = String(r.obtuse_triangles);
      setText(
        verdict,
        `${v.state === 'verified' ? '✓' : '△'} kept, ${v.words} (${originLabel(k)}): ${r.obtuse_triangles} obtuse · ${r.steiner_points} Steiner, ${r.triangles} triangles. Download gives this file.`,
      );
    }
    this.other(item, shown, selectedIssue);
  }

  private other(item: Item | undefined, shown: Shown | undefined, selectedIssue: number): void {
    const box = $('other');
    const o = item?.other;
    const list = $('issues');
    if (list.firstChild) list.textContent = '';
    if (!item || !o) {
      box.hidden = true;
      box.dataset['state'] = 'none';
      return;
    }
    box.hidden = false;
    const r = o.verified.report;
    const v = verdictOf(r);
    box.dataset['state'] = v.state;
    const text = $('other-text');
    text.className = `verdict ${v.state === 'invalid' ? 'bad' : 'muted'}`;
    setText(
      text,
      r.valid
        ? `Not kept (${originLabel(o)}): ${v.words}, ${r.obtuse_triangles} obtuse · ${r.steiner_points} Steiner, not better than the kept one.`
        : `✗ Not kept (${originLabel(o)}): invalid, ${plural(r.errors.length, 'error')}.`,
    );
    const showing = shown?.kind === 'solution' && shown.which === 'other';
    const toggle = $('show-other') as HTMLButtonElement;
    setText(toggle, showing ? 'Show kept' : 'Show it');
    toggle.disabled = !item.kept && showing;
    ($('download-other') as HTMLButtonElement).hidden = !r.valid;
    r.errors.forEach((issue, i) => {
      const li = el('li');
      li.append(el('span', 'kind', issue.kind), document.createTextNode(issue.message));
      if (i === selectedIssue) li.classList.add('selected');
      const a = issueAnchor(issue, o.verified.positions);
      li.title = a ? 'click to zoom' : '';
      li.tabIndex = 0;
      li.addEventListener('click', () => this.onIssue?.(i));
      list.append(li);
    });
  }

  /** Counts of the kept and the other solution side by side (compare mode), or hidden. */
  comparison(c: Comparison | undefined): void {
    const t = $('compare-table');
    t.textContent = '';
    t.hidden = !c;
    $('compare').setAttribute('aria-pressed', String(!!c));
    if (!c) return;
    const head = el('tr');
    head.append(el('th'), el('th', undefined, 'kept (solid, dots)'), el('th', undefined, 'this one (dashed, squares)'));
    t.append(head);
    const row = (k: string, a: string, b: string): void => {
      const tr = el('tr');
      tr.append(el('th', undefined, k), el('td', 'num', a), el('td', 'num', b));
      t.append(tr);
    };
    row('obtuse', String(c.a.obtuse), c.b.valid ? String(c.b.obtuse) : 'invalid');
    row('Steiner', String(c.a.steiner), String(c.b.steiner));
    row('only here', String(c.a.own), String(c.b.own));
    row('shared', String(c.shared), String(c.shared));
  }

  /** The screen-reader alternative of the canvas: what is drawn, as a table. */
  describe(item: Item | undefined, shown: Shown | undefined, badge: string): void {
    const body = $('canvas-table-body');
    body.textContent = '';
    const row = (k: string, v: string): void => {
      const tr = el('tr');
      tr.append(el('th', undefined, k), el('td', undefined, v));
      body.append(tr);
    };
    if (!item || !shown) {
      row('canvas', 'empty: no instance loaded');
      return;
    }
    row('instance', `${item.uid} (${item.drawing.points.length / 2} points)`);
    row('drawn', badge);
    if (item.kept) {
      const r = item.kept.verified.report;
      row('kept solution', `${verdictOf(r).words}: ${r.obtuse_triangles} obtuse, ${r.steiner_points} Steiner (${originLabel(item.kept)})`);
    }
    if (shown.kind === 'solution') {
      for (const issue of shown.cand.verified.report.errors) row(`error: ${issue.kind}`, issue.message);
    }
  }
}
