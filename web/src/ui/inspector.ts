// Inspection of the drawn mesh: the triangle under the pointer (angles, classes, edge kinds),
// the x/y readout and the angle histogram. Owns #inspect, #cursor, #histogram and #h-summary.

import { type Inspectable, type TriangleInfo, angleHistogram, findTriangle, triangleInfo } from '../render/inspect';
import type { Renderer } from '../render/renderer';
import { $, el, setText } from './dom';

/** Minimum interval between two histogram refreshes (≤ 4 per second). */
const HIST_INTERVAL_MS = 250;
/** A non-empty bin is never drawn lower than this fraction of the box (24 obtuse corners among
 * 3,000 must still be seen). */
export const MIN_BAR = 0.08;

/** Bar heights (0..1) of histogram bins: square-root scale, non-empty bins at least MIN_BAR. */
export function barScales(bins: readonly number[]): number[] {
  const max = Math.max(1, ...bins);
  return bins.map((n) => (n <= 0 ? 0 : Math.max(MIN_BAR, Math.sqrt(n / max))));
}

/** CSS class of a corner class ("not obtuse" must not carry the `obtuse` class). */
export function cornerClass(cls: string): string {
  return cls.replace(/\s+/g, '-');
}

function fmtCoord(v: number): string {
  const a = Math.abs(v);
  if (a >= 1e5) return v.toFixed(0);
  if (a >= 100) return v.toFixed(1);
  return v.toPrecision(4);
}

export class Inspector {
  private mesh: Inspectable | undefined;
  private pointer: { x: number; y: number } | undefined;
  private hovered = -1;
  private hoverFrame = 0;
  private histTimer: ReturnType<typeof setTimeout> | undefined;
  private lastHist = -Infinity;
  private readonly bars: HTMLDivElement[] = [];

  constructor(private readonly renderer: Renderer) {
    const h = $('histogram');
    for (let i = 0; i < 18; i++) {
      const bar = el('div', i >= 9 ? 'hbar over' : 'hbar');
      bar.title = `${i * 10}–${i * 10 + 10}°`;
      bar.style.transform = 'scaleY(0)';
      h.append(bar);
      this.bars.push(bar);
    }
    // The renderer reports the world point under the pointer after moves AND after camera
    // changes (zoom keys, fit), so the readout and highlight never go stale.
    renderer.onPointer = (x, y) => {
      setText($('cursor'), `x ${fmtCoord(x)}   y ${fmtCoord(y)}`);
      this.pointer = { x, y };
      this.scheduleHover();
    };
    renderer.onLeave = () => {
      this.pointer = undefined;
      this.scheduleHover();
    };
  }

  /** The drawn mesh changed. */
  setMesh(mesh: Inspectable | undefined): void {
    if (mesh === this.mesh) return;
    this.mesh = mesh;
    this.scheduleHistogram();
    if (this.pointer || this.hovered >= 0) this.update(true);
  }

  private scheduleHover(): void {
    if (this.hoverFrame !== 0) return;
    this.hoverFrame = requestAnimationFrame(() => {
      this.hoverFrame = 0;
      this.update(false);
    });
  }

  /** Finds the triangle under the pointer; `force` re-reads it after the mesh changed. */
  private update(force: boolean): void {
    const m = this.mesh;
    const p = this.pointer;
    const t = m?.triangles && p ? findTriangle(m.positions, m.triangles, p.x, p.y) : -1;
    if (t === this.hovered && !force) return;
    this.hovered = t;
    const info = m && t >= 0 ? triangleInfo(m, t) : undefined;
    this.renderer.setHighlight(info?.coords);
    this.show(info);
  }

  private show(info: TriangleInfo | undefined): void {
    const box = $('inspect');
    box.textContent = '';
    if (!info) {
      box.hidden = true;
      delete box.dataset['triangle'];
      return;
    }
    const numInput = this.mesh?.numInput ?? 0;
    const name = (v: number): string => (v < numInput ? `p${v}` : `s${v - numInput}`);
    box.dataset['triangle'] = String(info.index);
    box.append(el('div', 'inspect-head', `triangle ${info.vertices.map(name).join(' ')}`));
    const table = el('table');
    for (let k = 0; k < 3; k++) {
      const cls = info.classes[k] as string;
      const tr = el('tr', `corner ${cornerClass(cls)}`);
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
      const kind = info.edges[k] as string;
      const span = el('span', `edge ${kind}`, `${name(info.vertices[k] as number)}–${name(info.vertices[(k + 1) % 3] as number)} ${kind}`);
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

  /** The histogram follows the drawn mesh, refreshed at most a few times per second. */
  private scheduleHistogram(): void {
    if (this.histTimer !== undefined) return;
    const wait = Math.max(0, this.lastHist + HIST_INTERVAL_MS - performance.now());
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
    const scales = barScales(hist?.bins ?? []);
    this.bars.forEach((bar, i) => {
      const n = hist?.bins[i] ?? 0;
      // scaleY, not height: a transform needs no layout, only compositing.
      const scale = `scaleY(${(scales[i] ?? 0).toFixed(3)})`;
      if (bar.style.transform !== scale) bar.style.transform = scale;
      bar.dataset['count'] = String(n);
      bar.title = `${i * 10}–${i * 10 + 10}°: ${n} corner${n === 1 ? '' : 's'}`;
      bar.classList.toggle('nonzero', n > 0);
    });
    h.dataset['obtuse'] = hist ? String(hist.obtuse) : '';
    h.dataset['corners'] = hist ? String(hist.corners) : '';
    setText(
      $('h-summary'),
      hist && hist.corners > 0 ? `min ${hist.minDeg.toFixed(1)}° · max ${hist.maxDeg.toFixed(1)}° · ${hist.obtuse} > 90°` : '',
    );
  }
}
