// What the canvas shows for an item, and the numbers that go with it. Pure: the canvas badge, the
// stats panel and the screen-reader table all read the same `Shown`, so they cannot disagree.

import type { Marker, Mesh, Scene } from '../render/draw';
import { type Inspectable, meshOfVerified } from '../render/inspect';
import { type Candidate, type Item, isActive, issueAnchor } from './items';
import { originLabel, verdictOf } from './job';

export type Shown =
  /** the solver's live state (a search is active, or ended without a valid solution) */
  | { kind: 'live'; obtuse: number; steiner: number; label: string }
  /** a verified solution: the kept one, or the other (worse or invalid) one */
  | { kind: 'solution'; which: 'kept' | 'other'; cand: Candidate; obtuse: number; steiner: number; label: string }
  /** the bare instance */
  | { kind: 'instance'; label: string };

/** Picks what to draw: an active search shows its live state; otherwise the kept solution, or
 * the other one when asked for (or when there is nothing kept). */
export function chooseShown(item: Item): Shown {
  const p = item.progress;
  const liveLabel = (): string => {
    const n = item.run?.n ?? item.runs;
    const state = item.status === 'paused' ? 'paused' : isActive(item) ? 'live' : 'last state';
    return `run ${n} (${state})`;
  };
  if (isActive(item) && item.snapshot && p) {
    return { kind: 'live', obtuse: p.obtuse, steiner: p.steiner, label: liveLabel() };
  }
  const pick = item.view === 'other' && item.other ? item.other : (item.kept ?? item.other);
  if (pick && !isActive(item)) {
    const r = pick.verified.report;
    const which = pick === item.kept ? 'kept' : 'other';
    return {
      kind: 'solution',
      which,
      cand: pick,
      obtuse: r.obtuse_triangles,
      steiner: r.steiner_points,
      label: `${which === 'kept' ? 'kept' : 'not kept'}: ${originLabel(pick)}`,
    };
  }
  if (item.snapshot && p) return { kind: 'live', obtuse: p.obtuse, steiner: p.steiner, label: liveLabel() };
  if (pick) {
    // Queued: nothing live yet, keep showing the kept solution.
    const r = pick.verified.report;
    return {
      kind: 'solution',
      which: pick === item.kept ? 'kept' : 'other',
      cand: pick,
      obtuse: r.obtuse_triangles,
      steiner: r.steiner_points,
      label: `kept: ${originLabel(pick)}`,
    };
  }
  return { kind: 'instance', label: 'instance' };
}

/** One line under the title of the canvas: which solution, its counts and verdict. */
export function badgeOf(item: Item, shown: Shown): string {
  switch (shown.kind) {
    case 'live': {
      const phase = item.progress?.phase ?? '';
      return `${shown.label} · #obtuse ${shown.obtuse} · #Steiner ${shown.steiner} · ${phase}`;
    }
    case 'solution': {
      const r = shown.cand.verified.report;
      const v = verdictOf(r);
      const counts = r.valid ? ` · #obtuse ${shown.obtuse} · #Steiner ${shown.steiner}` : ` · ${r.errors.length} error${r.errors.length === 1 ? '' : 's'}`;
      return `${shown.label}${counts} · ${v.words}`;
    }
    case 'instance':
      return `${item.drawing.points.length / 2} points · ${item.drawing.constraints.length / 2} constraints`;
  }
}

/** The drawn scene of a shown state, with issue markers for an invalid solution. */
export function sceneOf(item: Item, shown: Shown, selectedIssue: number): { scene: Scene; mesh: Inspectable | undefined } {
  let mesh: Inspectable | undefined;
  const markers: Marker[] = [];
  if (shown.kind === 'live' && item.snapshot) {
    const s = item.snapshot;
    const m: Mesh = {
      positions: s.positions,
      numInput: s.numInput,
      triangles: s.triangles,
      obtuse: s.obtuse,
      constrained: s.constrainedEdges,
      changed: isActive(item) ? s.changed : new Uint32Array(),
    };
    mesh = m;
  } else if (shown.kind === 'solution') {
    const v = shown.cand.verified;
    mesh = meshOfVerified(v);
    if (!v.report.valid) {
      v.report.errors.forEach((issue, i) => {
        const a = issueAnchor(issue, v.positions);
        if (a) markers.push({ x: a.x, y: a.y, selected: i === selectedIssue });
      });
    }
  }
  return {
    scene: { points: item.drawing.points, boundary: item.drawing.boundary, constraints: item.drawing.constraints, mesh, markers },
    mesh,
  };
}

/** Short fingerprint of what is drawn (tests use it to see that the animation changes). */
export function meshDigest(m: Inspectable): string {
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
