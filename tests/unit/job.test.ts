import { describe, expect, it } from 'vitest';
import { type Item, downloadable, newItem } from '../../web/src/state/items';
import { applyReply, better, importFile, offer, restoreRuns, startRun, verdictOf } from '../../web/src/state/job';
import { badgeOf, chooseShown } from '../../web/src/state/scene';
import type { InstanceDrawing, Progress, Report, Reply, Snapshot, Verified } from '../../web/src/worker/protocol';

const drawing: InstanceDrawing = {
  uid: 'point-set_10_c04b0024',
  warnings: [],
  points: new Float64Array([0, 0, 1, 0, 0, 1]),
  boundary: new Uint32Array([0, 1, 2]),
  constraints: new Uint32Array(),
};

function verified(steiner: number, obtuse: number, valid = true): Verified {
  const report: Report = {
    instance_uid: drawing.uid,
    valid,
    steiner_points: steiner,
    triangles: 2 * steiner + 1,
    obtuse_triangles: obtuse,
    obtuse: [],
    errors: valid ? [] : [{ kind: 'crossing', message: 'edges cross', points: [0], edges: [], at: null }],
  };
  return {
    report,
    positions: new Float64Array([0, 0, 1, 0, 0, 1]),
    edges: new Uint32Array(),
    numInput: 3,
    triangles: new Uint32Array([0, 1, 2]),
    angles: new Uint8Array(3),
    edgeKinds: new Uint8Array(3),
  };
}

const snapshot = (): Snapshot => ({
  positions: new Float64Array([0, 0, 1, 0, 0, 1]),
  triangles: new Uint32Array([0, 1, 2]),
  obtuse: new Uint8Array(1),
  constrainedEdges: new Uint32Array(),
  numInput: 3,
  changed: new Uint32Array(),
});

function progress(steiner: number, obtuse: number, elapsedMs = 100, firstFeasibleMs: number | null = null): Progress {
  return { phase: obtuse > 0 ? 'construct' : 'improve', steiner, obtuse, bestSteiner: null, elapsedMs, steps: 10, firstFeasibleMs, done: false };
}

const json = (steiner: number): string => `{"instance_uid":"${drawing.uid}","steiner":${steiner}}`;

function finished(jobId: number, steiner: number, obtuse: number, stopped = false, valid = true): Reply {
  return {
    type: 'finished',
    id: jobId,
    progress: { ...progress(steiner, obtuse), done: true },
    snapshot: snapshot(),
    solutionJson: json(steiner),
    verified: verified(steiner, obtuse, valid),
    stopped,
  };
}

/** Runs one whole search: start, some progress, finish with (steiner, obtuse). */
function run(item: Item, jobId: number, budgetMs: number, steiner: number, obtuse: number): ReturnType<typeof applyReply> {
  let it = startRun(item, { jobId, seed: 1, budgetMs });
  it = applyReply(it, { type: 'progress', id: jobId, progress: progress(steiner + 40, 3), paused: false, snapshot: snapshot() }).item;
  return applyReply(it, finished(jobId, steiner, obtuse));
}

describe('one source of truth per instance', () => {
  it('ranks non-obtuse first, then fewer obtuse, then fewer Steiner; invalid never wins', () => {
    expect(better(verified(200, 0).report, verified(10, 1).report)).toBe(true);
    expect(better(verified(10, 1).report, verified(10, 2).report)).toBe(true);
    expect(better(verified(176, 0).report, verified(215, 0).report)).toBe(true);
    expect(better(verified(215, 0).report, verified(176, 0).report)).toBe(false);
    expect(better(verified(176, 0).report, verified(176, 0).report)).toBe(false);
    expect(better(verified(1, 0, false).report, undefined)).toBe(false);
    expect(better(verified(300, 5).report, undefined)).toBe(true);
  });

  it('a worse restart keeps the better solution for download and offers the new one separately', () => {
    const first = run(newItem(1, 'f', '{}', drawing), 1, 8000, 176, 0);
    expect(first.keptChanged).toBe(true);
    expect(first.item.status).toBe('verified');
    const second = run(first.item, 2, 1000, 215, 23);
    expect(second.keptChanged).toBe(false);
    expect(downloadable(second.item)?.json).toBe(json(176));
    expect(second.item.other?.json).toBe(json(215));
    expect(second.item.status).toBe('obtuse');
    expect(second.notes.map((n) => n.text).join()).toMatch(/run 2 finished: valid but obtuse: 23 obtuse · 215 Steiner, not better than the kept run 1/);
    // What is drawn after it is the kept solution, and it says so.
    const shown = chooseShown(second.item);
    expect(shown.kind === 'solution' && shown.which).toBe('kept');
    expect(badgeOf(second.item, shown)).toMatch(/^kept: run 1 .*#Steiner 176 · verified, non-obtuse/);
  });

  it('a better restart replaces the kept solution', () => {
    const first = run(newItem(1, 'f', '{}', drawing), 1, 1000, 215, 0);
    const second = run(first.item, 2, 8000, 176, 0);
    expect(second.keptChanged).toBe(true);
    expect(downloadable(second.item)?.json).toBe(json(176));
    expect(downloadable(second.item)?.origin).toMatchObject({ kind: 'run', run: 2, budgetMs: 8000 });
    expect(second.item.other).toBeUndefined();
  });

  it('a dropped better file becomes the kept one; a worse file does not', () => {
    const solved = run(newItem(1, 'f', '{}', drawing), 1, 4000, 181, 0).item;
    const better158 = importFile(solved, 'good.solution.json', json(158), verified(158, 0));
    expect(better158.keptChanged).toBe(true);
    expect(downloadable(better158.item)?.json).toBe(json(158));
    expect(downloadable(better158.item)?.origin).toEqual({ kind: 'file', name: 'good.solution.json' });
    const worse = importFile(better158.item, 'worse.solution.json', json(190), verified(190, 0));
    expect(worse.keptChanged).toBe(false);
    expect(downloadable(worse.item)?.json).toBe(json(158));
    expect(worse.notes[0]?.text).toMatch(/not better than the kept file good\.solution\.json/);
  });

  it('an invalid file is shown with its errors but never kept', () => {
    const solved = run(newItem(1, 'f', '{}', drawing), 1, 4000, 181, 0).item;
    const bad = importFile(solved, 'bad.solution.json', json(3), verified(3, 0, false));
    expect(downloadable(bad.item)?.json).toBe(json(181));
    expect(bad.item.view).toBe('other');
    const shown = chooseShown(bad.item);
    expect(shown.kind === 'solution' && shown.which).toBe('other');
    expect(badgeOf(bad.item, shown)).toMatch(/not kept: file bad\.solution\.json · 1 error · invalid/);
    expect(bad.notes[0]?.kind).toBe('error');
  });

  it('a stop mid-construction is "valid but obtuse", never "verified"', () => {
    let it = startRun(newItem(1, 'f', '{}', drawing), { jobId: 1, seed: 1, budgetMs: 30_000 });
    const t = applyReply(it, finished(1, 3, 24, true));
    it = t.item;
    expect(it.status).toBe('obtuse');
    expect(t.notes[0]?.kind).toBe('warn');
    expect(t.notes[0]?.text).toMatch(/run 1 stopped: valid but obtuse: 24 obtuse/);
    expect(t.notes[0]?.text).not.toMatch(/verified/);
    expect(verdictOf(it.kept!.verified.report)).toEqual({ state: 'obtuse', words: 'valid but obtuse' });
  });

  it('while a run is active the panel and the canvas both follow the live state', () => {
    const solved = run(newItem(1, 'f', '{}', drawing), 1, 8000, 212, 0).item;
    let it = startRun(solved, { jobId: 2, seed: 2, budgetMs: 5000 });
    it = applyReply(it, { type: 'progress', id: 2, progress: progress(217, 0), paused: true, snapshot: snapshot() }).item;
    const shown = chooseShown(it);
    expect(shown).toMatchObject({ kind: 'live', steiner: 217, obtuse: 0, label: 'run 2 (paused)' });
    expect(badgeOf(it, shown)).toMatch(/#Steiner 217/);
    // The download is still the kept run-1 solution.
    expect(downloadable(it)?.json).toBe(json(212));
  });

  it('periodic best reports of a running search are kept only when better', () => {
    let it = startRun(newItem(1, 'f', '{}', drawing), { jobId: 1, seed: 1, budgetMs: 8000 });
    const a = applyReply(it, { type: 'best', id: 1, solutionJson: json(190), verified: verified(190, 0) });
    expect(a.keptChanged).toBe(true);
    const b = applyReply(a.item, { type: 'best', id: 1, solutionJson: json(195), verified: verified(195, 0) });
    expect(b.keptChanged).toBe(false);
    expect(b.item.other).toBeUndefined();
    it = b.item;
    expect(downloadable(it)?.json).toBe(json(190));
    // The final reply repeats the kept solution: it says so, nothing is offered separately.
    const f = applyReply(it, finished(1, 190, 0));
    expect(f.item.other).toBeUndefined();
    expect(f.notes[0]?.text).toMatch(/this is the kept solution/);
  });

  it('records the history of counts and the time to the first non-obtuse state', () => {
    let it = startRun(newItem(1, 'f', '{}', drawing), { jobId: 1, seed: 1, budgetMs: 8000 });
    const steps: [number, number, number, number | null, number | null][] = [
      [10, 5, 100, null, null],
      [10, 5, 200, null, null],
      [12, 0, 300, 280, 12],
      [11, 0, 400, 280, 11],
    ];
    for (const [s, o, ms, first, best] of steps) {
      it = applyReply(it, { type: 'progress', id: 1, progress: { ...progress(s, o, ms, first), bestSteiner: best }, paused: false }).item;
    }
    expect(it.run?.history).toEqual([
      { ms: 100, obtuse: 5, steiner: 10, best: null },
      { ms: 300, obtuse: 0, steiner: 12, best: 12 },
      { ms: 400, obtuse: 0, steiner: 11, best: 11 },
    ]);
    expect(it.run?.firstNonObtuseMs).toBe(280);
  });

  it('offer ignores the same text twice', () => {
    const it = newItem(1, 'f', '{}', drawing);
    const c = { json: json(5), verified: verified(5, 0), origin: { kind: 'file', name: 'a' } as const };
    const once = offer(it, c);
    expect(once.kept).toBe(true);
    expect(offer(once.item, { ...c, origin: { kind: 'file', name: 'b' } }).kept).toBe(false);
  });
});

describe('compare', () => {
  it('puts the counts side by side and tells shared Steiner points from the others', async () => {
    const { compareSolutions } = await import('../../web/src/state/compare');
    const a = verified(3, 0);
    a.positions = new Float64Array([0, 0, 1, 0, 0, 1, 0.5, 0, 0, 0.5, 0.25, 0.25]);
    const b = verified(2, 1);
    b.positions = new Float64Array([0, 0, 1, 0, 0, 1, 0.5, 0, 0.3, 0.3]);
    const c = compareSolutions(a, b);
    expect(c.shared).toBe(1);
    expect(c.a).toMatchObject({ steiner: 3, obtuse: 0, own: 2 });
    expect(c.b).toMatchObject({ steiner: 2, obtuse: 1, own: 1 });
  });
});

describe('runs after a reload', () => {
  it('numbers the next run after the stored ones and keeps the stored plot, owned by no job', () => {
    const stored = startRun(startRun(newItem(1, 'f', '{}', drawing), { jobId: 1, seed: 1, budgetMs: 1000 }), { jobId: 2, seed: 4, budgetMs: 2000 });
    const history = [{ ms: 5, obtuse: 3, steiner: 9, best: null }, { ms: 40, obtuse: 0, steiner: 7, best: 7 }];
    const run = { ...stored.run!, history };
    const fresh = newItem(7, 'f', '{}', drawing);
    const back = restoreRuns(fresh, stored.runs, run);
    expect(back.runs).toBe(2);
    expect(back.run?.history).toEqual(history);
    expect(back.run?.jobId).toBe(-1);
    expect(startRun(back, { jobId: 1, seed: 1, budgetMs: 1000 }).run?.n).toBe(3);
    // An older record (no runs stored) changes nothing.
    expect(restoreRuns(fresh, undefined, undefined)).toBe(fresh);
  });
});
