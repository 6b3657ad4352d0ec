#!/usr/bin/env node
// Benchmark: the app on 10,000-point instances (issue #13), as a user drives it. A benchmark, not
// a test: it prints a table and asserts nothing.
//
//   npm run bench:large -- [--time S] [--pans N] [--no-build] [--dist DIR] [INSTANCE.json ...]
//
// Per instance, in headless Chromium at 1440×900 with the app's defaults: the time from choosing
// the file to the first frame that shows it, the render worker's drawing time per frame (the
// canvas's data-draw-ms) while the view is panned and zoomed — first on the instance alone, then
// on the solver's live triangulation while it searches, then on the solved one — and the run's time to the first
// non-obtuse state, its Steiner count and verdict. A frame over 16.7 ms is one the render worker
// could not draw within a 60 Hz display frame (it drops to the next), and snapshots of large
// meshes are drawn at most 12 times a second by design (render/messages.ts LARGE_MESH_FPS).
//
// Default instances (generated, seeded: tests/fixtures/large-instances.mjs): an orthogonal
// histogram polygon with 10,000 vertices and 10,000 random points in a square.

import { mkdtempSync, rmSync, writeFileSync } from 'node:fs';
import os from 'node:os';
import { join } from 'node:path';
import { orthoHistogram, pointSet } from '../tests/fixtures/large-instances.mjs';
import { COMMON_OPTIONS, ROOT, f0, f1, f2, launch, loadInstance, median, parseOptions, run, servePreview, table } from './common.mjs';

function usage(msg) {
  if (msg) console.error(`bench:large: ${msg}`);
  console.error('usage: npm run bench:large -- [--time S] [--pans N] [--no-build] [--dist DIR] [INSTANCE.json ...]');
  process.exit(2);
}

const o = parseOptions(process.argv.slice(2), { time: 20, pans: 60, build: true, dist: join(ROOT, 'dist') }, {
  '--time': ['time', 'num', 0.5],
  '--pans': ['pans', 'int', 1],
  '--dist': COMMON_OPTIONS['--dist'],
  '--no-build': COMMON_OPTIONS['--no-build'],
}, usage);

const quantile = (xs, q) => {
  if (xs.length === 0) return null;
  const s = [...xs].sort((a, b) => a - b);
  return s[Math.min(s.length - 1, Math.floor(q * s.length))];
};

/** Drags and zooms over the canvas `pans` times, waiting for each frame; returns the drawing
 * times (ms) of the frames drawn meanwhile. */
async function panAndZoom(page, pans) {
  await page.evaluate(() => {
    window.__draws = [];
    const c = document.getElementById('canvas');
    window.__drawObserver?.disconnect();
    window.__drawObserver = new MutationObserver(() => window.__draws.push(Number(c.dataset.drawMs)));
    window.__drawObserver.observe(c, { attributes: true, attributeFilter: ['data-frames'] });
  });
  const box = await page.locator('#canvas').boundingBox();
  const cx = box.x + box.width / 2;
  const cy = box.y + box.height / 2;
  for (let i = 0; i < pans; i++) {
    const before = await page.getAttribute('#canvas', 'data-frames');
    if (i % 4 === 3) {
      await page.mouse.move(cx, cy);
      await page.mouse.wheel(0, i % 8 === 3 ? -240 : 240);
    } else {
      const a = (i / pans) * 2 * Math.PI;
      await page.mouse.move(cx, cy);
      await page.mouse.down();
      await page.mouse.move(cx + 60 * Math.cos(a), cy + 60 * Math.sin(a), { steps: 2 });
      await page.mouse.up();
    }
    await page.waitForFunction((b) => document.getElementById('canvas')?.dataset.frames !== b, before, { timeout: 10_000 }).catch(() => {});
  }
  return page.evaluate(() => {
    window.__drawObserver.disconnect();
    return window.__draws.filter((x) => Number.isFinite(x));
  });
}

async function measure(browser, port, inst, dir) {
  const context = await browser.newContext({ viewport: { width: 1440, height: 900 } });
  try {
    const page = await context.newPage();
    page.on('pageerror', (e) => console.error(`[bench:large] page error: ${e.message}`));
    await page.goto(`http://127.0.0.1:${port}/`);
    await page.waitForFunction(() => /nonobtuse/.test(document.getElementById('engine')?.textContent ?? ''));
    const file = join(dir, `${inst.uid}.instance.json`);
    writeFileSync(file, inst.json);
    const t0 = Date.now();
    await page.setInputFiles('#file-input', file);
    await page.waitForFunction((u) => document.getElementById('canvas')?.dataset.uid === u && Number(document.getElementById('canvas')?.dataset.frames ?? 0) > 0, inst.uid, { timeout: 120_000 });
    const loadMs = Date.now() - t0;
    const idle = await panAndZoom(page, o.pans);
    await page.fill('#budget', String(o.time));
    await page.click('#start');
    // Pan and zoom while the solver runs and streams its triangulation.
    await page.waitForFunction(() => Number(document.getElementById('canvas')?.dataset.snapshots ?? 0) > 0, null, { timeout: 120_000 });
    const busy = await panAndZoom(page, o.pans);
    // The run has ended when its row leaves the running/paused/queued states.
    await page.waitForFunction((u) => {
      const s = document.querySelector(`#instances li[data-uid="${u}"]`)?.getAttribute('data-status');
      return s !== undefined && s !== null && !['loaded', 'running', 'paused', 'queued'].includes(s);
    }, inst.uid, { timeout: (o.time + 120) * 1000 });
    // The solved triangulation alone: drawing cost without the solver competing for the cores.
    const after = await panAndZoom(page, o.pans);
    const text = async (id) => (await page.textContent(id))?.trim() ?? '';
    return {
      loadMs,
      idle,
      busy,
      after,
      first: await text('#s-first'),
      steiner: await text('#s-steiner'),
      verdict: await page.getAttribute('#verdict', 'data-state'),
    };
  } finally {
    await context.close();
  }
}

async function main() {
  let instances;
  try {
    instances = o.files.length > 0
      ? o.files.map(loadInstance)
      : [orthoHistogram(4999, 1), pointSet(10000, 1)].map((i) => ({ uid: i.instance_uid, n: i.num_points, json: JSON.stringify(i) }));
  } catch (e) {
    usage(e.message);
  }
  if (o.build) {
    run('bash', ['scripts/build-wasm.sh']);
    run('npx', ['vite', 'build', '--logLevel', 'warn']);
  }
  console.log('# nonobtuse bench:large — the app on large instances: load, drawing while panning and zooming, solving in the worker');
  console.log(`# ${new Date().toISOString()}  ${os.cpus().length} core(s); load average ${os.loadavg().map((x) => x.toFixed(2)).join(' ')}`);
  console.log(`# budget ${o.time} s, ${o.pans} pan/zoom gestures before and during the search; 1440×900, app defaults`);
  console.log('');
  const server = await servePreview(o.dist);
  const port = server.port;
  const browser = await launch();
  const dir = mkdtempSync(join(os.tmpdir(), 'bench-large-'));
  const rows = [];
  try {
    for (const inst of instances) {
      const r = await measure(browser, port, inst, dir);
      const over = (xs) => xs.filter((x) => x > 1000 / 60).length;
      rows.push([
        inst.uid, inst.n, f0(r.loadMs),
        `${r.idle.length}`, f1(median(r.idle)), f1(quantile(r.idle, 0.95)), f1(Math.max(...r.idle)), `${over(r.idle)}`,
        `${r.busy.length}`, f1(median(r.busy)), f1(quantile(r.busy, 0.95)), `${over(r.busy)}`,
        `${r.after.length}`, f1(median(r.after)), f1(quantile(r.after, 0.95)), `${over(r.after)}`,
        r.first, r.steiner, r.verdict ?? '-',
      ]);
      console.error(`[bench:large] ${inst.uid}: load ${r.loadMs} ms, draw medians ${f2(median(r.idle))} / ${f2(median(r.busy))} / ${f2(median(r.after))} ms, first ${r.first}, ${r.verdict}`);
    }
  } finally {
    await browser.close();
    await server.close();
    rmSync(dir, { recursive: true, force: true });
  }
  table(['instance', 'n', 'load_ms', 'frames', 'draw_med', 'draw_p95', 'draw_max', '>16.7ms',
    'frames_solving', 'med', 'p95', '>16.7ms', 'frames_solved', 'med', 'p95', '>16.7ms', 'first_non_obtuse', 'steiner', 'verdict'], rows);
  console.log('');
  console.log('load_ms: file chosen to the first frame showing it; draw_*: the render worker\'s drawing time per frame (ms) while');
  console.log('panning and zooming the instance; the second group while the solver searches and streams snapshots, the');
  console.log('third on the solved triangulation after the run (the solver idle).');
}

main().catch((e) => {
  console.error(e);
  process.exit(1);
});
