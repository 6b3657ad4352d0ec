// The instance list: one row per loaded instance (full uid, status, kept counts, budget bar, a
// remove button) and the batch totals line. Owns #instances, #count, #empty and #totals.

import { batchTotals, totalsLabel } from '../state/batch';
import { type Item, countsLabel, isActive, scoreOf, statusLabel } from '../state/items';
import { originShort } from '../state/job';
import { $, el, setText } from './dom';

interface Row {
  li: HTMLLIElement;
  status: HTMLSpanElement;
  meta: HTMLDivElement;
  bar: HTMLDivElement;
}

export interface ListEvents {
  select(item: Item): void;
  remove(item: Item): void;
}

/** Minimum interval between two row refreshes driven by progress messages alone. */
const ROW_INTERVAL_MS = 250;

export class InstanceList {
  private readonly rows = new Map<number, Row>();
  private timer: ReturnType<typeof setTimeout> | undefined;
  private last = 0;
  private readonly pending = new Set<number>();

  constructor(private readonly events: ListEvents) {}

  add(item: Item, count: number): void {
    const li = el('li', 'inst');
    li.dataset['uid'] = item.uid;
    li.tabIndex = 0;
    // The whole uid, wrapped: truncating made rows of long uids read the same.
    const name = el('div', 'name', item.uid);
    name.title = item.name;
    const status = el('span', 'status');
    const remove = el('button', 'btn tiny remove', '×');
    remove.type = 'button';
    remove.title = `remove ${item.uid} (stops its search, forgets its stored copy)`;
    remove.setAttribute('aria-label', `remove ${item.uid}`);
    remove.addEventListener('click', (e) => {
      e.stopPropagation();
      this.events.remove(item);
    });
    const meta = el('div', 'meta');
    const mini = el('div', 'mini');
    const bar = el('div');
    mini.append(bar);
    li.append(name, status, remove, meta, mini);
    li.addEventListener('click', () => this.events.select(item));
    li.addEventListener('keydown', (e) => {
      if (e.target !== li) return;
      if (e.key === 'Enter' || e.key === ' ') {
        e.preventDefault();
        this.events.select(item);
      }
    });
    $('instances').append(li);
    this.rows.set(item.key, { li, status, meta, bar });
    this.setCount(count);
  }

  delete(item: Item, count: number): void {
    this.rows.get(item.key)?.li.remove();
    this.rows.delete(item.key);
    this.setCount(count);
  }

  private setCount(count: number): void {
    setText($('count'), count > 0 ? `(${count})` : '');
    $('empty').hidden = count > 0;
  }

  update(item: Item, selected: boolean): void {
    const row = this.rows.get(item.key);
    if (!row) return;
    row.li.classList.toggle('selected', selected);
    row.li.setAttribute('aria-selected', String(selected));
    row.li.dataset['status'] = item.status;
    setText(row.status, statusLabel(item));
    const statusClass = `status ${item.status}`;
    if (row.status.className !== statusClass) row.status.className = statusClass;
    const p = item.progress;
    const best = scoreOf(item.uid, undefined, undefined).best;
    const parts: string[] = [];
    const k = item.kept;
    if (isActive(item) && p) parts.push(`run ${item.run?.n ?? ''}: ${countsLabel(p.obtuse, p.steiner)}`);
    if (k) {
      const r = k.verified.report;
      parts.push(`kept ${countsLabel(r.obtuse_triangles, r.steiner_points)} (${originShort(k.origin)})`);
    } else if (!isActive(item)) {
      parts.push(`${item.drawing.points.length / 2} points`);
    }
    if (best !== undefined) parts.push(`best known ${best}`);
    setText(row.meta, parts.join(' · '));
    const budget = item.run?.budgetMs ?? 0;
    const done = item.status === 'verified' || item.status === 'obtuse' || item.status === 'failed';
    const frac = done ? 1 : p && budget > 0 && isActive(item) ? Math.min(1, p.elapsedMs / budget) : 0;
    const width = `${(frac * 100).toFixed(1)}%`;
    if (row.bar.style.width !== width) row.bar.style.width = width;
    const barClass = item.status === 'verified' ? 'done' : '';
    if (row.bar.className !== barClass) row.bar.className = barClass;
  }

  /** Refreshes the item's row (and the totals) soon, at most a few times per second. */
  later(item: Item, items: () => readonly Item[], selectedKey: number | undefined, workers: number): void {
    this.pending.add(item.key);
    if (this.timer !== undefined) return;
    const wait = Math.max(0, this.last + ROW_INTERVAL_MS - performance.now());
    this.timer = setTimeout(() => {
      this.timer = undefined;
      this.last = performance.now();
      const all = items();
      for (const it of all) if (this.pending.has(it.key)) this.update(it, it.key === selectedKey);
      this.pending.clear();
      this.totals(all, workers);
    }, wait);
  }

  totals(items: readonly Item[], workers: number): void {
    setText($('totals'), totalsLabel(batchTotals(items, workers)));
  }
}
