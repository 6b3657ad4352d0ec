// End-to-end tests of the built app (dist/) in headless Debian Chromium, served by `vite preview`
// on a free 127.0.0.1 port. Run after `npm run build`:  node --test tests/e2e/
// Env: CHROMIUM_PATH (default /usr/bin/chromium), NONOBTUSE_CLI (native verifier binary),
//      E2E_SERVER=dev to test the Vite dev server instead of the build.

import { after, before, describe, test } from 'node:test';
import assert from 'node:assert/strict';
import { spawnSync } from 'node:child_process';
import { existsSync, mkdirSync, mkdtempSync, readFileSync, writeFileSync } from 'node:fs';
import { createServer as netServer } from 'node:net';
import { tmpdir } from 'node:os';
import { dirname, join, resolve } from 'node:path';
import { fileURLToPath } from 'node:url';
import { strFromU8, strToU8, unzipSync, zipSync } from 'fflate';
import { chromium } from 'playwright-core';
import { createServer, preview } from 'vite';
import { orthoHistogram } from '../fixtures/large-instances.mjs';

const ROOT = resolve(dirname(fileURLToPath(import.meta.url)), '../..');
const FIX = join(ROOT, 'tests/web-fixtures');
const OUT = join(ROOT, 'test-results');
const CHALLENGE = [
  'ortho_10_d2723dcc.instance.json',
  'point-set_10_c04b0024.instance.json',
  'simple-polygon-exterior_10_310dc6c7.instance.json',
];

mkdirSync(OUT, { recursive: true });
const scratch = mkdtempSync(join(tmpdir(), 'nonobtuse-e2e-'));

function fixture(name) {
  return readFileSync(join(FIX, name), 'utf8');
}

async function freePort() {
  return new Promise((res, rej) => {
    const s = netServer();
    s.unref();
    s.on('error', rej);
    s.listen(0, '127.0.0.1', () => {
      const addr = s.address();
      s.close(() => res(addr.port));
    });
  });
}

/** Path of the native verifier, or undefined (then the CLI checks are skipped with a note). */
function cliPath() {
  const candidates = [
    process.env.NONOBTUSE_CLI,
    join(ROOT, 'target/release/nonobtuse'),
    join(ROOT, 'target/debug/nonobtuse'),
  ].filter(Boolean);
  return candidates.find((p) => existsSync(p));
}

/** Runs the native exact verifier on a downloaded solution: it must find it valid
 * (exit 0 = valid and non-obtuse, 3 = valid with obtuse triangles). */
function cliVerify(instanceFile, solutionFile) {
  const cli = cliPath();
  assert.ok(cli, 'native verifier not found: build it (cargo build -p nonobtuse-cli) or set NONOBTUSE_CLI');
  const r = spawnSync(cli, ['verify', '--json', instanceFile, solutionFile], { encoding: 'utf8' });
  assert.ok(r.status === 0 || r.status === 3, `CLI verifier rejected ${solutionFile}: exit ${r.status}\n${r.stdout}\n${r.stderr}`);
  let parsed;
  try {
    parsed = JSON.parse(r.stdout);
  } catch {
    assert.fail(`CLI verifier printed no JSON: ${r.stdout}`);
  }
  const list = Array.isArray(parsed) ? parsed : [parsed];
  assert.equal(list.length, 1, r.stdout);
  assert.equal(list[0].report?.valid, true, `CLI report: ${r.stdout}`);
  return list[0].report;
}

let server;
let baseUrl;
let browser;
let page;
const problems = [];
const foreign = [];

async function startServer() {
  const port = await freePort();
  const configFile = join(ROOT, 'vite.config.ts');
  const root = join(ROOT, 'web');
  if (process.env.E2E_SERVER === 'dev') {
    const s = await createServer({ configFile, root, logLevel: 'warn', server: { port, strictPort: true, host: '127.0.0.1' } });
    await s.listen();
    return { url: `http://127.0.0.1:${port}/`, close: () => s.close() };
  }
  assert.ok(existsSync(join(ROOT, 'dist/index.html')), 'dist/ is missing: run `npm run build` first');
  const s = await preview({ configFile, root, logLevel: 'warn', preview: { port, strictPort: true, host: '127.0.0.1' } });
  return { url: `http://127.0.0.1:${port}/`, close: () => new Promise((r) => s.httpServer.close(() => r())) };
}

/** Drops files on page `p` through a DataTransfer built in the page (like a real drag & drop). */
async function dropFiles(files, p = page) {
  const payload = files.map((f) => ({
    name: f.name,
    b64: Buffer.from(typeof f.data === 'string' ? strToU8(f.data) : f.data).toString('base64'),
  }));
  const dt = await p.evaluateHandle((list) => {
    const dt = new DataTransfer();
    for (const f of list) {
      const bin = atob(f.b64);
      const bytes = new Uint8Array(bin.length);
      for (let i = 0; i < bin.length; i++) bytes[i] = bin.charCodeAt(i);
      dt.items.add(new File([bytes], f.name));
    }
    return dt;
  }, payload);
  await p.dispatchEvent('#drop', 'dragenter', { dataTransfer: dt });
  await p.dispatchEvent('#drop', 'dragover', { dataTransfer: dt });
  await p.dispatchEvent('#drop', 'drop', { dataTransfer: dt });
}

async function selectInstance(uid) {
  await page.click(`#instances li[data-uid="${uid}"]`);
  await page.waitForFunction((u) => document.getElementById('canvas')?.dataset.uid === u, uid);
}

async function messages() {
  return page.$$eval('#messages li', (lis) => lis.map((li) => li.textContent ?? ''));
}

/** Fraction of canvas pixels that differ from the background: the drawing has ink. Read from a
 * screenshot of the canvas element (the canvas itself is drawn by the render worker, so its
 * pixels cannot be read back from the page), decoded in the page. */
async function inkFraction(p = page) {
  const png = await p.locator('#canvas').screenshot();
  return p.evaluate(async (b64) => {
    const bin = atob(b64);
    const bytes = new Uint8Array(bin.length);
    for (let i = 0; i < bin.length; i++) bytes[i] = bin.charCodeAt(i);
    const img = await createImageBitmap(new Blob([bytes], { type: 'image/png' }));
    const probe = new OffscreenCanvas(img.width, img.height);
    const ctx = probe.getContext('2d');
    ctx.drawImage(img, 0, 0);
    const d = ctx.getImageData(0, 0, img.width, img.height).data;
    const bg = [d[0], d[1], d[2]];
    let ink = 0;
    for (let i = 0; i < d.length; i += 16) {
      if (Math.abs(d[i] - bg[0]) + Math.abs(d[i + 1] - bg[1]) + Math.abs(d[i + 2] - bg[2]) > 40) ink++;
    }
    return ink / (d.length / 16);
  }, png.toString('base64'));
}

/** Waits until the canvas has drawn at least one more frame than `n` (data-frames). */
async function frameAfter(n) {
  await page.waitForFunction((k) => Number(document.getElementById('canvas')?.dataset.frames ?? 0) > k, n);
}

/** Polls the canvas ink of page `p` until it reaches `min` (the render worker draws
 * asynchronously). */
async function inkAtLeast(min, what, p = page) {
  let ink = 0;
  for (let i = 0; i < 30; i++) {
    ink = await inkFraction(p);
    if (ink > min) return ink;
    await p.waitForTimeout(100);
  }
  assert.fail(`${what}: canvas ink ${ink} <= ${min}`);
}

/** Runs `body(p)` on a page of the app in a fresh browser context (its own storage): opens
 * `baseUrl + query`, waits for the engine, and after the body asserts that the page logged no
 * console error. The context is closed whatever happens. */
async function onFreshPage(body, { query = '', viewport = { width: 1400, height: 860 }, extra = {} } = {}) {
  const context = await browser.newContext({ acceptDownloads: true, viewport, ...extra });
  try {
    const p = await context.newPage();
    const errors = [];
    p.on('console', (msg) => msg.type() === 'error' && errors.push(msg.text()));
    p.on('pageerror', (err) => errors.push(err.message));
    await p.goto(baseUrl + query);
    await engineReady(p);
    await body(p);
    assert.deepEqual(errors, [], 'no console errors on the page');
  } finally {
    await context.close();
  }
}

async function engineReady(p) {
  await p.waitForFunction(() => /nonobtuse/.test(document.getElementById('engine')?.textContent ?? ''));
}

/** Downloads the kept solution of the selected instance and returns its exact text. */
async function downloadText(p, selector = '#download') {
  const [dl] = await Promise.all([p.waitForEvent('download'), p.click(selector)]);
  const file = join(scratch, `${Date.now()}-${dl.suggestedFilename()}`);
  await dl.saveAs(file);
  return { text: readFileSync(file, 'utf8'), file, name: dl.suggestedFilename() };
}

async function frames() {
  return Number((await page.getAttribute('#canvas', 'data-frames')) ?? 0);
}

before(async () => {
  server = await startServer();
  baseUrl = server.url;
  browser = await chromium.launch({
    executablePath: process.env.CHROMIUM_PATH || '/usr/bin/chromium',
    headless: true,
    args: [
      '--no-sandbox',
      '--disable-gpu',
      '--disable-dev-shm-usage',
      '--disable-quic',
      '--no-first-run',
      '--disable-background-networking',
      '--disable-component-update',
      '--disable-sync',
    ],
  });
  const context = await browser.newContext({ acceptDownloads: true, viewport: { width: 1400, height: 860 } });
  page = await context.newPage();
  const origin = new URL(baseUrl).origin;
  // Registered before navigating, so nothing loaded at start-up is missed.
  page.on('console', (msg) => {
    if (msg.type() === 'error') problems.push(`console error: ${msg.text()}`);
  });
  page.on('pageerror', (err) => problems.push(`page error: ${err.message}`));
  context.on('request', (req) => {
    const url = req.url();
    if (url.startsWith('data:') || url.startsWith('blob:')) return;
    if (new URL(url).origin !== origin) foreign.push(url);
  });
  context.on('response', (res) => {
    if (res.status() >= 400) problems.push(`HTTP ${res.status()} for ${res.url()}`);
  });
  const wasm = page.waitForResponse((r) => r.url().endsWith('.wasm'));
  await page.goto(baseUrl);
  const wasmRes = await wasm;
  assert.equal(wasmRes.headers()['content-type'], 'application/wasm');
  await page.waitForFunction(() => /nonobtuse/.test(document.getElementById('engine')?.textContent ?? ''));
});

after(async () => {
  await browser?.close();
  await server?.close();
});

describe('nonobtuse web app', () => {
  test('starts with the engine loaded and an empty view', async () => {
    assert.match(await page.textContent('#engine'), /^nonobtuse /);
    assert.equal(await page.isVisible('#placeholder'), true);
    // Chromium has OffscreenCanvas: frames are drawn by the render worker, not the main thread.
    assert.equal(await page.getAttribute('#canvas', 'data-render'), 'offscreen');
    const csp = await page.getAttribute('meta[http-equiv="Content-Security-Policy"]', 'content');
    assert.match(csp, /default-src 'self'/);
  });

  test('a hand-made valid solution is verified and drawn over its instance (file picker)', async () => {
    await page.setInputFiles('#file-input', [
      join(FIX, 'tiny_square_4.instance.json'),
      join(FIX, 'tiny_square_4.solution.json'),
    ]);
    await page.waitForSelector('#verdict[data-state="verified"]');
    const verdict = await page.textContent('#verdict');
    assert.match(verdict, /0 obtuse · 1 Steiner/);
    assert.match(verdict, /4 triangles/);
    assert.equal(await page.$$eval('#issues li', (l) => l.length), 0);
    await inkAtLeast(0.001, 'the canvas shows the triangulation');
  });

  test('hovering a triangle shows its exact angle classes, degrees and edge kinds; the histogram counts every corner', async () => {
    // The bottom triangle (0,0) (4,0) (2,2) of the verified square: 45°, 45°, 90° exactly.
    const box = await page.locator('#canvas').boundingBox();
    await page.mouse.move(box.x + box.width / 2, box.y + box.height * 0.75);
    await page.waitForSelector('#inspect:not([hidden])');
    const classes = await page.$$eval('#inspect tr', (rows) => rows.map((r) => r.dataset.class).sort());
    assert.deepEqual(classes, ['acute', 'acute', 'right']);
    const text = await page.textContent('#inspect');
    assert.match(text, /90\.00°/);
    assert.match(text, /45\.00°/);
    assert.match(text, /exact/);
    const kinds = await page.$$eval('#inspect .edge', (e) => e.map((x) => x.dataset.kind).sort());
    assert.deepEqual(kinds, ['boundary', 'interior', 'interior']);
    const cursor = /x (\S+)\s+y (\S+)/.exec(await page.textContent('#cursor'));
    assert.ok(cursor && Math.abs(Number(cursor[1]) - 2) < 0.05 && Number(cursor[2]) > 0 && Number(cursor[2]) < 2, `cursor readout ${cursor}`);
    // 4 triangles = 12 corners, none obtuse: the > 90° bins are empty.
    await page.waitForFunction(() => document.getElementById('histogram')?.dataset.corners === '12');
    assert.equal(await page.getAttribute('#histogram', 'data-obtuse'), '0');
    assert.match(await page.textContent('#h-summary'), /max 90\.0°/);
    await page.screenshot({ path: join(OUT, 'hover.png') });
    // Leaving the canvas hides the panel.
    await page.mouse.move(5, 5);
    await page.waitForSelector('#inspect', { state: 'hidden' });
  });

  test('the view exports as SVG, layers toggle by checkbox and key, the help lists the shortcuts', async () => {
    const [dl] = await Promise.all([page.waitForEvent('download'), page.click('#svg')]);
    assert.equal(dl.suggestedFilename(), 'tiny_square_4.svg');
    const file = join(scratch, 'view.svg');
    await dl.saveAs(file);
    const svg = readFileSync(file, 'utf8');
    assert.match(svg, /^<svg xmlns="http:\/\/www.w3.org\/2000\/svg"/);
    assert.match(svg, /<polygon class="boundary"/);
    const edges = /<path class="edges" d="([^"]*)"/.exec(svg)?.[1] ?? '';
    assert.equal(edges.match(/M/g)?.length, 8, 'four sides and four spokes, each once');
    assert.equal(svg.match(/<circle/g)?.length, 5);
    // Key 1 toggles the triangle layer (checkbox follows), the export follows the layers.
    await page.evaluate(() => document.activeElement?.blur());
    await page.keyboard.press('1');
    assert.equal(await page.isChecked('#l-tri'), false);
    const [dl2] = await Promise.all([page.waitForEvent('download'), page.keyboard.press('e')]);
    const file2 = join(scratch, 'view2.svg');
    await dl2.saveAs(file2);
    assert.doesNotMatch(readFileSync(file2, 'utf8'), /class="edges"/);
    await page.click('#l-tri');
    assert.equal(await page.isChecked('#l-tri'), true);
    // Help overlay from ?, closed with Escape.
    await page.keyboard.press('?');
    await page.waitForSelector('#help-overlay:not([hidden])');
    const rows = await page.$$eval('#help-table tr', (r) => r.map((x) => x.textContent));
    assert.ok(rows.length >= 15, `the help lists the shortcuts (${rows.length})`);
    assert.ok(rows.some((r) => /SVG/.test(r)));
    await page.keyboard.press('Escape');
    await page.waitForSelector('#help-overlay', { state: 'hidden' });
    // + zooms about the centre by 1.25, an arrow key pans, f fits again: the exported view follows.
    const boundaryWidth = async () => {
      const [d] = await Promise.all([page.waitForEvent('download'), page.keyboard.press('e')]);
      const f = join(scratch, 'zoom.svg');
      await d.saveAs(f);
      const pts = /<polygon class="boundary" points="([^"]*)"/.exec(readFileSync(f, 'utf8'))[1]
        .split(' ')
        .map((p) => p.split(',').map(Number));
      const xs = pts.map((p) => p[0]);
      return { width: Math.max(...xs) - Math.min(...xs), left: Math.min(...xs) };
    };
    const w0 = await boundaryWidth();
    await page.keyboard.press('+');
    const w1 = await boundaryWidth();
    assert.ok(Math.abs(w1.width / w0.width - 1.25) < 0.01, `zoomed in by 1.25 (${w0.width} -> ${w1.width})`);
    await page.keyboard.press('ArrowLeft');
    const w2 = await boundaryWidth();
    assert.ok(Math.abs(w2.left - w1.left - 80) < 0.5, `panned by 80 px (${w1.left} -> ${w2.left})`);
    await page.keyboard.press('f');
    const w3 = await boundaryWidth();
    assert.ok(Math.abs(w3.width - w0.width) < 0.5, `fit restores the view (${w3.width} vs ${w0.width})`);
  });

  test('a broken solution lists its errors, marks them and zooms on click', async () => {
    await dropFiles([{ name: 'tiny_square_4.crossing.solution.json', data: fixture('tiny_square_4.crossing.solution.json') }]);
    await page.waitForSelector('#other[data-state="invalid"]');
    // The invalid file is drawn with its errors, but the kept (downloadable) solution stays the valid one.
    assert.equal(await page.getAttribute('#verdict', 'data-state'), 'verified');
    assert.match(await page.textContent('#verdict'), /file tiny_square_4\.solution\.json/);
    assert.equal(await page.getAttribute('#canvas', 'data-shown'), 'other');
    assert.match(await page.textContent('#view-sub'), /not kept: file tiny_square_4\.crossing\.solution\.json .* invalid/);
    const items = await page.$$eval('#issues li', (l) => l.map((x) => x.textContent));
    assert.ok(items.length >= 1, 'at least one error is listed');
    assert.ok(items.some((t) => /cross/i.test(t)), `an error mentions the crossing: ${items.join(' | ')}`);
    const before = await page.screenshot({ clip: { x: 380, y: 60, width: 900, height: 700 } });
    const f0 = await frames();
    await page.click('#issues li >> nth=0');
    await page.waitForSelector('#issues li.selected');
    await frameAfter(f0);
    const afterShot = await page.screenshot({ clip: { x: 380, y: 60, width: 900, height: 700 } });
    assert.notDeepEqual(before, afterShot, 'clicking an error changes the view');
    await page.screenshot({ path: join(OUT, 'broken-solution.png') });
  });

  test('malformed and foreign files give a clear message naming the file, the page keeps working', async () => {
    const count = await page.$$eval('#instances li', (l) => l.length);
    await dropFiles([
      { name: 'malformed.instance.json', data: fixture('malformed.instance.json') },
      { name: 'truncated.json', data: fixture('truncated.json') },
      { name: 'photo.png', data: new Uint8Array([0x89, 0x50, 0x4e, 0x47, 0x0d, 0x0a, 0x1a, 0x0a, 0xff]) },
      { name: 'package.json', data: '{"name": "x", "version": "1.0.0"}' },
    ]);
    await page.waitForFunction(() => document.querySelectorAll('#messages li.error').length >= 4);
    const msgs = await messages();
    const find = (name) => msgs.find((m) => m.startsWith(`${name}:`));
    assert.match(find('malformed.instance.json') ?? '', /invalid instance: .+/);
    assert.doesNotMatch(find('malformed.instance.json') ?? '', /invalid instance: invalid instance/);
    // Load errors are also shown at the top of the panel, not only in the messages below the fold.
    await page.waitForSelector('#alerts:not([hidden])');
    const alerts = await page.textContent('#alerts');
    for (const n of ['malformed.instance.json', 'truncated.json', 'photo.png', 'package.json']) assert.ok(alerts.includes(n), `${n} in the alert: ${alerts}`);
    const box = await page.locator('#alerts').boundingBox();
    assert.ok(box && box.y + box.height <= 860, `the alert is on screen (${JSON.stringify(box)})`);
    assert.match(find('truncated.json') ?? '', /not valid JSON/);
    assert.match(find('photo.png') ?? '', /UTF-8|JSON/);
    assert.match(find('package.json') ?? '', /neither/);
    assert.equal(await page.$$eval('#instances li', (l) => l.length), count, 'nothing was added or lost');
    // Still working: a good file loads afterwards.
    await dropFiles([{ name: CHALLENGE[0], data: fixture(CHALLENGE[0]) }]);
    await page.waitForSelector(`#instances li[data-uid="ortho_10_d2723dcc"]`);
  });

  test('a challenge instance is solved with animation, verified, downloaded and passes the CLI verifier', async () => {
    await selectInstance('ortho_10_d2723dcc');
    await page.fill('#budget', '3');
    // Watch speed (one move per 0.1 s) so the animation can be sampled, then full speed.
    await page.selectOption('#speed', { index: 1 });
    const meshes = new Set();
    const frames = new Set();
    await page.click('#start');
    for (let i = 0; i < 10; i++) {
      const status = await page.getAttribute('#instances li[data-uid="ortho_10_d2723dcc"]', 'data-status');
      if (status === 'verified' || status === 'failed' || status === 'error') break;
      meshes.add(await page.getAttribute('#canvas', 'data-mesh'));
      frames.add((await page.screenshot({ clip: { x: 380, y: 60, width: 900, height: 700 } })).toString('base64'));
      await page.waitForTimeout(120);
    }
    await page.selectOption('#speed', { index: 4 });
    await page.waitForSelector('#verdict[data-state="verified"]', { timeout: 60_000 });
    const snapshots = Number(await page.getAttribute('#canvas', 'data-snapshots'));
    assert.ok(snapshots >= 3, `several snapshots were drawn (${snapshots})`);
    meshes.delete('');
    assert.ok(meshes.size >= 2, `the triangulation changed while searching (${[...meshes].join(' ')})`);
    assert.ok(frames.size >= 2, `the picture changed while searching (${frames.size} distinct frames)`);
    await page.selectOption('#speed', { index: 3 });
    const verdict = await page.textContent('#verdict');
    assert.match(verdict, /verified/);
    await inkAtLeast(0.002, 'the solved triangulation is drawn');
    await page.screenshot({ path: join(OUT, 'solved.png') });

    const [dl] = await Promise.all([page.waitForEvent('download'), page.click('#download')]);
    assert.equal(dl.suggestedFilename(), 'ortho_10_d2723dcc.solution.json');
    const file = join(scratch, dl.suggestedFilename());
    await dl.saveAs(file);
    const sol = JSON.parse(readFileSync(file, 'utf8'));
    assert.equal(sol.content_type, 'CG_SHOP_2025_Solution');
    assert.equal(sol.instance_uid, 'ortho_10_d2723dcc');
    cliVerify(join(FIX, CHALLENGE[0]), file);
  });

  test('pause, single step, resume and stop keep a verified best solution', async () => {
    await dropFiles([{ name: 'tiny_square_4.instance.json', data: fixture('tiny_square_4.instance.json') }]);
    await page.waitForFunction(() =>
      [...document.querySelectorAll('#messages li.warn')].some((li) => /already loaded/.test(li.textContent ?? '')),
    );
    await dropFiles([{ name: CHALLENGE[1], data: fixture(CHALLENGE[1]) }]);
    await page.waitForSelector('#instances li[data-uid="point-set_10_c04b0024"]');
    await selectInstance('point-set_10_c04b0024');
    await page.fill('#budget', '30');
    await page.selectOption('#speed', { index: 1 });
    await page.click('#start');
    await page.waitForSelector('#pause:not([disabled])');
    await page.click('#pause');
    await page.waitForSelector('#instances li[data-uid="point-set_10_c04b0024"][data-status="paused"]');
    const s0 = Number(await page.getAttribute('#canvas', 'data-snapshots'));
    await page.click('#step');
    await page.waitForFunction((n) => Number(document.getElementById('canvas')?.dataset.snapshots) > n, s0);
    await page.click('#resume');
    await page.waitForSelector('#instances li[data-uid="point-set_10_c04b0024"][data-status="running"]');
    await page.selectOption('#speed', { index: 4 });
    await page.click('#stop');
    await page.waitForSelector('#instances li[data-uid="point-set_10_c04b0024"]:is([data-status="verified"], [data-status="obtuse"])', { timeout: 60_000 });
    // The verdict names the kept solution with the right words for its state.
    await page.waitForSelector('#verdict:is([data-state="verified"], [data-state="obtuse"])');
    const state = await page.getAttribute('#verdict', 'data-state');
    assert.match(await page.textContent('#verdict'), state === 'verified' ? /verified, non-obtuse/ : /valid but obtuse/);
  });

  test('a dropped verified solution seeds the solver (warm start) and the result is verified', async () => {
    const uid = 'point-set_10_c04b0024';
    const name = `${uid}.solution.json`;
    const file = JSON.parse(fixture(name));
    const steiner = file.steiner_points_x.length;
    await dropFiles([{ name, data: fixture(name) }]);
    await page.waitForFunction((n) => [...document.querySelectorAll('#messages li')].some((li) => li.textContent?.startsWith(`${n}:`)), name);
    // The file is kept if it beats the earlier run; otherwise it is offered separately: show it.
    const kept = (await page.getAttribute('#verdict', 'data-source')) === `file ${name}`;
    if (!kept) await page.click('#show-other');
    await page.waitForSelector('#canvas[data-shown="' + (kept ? 'kept' : 'other') + '"]');
    assert.match(await page.textContent('#view-sub'), new RegExp(`file ${name.replace(/\./g, '\\.')} · #obtuse 0 · #Steiner ${steiner}`));
    await page.fill('#budget', '2');
    await page.selectOption('#speed', { index: 3 });
    await page.click('#improve');
    // The search starts from the file's triangulation, not from the bare instance (whose
    // triangulation has no Steiner points and obtuse triangles).
    await page.waitForFunction((n) =>
      [...document.querySelectorAll('#messages li')].some((li) => li.textContent?.includes(`warm start from ${n}`)), name);
    const msg = (await messages()).find((m) => m.includes(`warm start from ${name}`));
    assert.match(msg, new RegExp(`starts at 0 obtuse · ${steiner} Steiner`));
    await page.waitForSelector(`#instances li[data-uid="${uid}"][data-status="verified"]`, { timeout: 60_000 });
    const [dl] = await Promise.all([page.waitForEvent('download'), page.click('#download')]);
    const out = join(scratch, `warm-${name}`);
    await dl.saveAs(out);
    const report = cliVerify(join(FIX, `${uid}.instance.json`), out);
    assert.equal(report.obtuse_triangles, 0);
    assert.ok(report.steiner_points <= steiner, `no worse than the start (${report.steiner_points} <= ${steiner})`);
    // The histogram of the finished view agrees with the verifier: 3 corners per triangle, none obtuse.
    await page.waitForFunction((n) => document.getElementById('histogram')?.dataset.corners === String(3 * n), report.triangles);
    assert.equal(await page.getAttribute('#histogram', 'data-obtuse'), '0');
  });

  test('while paused at the start the histogram counts exactly the obtuse triangles the solver reports', async () => {
    await dropFiles([{ name: CHALLENGE[2], data: fixture(CHALLENGE[2]) }]);
    const uid = 'simple-polygon-exterior_10_310dc6c7';
    await page.waitForSelector(`#instances li[data-uid="${uid}"]`);
    await selectInstance(uid);
    await page.click('#step'); // starts paused and does one move
    await page.waitForSelector(`#instances li[data-uid="${uid}"][data-status="paused"]`);
    // The drawn state's obtuse count (view subtitle, from the same progress message as the snapshot).
    const drawnObtuse = () => /#obtuse (\d+)/.exec(document.getElementById('view-sub')?.textContent ?? '')?.[1];
    await page.waitForFunction(drawnObtuse);
    await page.waitForFunction(
      () =>
        document.getElementById('histogram')?.dataset.obtuse ===
        /#obtuse (\d+)/.exec(document.getElementById('view-sub')?.textContent ?? '')?.[1],
    );
    const obtuse = Number(await page.evaluate(drawnObtuse));
    const over = await page.$$eval('#histogram .hbar.over.nonzero', (b) => b.length);
    assert.equal(obtuse > 0, over > 0, `obtuse ${obtuse}, non-empty > 90° bins ${over}`);
    await page.click('#stop');
    await page.waitForSelector(`#instances li[data-uid="${uid}"]:is([data-status="verified"], [data-status="obtuse"], [data-status="failed"])`, { timeout: 60_000 });
  });

  test('a zip of three instances is solved on the pool and downloaded as a zip of three verified solutions', async () => {
    // A fresh page: the three instances come only from the zip (remove all also forgets the stored copies).
    await page.click('#remove-all');
    await page.reload();
    await page.waitForFunction(() => /nonobtuse/.test(document.getElementById('engine')?.textContent ?? ''));
    const zip = zipSync(Object.fromEntries(CHALLENGE.map((n) => [`batch/${n}`, strToU8(fixture(n))])));
    await page.fill('#budget', '2');
    await page.selectOption('#speed', { index: 4 });
    await dropFiles([{ name: 'three.zip', data: zip }]);
    await page.waitForSelector('#instances li[data-uid="simple-polygon-exterior_10_310dc6c7"]');
    await page.click('#solve-all');
    assert.equal(await page.$$eval('#instances li', (l) => l.length), 3);
    for (const n of CHALLENGE) {
      const uid = n.replace('.instance.json', '');
      await page.waitForSelector(`#instances li[data-uid="${uid}"][data-status="verified"]`, { timeout: 90_000 });
    }
    const [dl] = await Promise.all([page.waitForEvent('download'), page.click('#download-all')]);
    const file = join(scratch, 'solutions.zip');
    await dl.saveAs(file);
    const entries = unzipSync(new Uint8Array(readFileSync(file)));
    const names = Object.keys(entries).sort();
    for (const n of CHALLENGE) {
      const sol = n.replace('.instance.json', '.solution.json');
      assert.ok(names.includes(sol), `${sol} at the zip root (got ${names.join(', ')})`);
      const out = join(scratch, sol);
      writeFileSync(out, strFromU8(entries[sol]));
      cliVerify(join(FIX, n), out);
    }
    assert.ok(names.every((n) => !n.includes('/')), 'all entries at the zip root');
    // The batch line adds up exactly the downloaded solutions.
    const sum = CHALLENGE.reduce((a, n) => a + JSON.parse(strFromU8(entries[n.replace('.instance.json', '.solution.json')])).steiner_points_x.length, 0);
    assert.match(await page.textContent('#totals'), new RegExp(`^3/3 non-obtuse · Σ Steiner ${sum}( ·|$)`));
  });

  test('dark mode: the toggle switches page and canvas, and the choice survives a reload', async () => {
    const bg = async () => {
      const png = await page.locator('#canvas').screenshot({ clip: undefined });
      return page.evaluate(async (b64) => {
        const bin = atob(b64);
        const bytes = new Uint8Array(bin.length);
        for (let i = 0; i < bin.length; i++) bytes[i] = bin.charCodeAt(i);
        const img = await createImageBitmap(new Blob([bytes], { type: 'image/png' }));
        const c = new OffscreenCanvas(img.width, img.height);
        const ctx = c.getContext('2d');
        ctx.drawImage(img, 0, 0);
        const d = ctx.getImageData(2, img.height - 2, 1, 1).data;
        return d[0] + d[1] + d[2];
      }, png.toString('base64'));
    };
    const initial = await page.getAttribute('html', 'data-theme');
    assert.equal(initial, 'light', 'headless Chromium prefers light');
    const f0 = await frames();
    await page.click('#theme');
    assert.equal(await page.getAttribute('html', 'data-theme'), 'dark');
    await frameAfter(f0);
    let dark = await bg();
    for (let i = 0; i < 20 && dark > 200; i++) {
      await page.waitForTimeout(100);
      dark = await bg();
    }
    assert.ok(dark < 200, `the canvas background is dark (${dark})`);
    await page.screenshot({ path: join(OUT, 'dark.png') });
    await page.reload();
    await page.waitForFunction(() => /nonobtuse/.test(document.getElementById('engine')?.textContent ?? ''));
    assert.equal(await page.getAttribute('html', 'data-theme'), 'dark', 'remembered in localStorage');
    await page.keyboard.press('d');
    assert.equal(await page.getAttribute('html', 'data-theme'), 'light');
    let light = await bg();
    for (let i = 0; i < 20 && light < 600; i++) {
      await page.waitForTimeout(100);
      light = await bg();
    }
    assert.ok(light >= 600, `the canvas background is light again (${light})`);
  });

  test('without OffscreenCanvas (?render=main) the main thread draws the same view', async () => {
    await onFreshPage(async (p) => {
      assert.equal(await p.getAttribute('#canvas', 'data-render'), 'main');
      await p.setInputFiles('#file-input', [
        join(FIX, 'tiny_square_4.instance.json'),
        join(FIX, 'tiny_square_4.solution.json'),
      ]);
      await p.waitForSelector('#verdict[data-state="verified"]');
      await p.waitForFunction(() => Number(document.getElementById('canvas')?.dataset.frames ?? 0) > 0);
      const ink = await p.evaluate(() => {
        const c = document.getElementById('canvas');
        const d = c.getContext('2d').getImageData(0, 0, c.width, c.height).data;
        let n = 0;
        for (let i = 0; i < d.length; i += 16) if (d[i] < 200) n++;
        return n / (d.length / 16);
    });
    assert.ok(ink > 0.001, `the fallback drew the triangulation (ink ${ink})`);
    }, { query: '?render=main' });
  });

  test('with 2 workers (?workers=2) one instance is searched by both seeds; the download is verified and its meta lists them', async () => {
    await onFreshPage(async (p) => {
      await p.setInputFiles('#file-input', [join(FIX, CHALLENGE[1])]);
      const uid = 'point-set_10_c04b0024';
      await p.waitForSelector(`#instances li[data-uid="${uid}"]`);
      await p.click(`#instances li[data-uid="${uid}"]`);
      await p.fill('#budget', '3');
      await p.fill('#seed', '11');
      await p.selectOption('#speed', { index: 4 });
      await p.click('#start');
      await p.waitForSelector(`#instances li[data-uid="${uid}"][data-status="verified"]`, { timeout: 90_000 });
      const log = await p.$$eval('#messages li', (lis) => lis.map((li) => li.textContent ?? ''));
      assert.ok(log.some((t) => /2 workers search it \(seeds 11, 12\)/.test(t)), `the log names the group: ${log.join(' | ')}`);
      const [dl] = await Promise.all([p.waitForEvent('download'), p.click('#download')]);
      const file = join(scratch, `portfolio-${dl.suggestedFilename()}`);
      await dl.saveAs(file);
      const sol = JSON.parse(readFileSync(file, 'utf8'));
      assert.equal(sol.instance_uid, uid);
      assert.equal(sol.meta.jobs, 2);
      assert.deepEqual(sol.meta.seeds, [11, 12]);
      assert.ok([11, 12].includes(sol.meta.seed), `the solution comes from one of the group's seeds (${sol.meta.seed})`);
      cliVerify(join(FIX, CHALLENGE[1]), file);
    }, { query: '?workers=2' });
  });

  test('one source of truth: a stop mid-construction is "valid but obtuse", a better file is kept, a worse restart never replaces it, and the download is the kept bytes', async () => {
    const uid = 'point-set_10_c04b0024';
    await onFreshPage(async (p) => {
      await dropFiles([{ name: CHALLENGE[1], data: fixture(CHALLENGE[1]) }], p);
      await p.waitForSelector(`#instances li[data-uid="${uid}"]`);
      // Run 1: slow pace, stopped after its first moves, still in construction.
      await p.fill('#budget', '30');
      await p.selectOption('#speed', { index: 0 });
      await p.click('#start');
      await p.waitForFunction(() => Number(document.getElementById('canvas')?.dataset.snapshots) >= 1);
      await p.click('#stop');
      await p.waitForSelector(`#instances li[data-uid="${uid}"]:is([data-status="obtuse"], [data-status="verified"])`, { timeout: 60_000 });
      const status1 = await p.getAttribute(`#instances li[data-uid="${uid}"]`, 'data-status');
      assert.equal(status1, 'obtuse', 'stopped during construction: obtuse triangles remain');
      assert.equal(await p.getAttribute('#verdict', 'data-state'), 'obtuse');
      const v1 = await p.textContent('#verdict');
      assert.match(v1, /valid but obtuse \(run 1 /);
      assert.doesNotMatch(v1, /✓|verified/);
      const log1 = (await p.$$eval('#messages li', (l) => l.map((x) => x.textContent))).find((t) => t.includes('run 1 stopped'));
      assert.match(log1, /valid but obtuse: [1-9]\d* obtuse/);
      assert.doesNotMatch(log1, /verified/);
      // A valid non-obtuse file beats it: it becomes the kept solution, and Download gives exactly its bytes.
      const name = `${uid}.solution.json`;
      await dropFiles([{ name, data: fixture(name) }], p);
      await p.waitForSelector(`#verdict[data-state="verified"][data-source="file ${name}"]`);
      assert.equal((await downloadText(p)).text, fixture(name));
      // Run 2, again stopped early: worse (obtuse), so it is offered separately and the download does not change.
      await p.click('#start');
      await p.waitForSelector(`#instances li[data-uid="${uid}"][data-status="running"]`);
      await p.waitForFunction(() => Number(document.getElementById('canvas')?.dataset.snapshots) >= 2);
      await p.click('#pause');
      await p.waitForSelector(`#instances li[data-uid="${uid}"][data-status="paused"]`);
      await p.click('#step');
      // While paused after a step, the panel and the canvas badge show the same live state.
      await p.waitForFunction(() => {
        const sub = document.getElementById('view-sub')?.textContent ?? '';
        const m = /#Steiner (\d+)/.exec(sub);
        return m && document.getElementById('s-steiner')?.textContent === m[1] && /run 2 \(paused\)/.test(sub);
    });
    assert.equal(await p.textContent('#s-source'), 'run 2 (paused)');
    await p.click('#stop');
    await p.waitForSelector(`#instances li[data-uid="${uid}"]:is([data-status="obtuse"], [data-status="verified"])`, { timeout: 60_000 });
    await p.waitForSelector('#other:not([hidden])');
    assert.equal(await p.getAttribute('#verdict', 'data-source'), `file ${name}`);
    assert.match(await p.textContent('#other-text'), /Not kept \(run 2 /);
    assert.equal((await downloadText(p)).text, fixture(name), 'the download is still the kept file');
    // The worse one is there on request, under a name that says so.
    const other = await downloadText(p, '#download-other');
    assert.equal(other.name, `${uid}.not-kept.solution.json`);
    assert.notEqual(other.text, fixture(name));
    // Compare: both drawn, counts side by side, the download unchanged.
    const fileSteiner0 = JSON.parse(fixture(name)).steiner_points_x.length;
    const otherSteiner = JSON.parse(other.text).steiner_points_x.length;
    await p.click('#compare');
    await p.waitForSelector('#compare-table:not([hidden])');
    const cells = await p.$$eval('#compare-table tr', (rows) => rows.map((r) => [...r.children].map((c) => c.textContent)));
    assert.deepEqual(cells.find((r) => r[0] === 'Steiner'), ['Steiner', String(fileSteiner0), String(otherSteiner)]);
    assert.match(await p.textContent('#view-sub'), /^compare: kept: file .* vs not kept run 2 /);
    await p.screenshot({ path: join(OUT, 'compare.png') });
    await p.click('#compare');
    await p.waitForSelector('#compare-table', { state: 'hidden' });
    // Run 3 at full speed: the kept solution afterwards is the better of the file and the run.
    await p.fill('#budget', '2');
    await p.selectOption('#speed', { index: 4 });
    await p.click('#start');
    await p.waitForSelector(`#instances li[data-uid="${uid}"]:is([data-status="verified"], [data-status="obtuse"])`, { timeout: 60_000 });
    await p.waitForFunction(() => !/run 3 \(/.test(document.getElementById('s-source')?.textContent ?? ''));
    const kept = await downloadText(p);
    const keptReport = cliVerify(join(FIX, CHALLENGE[1]), kept.file);
    const fileSteiner = JSON.parse(fixture(name)).steiner_points_x.length;
    assert.equal(keptReport.obtuse_triangles, 0);
    assert.ok(keptReport.steiner_points <= fileSteiner, `kept ${keptReport.steiner_points} <= file ${fileSteiner}`);
    assert.equal(Number(await p.getAttribute('#verdict', 'data-steiner')), keptReport.steiner_points, 'the verdict describes the downloaded file');
    // The plot has the run's history.
    assert.ok(Number(await p.getAttribute('#plot', 'data-points')) >= 1);
    assert.notEqual(await p.getAttribute('#plot path.all', 'd'), '');
    assert.match(await p.textContent('#s-first'), /\d/);
    // Reload: the instance and the kept solution come back from this browser's storage.
    await p.reload();
    await engineReady(p);
    await p.waitForSelector(`#instances li[data-uid="${uid}"]`);
    await p.waitForFunction(() => [...document.querySelectorAll('#messages li')].some((li) => /restored 1 instance and 1 verified solution/.test(li.textContent ?? '')));
    await p.waitForSelector('#verdict[data-state="verified"]');
    assert.match(await p.getAttribute('#verdict', 'data-source'), /restored$/);
    assert.equal((await downloadText(p)).text, kept.text, 'the restored download is the same file');
    // The last run's plot comes back too.
    assert.ok(Number(await p.getAttribute('#plot', 'data-points')) >= 1, 'the plot survives the reload');
    await p.screenshot({ path: join(OUT, 'restored.png') });
    // Forget it: after the next reload nothing is restored.
    await p.click('#clear-store');
    await p.waitForFunction(() => /cleared/.test(document.getElementById('store-status')?.textContent ?? ''));
    await p.reload();
    await engineReady(p);
    await p.waitForTimeout(500);
    assert.equal(await p.$$eval('#instances li', (l) => l.length), 0);
    });
  });

  test('a running search is stored while it runs: leaving asks first, and the reload restores its best so far', async () => {
    const uid = 'ortho_10_d2723dcc';
    await onFreshPage(async (p) => {
      await p.setInputFiles('#file-input', [join(FIX, CHALLENGE[0])]);
      await p.waitForSelector(`#instances li[data-uid="${uid}"]`);
      await p.fill('#budget', '600');
      await p.selectOption('#speed', { index: 3 });
      await p.click('#start');
      await p.waitForSelector(`#instances li[data-uid="${uid}"][data-status="running"]`);
      // Within a few seconds the running search's best is verified, kept and stored.
      await p.waitForSelector('#verdict[data-state="verified"]', { timeout: 30_000 });
      const source = await p.getAttribute('#verdict', 'data-source');
      assert.match(source, /^run 1 \(seed 1, 600 s\)$/);
      const steiner = await p.getAttribute('#verdict', 'data-steiner');
      await p.waitForTimeout(300); // the IndexedDB write completes
      let dialog;
      p.once('dialog', (d) => {
        dialog = d.type();
        void d.accept();
    });
    await p.reload();
    assert.equal(dialog, 'beforeunload', 'leaving a running search asks first');
    await engineReady(p);
    await p.waitForSelector('#verdict[data-state="verified"]');
    assert.equal(await p.getAttribute('#verdict', 'data-source'), `${source}, restored`);
    // The restored one is the stored best: never worse than what was shown before leaving.
    assert.ok(Number(await p.getAttribute('#verdict', 'data-steiner')) <= Number(steiner));
    const d = await downloadText(p);
    cliVerify(join(FIX, CHALLENGE[0]), d.file);
    // Run numbers go on after the reload: the next run is run 2, never a second "run 1".
    await p.fill('#budget', '1');
    await p.click('#start');
    await p.waitForFunction(() => /^run 2 \(/.test(document.getElementById('s-source')?.textContent ?? ''), null, { timeout: 30_000 });
    });
  });

  test('"stop at the best known count" ends the search as soon as it reaches it', async () => {
    const uid = 'ortho_10_d2723dcc';
    await onFreshPage(async (p) => {
      await p.setInputFiles('#file-input', [join(FIX, CHALLENGE[0])]);
      await p.waitForSelector(`#instances li[data-uid="${uid}"]`);
      await p.fill('#budget', '600');
      await p.check('#stop-best');
      await p.click('#start');
      await p.waitForSelector(`#instances li[data-uid="${uid}"][data-status="verified"]`, { timeout: 120_000 });
      const log = await p.$$eval('#messages li', (l) => l.map((x) => x.textContent));
      assert.ok(log.some((t) => /reached the best known count \(3\); stopping/.test(t)), log.join(' | '));
      // The verdict follows the row within a frame.
      await p.waitForSelector('#verdict[data-state="verified"][data-steiner="3"]');
      const elapsed = await p.textContent('#s-elapsed');
      assert.match(elapsed, /^[\d.]+ (ms|s) \/ 10 min 0 s$/, `stopped in seconds, not at the 600 s budget (${elapsed})`);
    });
  });

  test('a 10,000-vertex orthogonal polygon loads, pans and zooms, and is solved in a worker to a verified solution', async () => {
    const inst = orthoHistogram(4999, 1);
    const file = join(scratch, `${inst.instance_uid}.instance.json`);
    writeFileSync(file, JSON.stringify(inst));
    await onFreshPage(async (p) => {
      const frames = async () => Number((await p.getAttribute('#canvas', 'data-frames')) ?? 0);
      const redrawn = (n) => p.waitForFunction((k) => Number(document.getElementById('canvas')?.dataset.frames ?? 0) > k, n);
      await p.setInputFiles('#file-input', [file]);
      await p.waitForFunction((u) => document.getElementById('canvas')?.dataset.uid === u, inst.instance_uid, { timeout: 60_000 });
      const box = await p.locator('#canvas').boundingBox();
      const [cx, cy] = [box.x + box.width / 2, box.y + box.height / 2];
      let n = await frames();
      await p.mouse.move(cx, cy);
      await p.mouse.down();
      await p.mouse.move(cx + 80, cy + 30, { steps: 4 });
      await p.mouse.up();
      await redrawn(n);
      n = await frames();
      await p.mouse.wheel(0, -480);
      await redrawn(n);
      await p.fill('#budget', '2');
      await p.click('#start');
      await p.waitForSelector(`#instances li[data-uid="${inst.instance_uid}"][data-status="verified"]`, { timeout: 180_000 });
      await p.waitForSelector('#verdict[data-state="verified"]');
      // Zoomed in on the solved mesh: the view still draws after the run (the pointer went to
      // the Start button; a wheel there would scroll the panel).
      await p.mouse.move(cx, cy);
      n = await frames();
      await p.mouse.wheel(0, -480);
      await redrawn(n);
      await p.screenshot({ path: join(OUT, 'large-ortho.png') });
      const { file: sol, text } = await downloadText(p);
      assert.equal(JSON.parse(text).instance_uid, inst.instance_uid);
      const report = cliVerify(file, sol);
      assert.equal(report.obtuse_triangles, 0, 'the downloaded solution is non-obtuse');
    });
  });

  test('bad options are refused with a reason; hover styles and readouts follow the view', async () => {
    await onFreshPage(async (p) => {
      // The empty canvas shows no title box (dark mode showed an empty one).
      assert.equal(await p.isVisible('.top-left'), false);
      await p.setInputFiles('#file-input', [join(FIX, CHALLENGE[2])]);
      const uid = 'simple-polygon-exterior_10_310dc6c7';
      await p.waitForSelector(`#instances li[data-uid="${uid}"]`);
      for (const [budget, seed, re] of [['-5', '1', /budget -5 s must be more than 0 s/], ['0', '1', /budget 0 s/], ['3', '-3', /seed -3 must be a whole number/]]) {
        await p.fill('#budget', budget);
        await p.fill('#seed', seed);
        await p.click('#start');
        await p.waitForSelector('#options-error:not([hidden])');
        assert.match(await p.textContent('#options-error'), re);
        assert.equal(await p.getAttribute(`#instances li[data-uid="${uid}"]`, 'data-status'), 'loaded', 'nothing started');
      }
      await p.fill('#budget', '30');
      await p.fill('#seed', '1');
      // Paused at the start: the live state has obtuse triangles; hover one of its triangles.
      await p.click('#step');
      await p.waitForSelector(`#instances li[data-uid="${uid}"][data-status="paused"]`);
      assert.equal(await p.isVisible('#options-error'), false);
      const box = await p.locator('#canvas').boundingBox();
      let found = false;
      for (let fx = 0.3; fx <= 0.7 && !found; fx += 0.1) {
        for (let fy = 0.3; fy <= 0.7 && !found; fy += 0.1) {
          await p.mouse.move(box.x + box.width * fx, box.y + box.height * fy);
          found = await p.waitForSelector('#inspect:not([hidden])', { timeout: 400 }).then(() => true, () => false);
        }
      }
      assert.ok(found, 'a triangle under the pointer');
      // Paused during construction: no stats value is clipped ("2.6 / :").
      const clipped = await p.$$eval('.stats dd', (dds) => dds.filter((d) => d.scrollWidth > d.clientWidth + 1).map((d) => `${d.id}: ${d.textContent}`));
      assert.deepEqual(clipped, []);
      assert.match(await p.textContent('#s-elapsed'), /^\d+\.\d \/ 30\.0 s$/);
      const rows = await p.$$eval('#inspect tr', (r) => r.map((x) => ({ cls: x.dataset.class, classes: x.className, color: getComputedStyle(x.querySelector('.cls')).color, weight: getComputedStyle(x.querySelector('.cls')).fontWeight })));
      const notObtuse = rows.filter((r) => r.cls === 'not obtuse');
      assert.ok(notObtuse.length >= 2, JSON.stringify(rows));
      for (const r of notObtuse) {
        assert.ok(!r.classes.split(' ').includes('obtuse'), `"not obtuse" is not styled as obtuse: ${r.classes}`);
        assert.notEqual(Number(r.weight), 600, 'not bold');
      }
      // + zooms about the centre: the world point under the still pointer changes at once.
      const before = await p.textContent('#cursor');
      await p.evaluate(() => document.activeElement?.blur());
      await p.keyboard.press('+');
      await p.waitForFunction((b) => document.getElementById('cursor')?.textContent !== b, before, { timeout: 2000 });
      await p.keyboard.press('x');
      await p.waitForSelector(`#instances li[data-uid="${uid}"]:not([data-status="paused"])`, { timeout: 60_000 });
    });
  });

  test('caps: a zip bomb, an oversized file and a crafted uid get clear handling; the page keeps working', async () => {
    await onFreshPage(async (p) => {
      // A zip whose directory says 5 × 60 MiB: refused before anything is inflated.
      const z = zipSync(Object.fromEntries([0, 1, 2, 3, 4].map((i) => [`e${i}.json`, strToU8('{}')])));
      const v = new DataView(z.buffer, z.byteOffset, z.byteLength);
      for (let i = 0; i + 46 <= z.length; i++) if (v.getUint32(i, true) === 0x02014b50) v.setUint32(i + 24, 60 * 1024 * 1024, true);
      await dropFiles([{ name: 'bomb.zip', data: z }], p);
      await p.waitForSelector('#alerts:not([hidden])');
      assert.match(await p.textContent('#alerts'), /bomb\.zip: refused: .*256 MiB/);
      // A 65 MiB file is not even read.
      const big = join(scratch, 'huge.instance.json');
      writeFileSync(big, Buffer.alloc(65 * 1024 * 1024, 0x20));
      await p.setInputFiles('#file-input', [big]);
      await p.waitForFunction(() => /huge\.instance\.json: too large: 65 MiB/.test(document.getElementById('alerts')?.textContent ?? ''));
      // A crafted uid: the download name stays flat, the JSON keeps the uid, and the rename is said.
      const crafted = '../../evil/x y';
      const inst = JSON.parse(fixture('tiny_square_4.instance.json'));
      inst.instance_uid = crafted;
      const sol = JSON.parse(fixture('tiny_square_4.solution.json'));
      sol.instance_uid = crafted;
      await dropFiles([
        { name: 'crafted.instance.json', data: JSON.stringify(inst) },
        { name: 'crafted.solution.json', data: JSON.stringify(sol) },
      ], p);
      await p.waitForSelector('#verdict[data-state="verified"]');
      const d = await downloadText(p);
      assert.equal(d.name, '______evil_x_y.solution.json'); // crates/model's rule, as the CLI names it
      assert.ok(!d.name.includes('/') && !d.name.startsWith('.'), d.name);
      assert.equal(JSON.parse(d.text).instance_uid, crafted);
      assert.ok((await p.$$eval('#messages li.warn', (l) => l.map((x) => x.textContent))).some((t) => /unsafe in file names/.test(t)));
      // Still working.
      await p.setInputFiles('#file-input', [join(FIX, CHALLENGE[0])]);
      await p.waitForSelector('#instances li[data-uid="ortho_10_d2723dcc"]');
    });
  });

  for (const [label, viewport] of [['phone 390×844', { width: 390, height: 844 }], ['desktop 1440×900', { width: 1440, height: 900 }]]) {
    test(`layout on a ${label}: full-width canvas, nothing off-screen; the gallery loads an example without a file`, async () => {
      const phone = viewport.width < 800;
      await onFreshPage(async (p) => {
        // Gallery: an example instance, no file of one's own.
        await p.selectOption('#gallery', { index: 3 });
        const example = await p.$eval('#gallery', (s) => s.value);
        await p.click('#gallery-load');
        const uid = example.replace('.instance.json', '');
        await p.waitForSelector(`#instances li[data-uid="${uid}"]`);
        await p.waitForFunction((u) => document.getElementById('canvas')?.dataset.uid === u, uid);
        // The whole uid is in the row, wrapped, not cut.
        const name = await p.$eval(`#instances li[data-uid="${uid}"] .name`, (e) => ({ text: e.textContent, cut: e.scrollWidth > e.clientWidth + 1 }));
        assert.deepEqual(name, { text: uid, cut: false });
        const canvas = await p.locator('#canvas').boundingBox();
        if (phone) {
          assert.ok(canvas.width >= viewport.width - 40, `canvas is full width (${canvas.width})`);
          assert.ok(canvas.height >= 300, `canvas is tall enough (${canvas.height})`);
        } else {
          assert.ok(canvas.width >= 900 && canvas.height >= 700, `canvas ${canvas.width}×${canvas.height}`);
        }
        const overflow = await p.evaluate(() => document.documentElement.scrollWidth);
        assert.ok(overflow <= viewport.width, `page width ${overflow} <= ${viewport.width}`);
        // Nothing visible sticks out to the right or left.
        const off = await p.evaluate((w) => {
          const out = [];
          for (const e of document.querySelectorAll('button, select, input, label, .badge, h1, .dropzone, .card, canvas')) {
            const r = e.getBoundingClientRect();
            if (r.width === 0 || r.height === 0 || getComputedStyle(e).visibility === 'hidden') continue;
            if (e.closest('[hidden]')) continue;
            if (r.right > w + 0.5 || r.left < -0.5) out.push(`${e.tagName}#${e.id}.${e.className} ${r.left}..${r.right}`);
          }
          return out;
        }, viewport.width);
        assert.deepEqual(off, []);
        // The canvas toolbar does not cover the drop zone.
        const tools = await p.locator('.top-right-tools').boundingBox();
        const drop = await p.locator('#drop').boundingBox();
        const overlap = !(tools.y >= drop.y + drop.height || drop.y >= tools.y + tools.height || tools.x >= drop.x + drop.width || drop.x >= tools.x + tools.width);
        assert.equal(overlap, false, 'toolbar and drop zone do not overlap');
        await inkAtLeast(0.001, 'the canvas shows the example', p);
        await p.screenshot({ path: join(OUT, `layout-${viewport.width}x${viewport.height}.png`), fullPage: true });
        if (phone) {
          // Touch: a one-finger drag pans the view (the exported SVG moves).
          const cx = canvas.x + canvas.width / 2;
          const cy = canvas.y + canvas.height / 2;
          const client = await p.context().newCDPSession(p);
          const touch = async (type, pts) => client.send('Input.dispatchTouchEvent', { type, touchPoints: pts });
          await touch('touchStart', [{ x: cx, y: cy }]);
          await touch('touchMove', [{ x: cx + 60, y: cy }]);
          await touch('touchEnd', []);
          // Two fingers spread apart: zoom in.
          await touch('touchStart', [{ x: cx - 20, y: cy, id: 1 }, { x: cx + 20, y: cy, id: 2 }]);
          await touch('touchMove', [{ x: cx - 60, y: cy, id: 1 }, { x: cx + 60, y: cy, id: 2 }]);
          await touch('touchEnd', []);
          const [dl] = await Promise.all([p.waitForEvent('download'), p.click('#svg')]);
          const f = join(scratch, 'touch.svg');
          await dl.saveAs(f);
          const pts = /<polygon class="boundary" points="([^"]*)"/.exec(readFileSync(f, 'utf8'))[1].split(' ').map((q) => q.split(',').map(Number));
          const xs = pts.map((q) => q[0]);
          const width = Math.max(...xs) - Math.min(...xs);
          assert.ok(width > canvas.width * 1.2, `pinch zoomed in: boundary ${width} px wide in a ${canvas.width} px canvas`);
        }
      }, { viewport, extra: phone ? { hasTouch: true, isMobile: true, deviceScaleFactor: 2 } : {} });
    });
  }

  test('no console errors and no request to another origin', () => {
    assert.deepEqual(problems, []);
    assert.deepEqual(foreign, []);
  });
});
