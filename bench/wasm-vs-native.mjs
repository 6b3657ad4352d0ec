#!/usr/bin/env node
// Benchmark: wasm (headless Chromium, Web Worker) vs native CLI, and main-thread responsiveness
// of the app while it solves. A benchmark, not a test: it prints tables and asserts nothing.
//
//   npm run bench:wasm -- [options] [INSTANCE.json ...]
//   node bench/wasm-vs-native.mjs [options] [INSTANCE.json | UID ...]   (a UID is looked up in --dir)
//
// Options (all optional):
//   --set FILE        instance uids (or paths), one per line, '#' comments; default bench/quick-set.txt
//                     (ignored when instance files are given, unless --set is given explicitly)
//   --dir DIR         folder of <uid>.instance.json for --set; default ../shared/instances/challenge
//   --reps R          repetitions per instance and side, alternating native/wasm; default 3
//   --time S          solver time budget per run in seconds (native runs use all of it; the wasm
//                     run stops at the first non-obtuse state); default 3
//   --seed N          solver seed (same on both sides); default 0
//   --slice MS        wasm Solver.step slice in ms (the CLI uses 250); default 250
//   --cli PATH        native binary; default $NONOBTUSE_CLI or ${CARGO_TARGET_DIR:-target}/release/nonobtuse
//   --no-build        do not run scripts/build-wasm.sh, vite build, cargo build --release -p nonobtuse-cli
//   --no-compare      skip part 1 (wasm vs native)
//   --no-responsive   skip part 2 (main-thread long tasks)
//   --resp FILE|UID   instance for part 2; default the largest (most points) of the set
//   --resp-time S     budget of the solve watched in part 2; default 5
//   --speeds LIST     app speed-menu indices for part 2, comma separated; default 3,4
//                     (3 = "fast (16 ms slices)", the app's default; 4 = "max (60 ms slices)")
//   --no-trace        part 2 without a Chromium trace (no main-thread CPU time / breakdown columns)
//   --dist DIR        serve this build instead of dist/ (e.g. a copy of an older build, to compare)
// Env: CHROMIUM_PATH (default /usr/bin/chromium).
//
// Part 1 measures the time to the first non-obtuse triangulation as the solver reports it
// (Progress.first_feasible_ms: solver time from the first step, excluding parsing and the
// initial CDT), natively via `nonobtuse bench FILE --time S --jobs 1 --seed N` (its `first_s`
// column; 10 ms resolution) and in the built page dist/bench.html (web/src/bench.worker.ts).
// Part 2 opens the real app (dist/index.html), loads the instance through the file input, starts
// the search at the chosen speed and records main-thread long tasks (> 50 ms) with a
// PerformanceObserver({type: 'longtask', buffered: true}) installed before navigation. A Chromium
// trace of the same run adds, per long task, the main thread's own CPU time (wall time minus time
// the thread was descheduled, e.g. by other processes on a shared machine) and what the task did.

import { execFile } from 'node:child_process';
import { existsSync, mkdtempSync, readFileSync, rmSync } from 'node:fs';
import os from 'node:os';
import { join, resolve } from 'node:path';
import { COMMON_OPTIONS, ROOT, defaultCli, f0, f1, f2, geomean, launch, loadInstance, median, parseOptions, readSet, run, servePreview, table } from './common.mjs';

function usage(msg) {
  if (msg) console.error(`bench:wasm: ${msg}`);
  console.error('usage: npm run bench:wasm -- [--set FILE] [--dir DIR] [--reps R] [--time S] [--seed N] [--slice MS] [--dist DIR]\n' +
    '  [--cli PATH] [--no-build] [--no-compare] [--no-responsive] [--resp FILE|UID] [--resp-time S] [--speeds 3,4] [FILE ...]');
  process.exit(2);
}

function parseArgs(argv) {
  const defaults = {
    set: undefined, dir: join(ROOT, '../shared/instances/challenge'), reps: 3, time: 3, seed: 0, slice: 250,
    cli: undefined, build: true, compare: true, responsive: true, resp: undefined, respTime: 5, speeds: [3, 4], trace: true,
    dist: join(ROOT, 'dist'),
  };
  const o = parseOptions(argv, defaults, {
    ...COMMON_OPTIONS,
    '--reps': ['reps', 'int', 1],
    '--time': ['time', 'num', 0.01],
    '--seed': ['seed', 'int'],
    '--slice': ['slice', 'num', 1],
    '--no-compare': ['compare', false],
    '--no-responsive': ['responsive', false],
    '--no-trace': ['trace', false],
    '--resp': ['resp', 'text'],
    '--resp-time': ['respTime', 'num', 0.1],
    '--speeds': ['speeds', 'ints'],
  }, usage);
  if (o.set === undefined && o.files.length === 0) o.set = join(ROOT, 'bench/quick-set.txt');
  o.cli ??= defaultCli();
  return o;
}

/** One native run: `nonobtuse bench FILE --time S --jobs 1 --seed N`, parsing its table row. */
function nativeRun(cli, inst, o) {
  const args = ['bench', inst.path, '--time', String(o.time), '--jobs', '1', '--seed', String(o.seed)];
  return new Promise((res, rej) => {
    // Exit status 1 only means "not non-obtuse within the budget"; the row says so.
    execFile(cli, args, { cwd: ROOT, maxBuffer: 1 << 24 }, (err, stdout, stderr) => {
      const lines = stdout.split('\n');
      const header = lines.find((l) => /^type\s+instance\s+n\s+steiner/.test(l));
      const row = lines.find((l) => l.split(/\s+/)[1] === inst.uid);
      if (!header || !row) {
        rej(new Error(`native CLI printed no row for ${inst.uid} (exit ${err?.code ?? 0}):\n${stdout}\n${stderr}`));
        return;
      }
      const cols = header.trim().split(/\s+/);
      const vals = row.trim().split(/\s+/);
      const get = (name) => vals[cols.indexOf(name)];
      const first = get('first_s');
      res({
        firstMs: first === '-' || first === undefined ? null : Number(first) * 1000,
        steiner: get('steiner'),
        status: get('verified'),
      });
    });
  });
}

async function compare(o, instances, baseUrl, browser) {
  const page = await browser.newPage();
  page.on('pageerror', (e) => console.error(`[bench page] page error: ${e.message}`));
  await page.goto(`${baseUrl}bench.html`);
  const version = await page.evaluate(() => window.benchReady);
  console.log(`wasm module: ${version}; native: ${o.cli}`);
  console.log(`budget ${o.time} s per run, seed ${o.seed}, ${o.reps} rep(s), order native,wasm on odd reps and wasm,native on even reps; one untimed wasm warm-up solve`);
  console.log('');
  const res = instances.map(() => ({ native: [], wasm: [], setup: [], nativeStatus: '', wasmObtuse: null }));
  const wasmRun = async (inst, r) => {
    const x = await page.evaluate(
      ([json, opts]) => window.benchSolve(json, opts),
      [inst.json, { seed: o.seed, timeLimitMs: o.time * 1000, sliceMs: o.slice }],
    );
    r.wasm.push(x.firstFeasibleMs);
    r.setup.push(x.setupMs);
    r.wasmObtuse = x.obtuse;
  };
  const nativeOne = async (inst, r) => {
    const x = await nativeRun(o.cli, inst, o);
    r.native.push(x.firstMs);
    r.nativeStatus = x.status;
  };
  // One untimed solve first, so that V8 has compiled the module's hot code with its optimising
  // tier (the native binary is compiled ahead of time).
  await page.evaluate(
    ([json, opts]) => window.benchSolve(json, opts),
    [instances[0].json, { seed: o.seed, timeLimitMs: Math.min(o.time, 1) * 1000, sliceMs: o.slice }],
  );
  for (let rep = 0; rep < o.reps; rep++) {
    for (let i = 0; i < instances.length; i++) {
      const inst = instances[i];
      const r = res[i];
      if (rep % 2 === 0) {
        await nativeOne(inst, r);
        await wasmRun(inst, r);
      } else {
        await wasmRun(inst, r);
        await nativeOne(inst, r);
      }
      console.error(`[bench:wasm] rep ${rep + 1}/${o.reps} ${inst.uid}: native ${f0(r.native.at(-1))} ms, wasm ${f1(r.wasm.at(-1))} ms`);
    }
  }
  await page.close();
  const rows = [];
  const ratios = [];
  for (let i = 0; i < instances.length; i++) {
    const inst = instances[i];
    const r = res[i];
    const nm = median(r.native);
    const wm = median(r.wasm);
    // The CLI prints first_s with 2 decimals: below ~50 ms the native figure is too coarse.
    const coarse = nm !== null && nm < 50;
    const ratio = nm !== null && wm !== null && nm > 0 ? wm / nm : null;
    if (ratio !== null && !coarse) ratios.push(ratio);
    const missing = r.native.filter((x) => x === null).length + r.wasm.filter((x) => x === null).length;
    rows.push([
      inst.uid, inst.n, f0(nm), f1(wm),
      ratio === null ? '-' : `${f2(ratio)}${coarse ? '*' : ''}`,
      f1(median(r.setup)),
      missing ? `${missing} run(s) found none` : 'ok',
    ]);
  }
  table(['instance', 'n', 'native_ms', 'wasm_ms', 'wasm/native', 'wasm_setup_ms', 'first non-obtuse'], rows);
  console.log('');
  console.log('native_ms, wasm_ms: median time to the first non-obtuse triangulation (solver clock, construction excluded)');
  console.log('wasm_setup_ms: median `new Solver()` (parse + initial CDT) in the worker, not included in wasm_ms');
  console.log('* native median < 50 ms: the CLI prints 10 ms steps, ratio unreliable and left out of the summary');
  console.log(`found none: runs with no non-obtuse state within --time ${o.time} s; medians are over the other runs`);
  const med = median(ratios);
  const geo = geomean(ratios);
  console.log(`summary over ${ratios.length} instance(s): median ratio ${f2(med)}, geometric mean ratio ${f2(geo)}  (target: <= 1.5)`);
}

async function responsive(o, inst, baseUrl, browser, speed) {
  const context = await browser.newContext({ viewport: { width: 1400, height: 860 } });
  const page = await context.newPage();
  page.on('pageerror', (e) => console.error(`[app page] page error: ${e.message}`));
  await page.addInitScript(() => {
    window.__longtasks = [];
    new PerformanceObserver((list) => {
      for (const e of list.getEntries()) window.__longtasks.push({ start: e.startTime, duration: e.duration, name: e.name });
    }).observe({ type: 'longtask', buffered: true });
  });
  await page.goto(baseUrl);
  await page.waitForFunction(() => /nonobtuse/.test(document.getElementById('engine')?.textContent ?? ''));
  await page.setInputFiles('#file-input', [inst.path]);
  const li = `#instances li[data-uid="${inst.uid}"]`;
  await page.waitForSelector(li);
  await page.click(li);
  await page.waitForFunction((u) => document.getElementById('canvas')?.dataset.uid === u, inst.uid);
  await page.fill('#budget', String(o.respTime));
  await page.fill('#seed', String(o.seed));
  await page.selectOption('#speed', { index: speed });
  const speedLabel = await page.$eval('#speed', (s) => s.options[s.selectedIndex]?.textContent ?? '');
  // Long tasks up to here (page load, file parsing) are reported apart from the solve.
  const t0 = await page.evaluate(() => performance.now());
  const traceDir = o.trace ? mkdtempSync(join(os.tmpdir(), 'bench-wasm-')) : undefined;
  const traceFile = traceDir && join(traceDir, 'trace.json');
  if (traceFile) {
    await browser.startTracing(page, {
      path: traceFile,
      categories: ['toplevel', 'devtools.timeline', 'disabled-by-default-devtools.timeline', 'blink', 'cc'],
    });
  }
  await page.click('#start');
  await page.waitForFunction(
    (sel) => ['verified', 'failed', 'error'].includes(document.querySelector(sel)?.getAttribute('data-status') ?? ''),
    li,
    { timeout: (o.respTime + 60) * 1000, polling: 200 },
  );
  // Let the final draw and verification land.
  await page.waitForTimeout(500);
  const out = await page.evaluate((start) => {
    const all = window.__longtasks;
    const during = all.filter((t) => t.start + t.duration >= start);
    return {
      before: all.length - during.length,
      beforeMax: Math.max(0, ...all.filter((t) => t.start + t.duration < start).map((t) => t.duration)),
      during,
      observedMs: performance.now() - start,
      snapshots: Number(document.getElementById('canvas')?.dataset.snapshots ?? 0),
      status: document.querySelector('#instances li.selected, #instances li[aria-selected="true"]')?.getAttribute('data-status') ?? '',
    };
  }, t0);
  const status = await page.getAttribute(li, 'data-status');
  let trace;
  if (traceFile) {
    await browser.stopTracing();
    try {
      trace = analyseTrace(JSON.parse(readFileSync(traceFile, 'utf8')));
    } catch (e) {
      console.error(`[bench:wasm] cannot read the trace: ${e.message}`);
    }
    rmSync(traceDir, { recursive: true, force: true });
  }
  await context.close();
  const d = out.during.map((t) => t.duration);
  return {
    speed: `${speed} ${speedLabel}`,
    count: d.length,
    longest: d.length ? Math.max(...d) : 0,
    total: d.reduce((s, x) => s + x, 0),
    observedMs: out.observedMs,
    snapshots: out.snapshots,
    status,
    before: out.before,
    beforeMax: out.beforeMax,
    list: out.during,
    trace,
  };
}

/** Long main-thread tasks in a Chromium trace: wall vs thread CPU time and what they did. */
function analyseTrace(json) {
  const ev = Array.isArray(json) ? json : json.traceEvents;
  const mains = new Set();
  for (const e of ev) {
    if (e.ph === 'M' && e.name === 'thread_name' && e.args?.name === 'CrRendererMain') mains.add(`${e.pid}:${e.tid}`);
  }
  const onMain = ev.filter((e) => e.ph === 'X' && mains.has(`${e.pid}:${e.tid}`));
  let top = onMain.filter((e) => e.name === 'ThreadControllerImpl::RunTask');
  if (top.length === 0) top = onMain.filter((e) => e.name === 'RunTask');
  const long = top.filter((e) => e.dur > 50_000);
  const ms = (us) => us / 1000;
  const parts = { frame: 0, rafJs: 0, commit: 0, layout: 0, message: 0 };
  let cpuMax = 0;
  let cpuOver = 0;
  let cpuSum = 0;
  for (const t of long) {
    const cpu = t.tdur ?? t.dur;
    cpuMax = Math.max(cpuMax, cpu);
    cpuSum += cpu;
    if (cpu > 50_000) cpuOver++;
    const key = `${t.pid}:${t.tid}`;
    const inside = onMain.filter((e) => e !== t && `${e.pid}:${e.tid}` === key && e.ts >= t.ts && e.ts + (e.dur ?? 0) <= t.ts + t.dur);
    if (inside.some((e) => e.name === 'ProxyMain::BeginMainFrame')) parts.frame++;
    for (const e of inside) {
      if (e.name === 'FireAnimationFrame') parts.rafJs += e.dur;
      else if (e.name === 'Commit') parts.commit += e.dur;
      else if (e.name === 'Layout') parts.layout += e.dur;
      else if (e.name === 'HandlePostMessage' || (e.name === 'FunctionCall' && /onmessage/.test(e.args?.data?.functionName ?? ''))) parts.message += e.dur;
    }
  }
  const frames = onMain.filter((e) => e.name === 'ProxyMain::BeginMainFrame');
  return {
    long: long.length,
    cpuMax: ms(cpuMax),
    cpuOver,
    wallSum: ms(long.reduce((a, t) => a + t.dur, 0)),
    cpuSum: ms(cpuSum),
    frames: parts.frame,
    rafJs: ms(parts.rafJs),
    commit: ms(parts.commit),
    layout: ms(parts.layout),
    message: ms(parts.message),
    allFrames: frames.length,
    frameCpuMax: ms(Math.max(0, ...frames.map((f) => f.tdur ?? f.dur))),
  };
}

async function main() {
  const o = parseArgs(process.argv.slice(2));
  const asPath = (f) => (f.endsWith('.json') || f.includes('/') ? resolve(f) : join(o.dir, `${f}.instance.json`));
  let instances;
  try {
    const paths = [...o.files.map(asPath), ...(o.set ? readSet(o.set, o.dir) : [])];
    instances = paths.map(loadInstance);
  } catch (e) {
    usage(e.message);
  }
  if (o.build) {
    run('bash', ['scripts/build-wasm.sh']);
    run('npx', ['vite', 'build', '--logLevel', 'warn']);
    run('cargo', ['build', '--release', '--quiet', '-p', 'nonobtuse-cli']);
  }
  if (o.compare && !existsSync(o.cli)) usage(`native CLI not found at ${o.cli} (build it, or pass --cli PATH)`);
  if (!existsSync(join(o.dist, 'bench.html'))) usage(`${o.dist}/bench.html is missing: run without --no-build (or npx vite build)`);

  const cpus = os.cpus();
  console.log('# nonobtuse bench:wasm — wasm (Chromium worker) vs native CLI, and main-thread long tasks');
  console.log(`# ${new Date().toISOString()}  ${os.hostname()}  ${cpus.length} core(s) ${cpus[0]?.model ?? ''}`);
  console.log(`# load average at start ${os.loadavg().map((x) => x.toFixed(2)).join(' ')}; machine is SHARED (2 cores, other jobs running): figures are noisy`);
  console.log(`# build served: ${o.dist}`);
  console.log(`# node ${process.version}; chromium ${process.env.CHROMIUM_PATH ?? '/usr/bin/chromium'}; ${instances.length} instance(s)`);
  console.log('');

  const server = await servePreview(o.dist);
  const port = server.port;
  const baseUrl = server.url;
  const browser = await launch();
  try {
    if (o.compare) {
      console.log('## 1. time to first non-obtuse triangulation: native vs wasm');
      await compare(o, instances, baseUrl, browser);
      console.log('');
    }
    if (o.responsive) {
      let inst;
      if (o.resp === undefined) {
        inst = instances.reduce((a, b) => (b.n > a.n ? b : a));
      } else if (o.resp.endsWith('.json') || o.resp.includes('/')) {
        inst = loadInstance(resolve(o.resp));
      } else {
        inst = instances.find((i) => i.uid === o.resp) ?? loadInstance(join(o.dir, `${o.resp}.instance.json`));
      }
      console.log(`## 2. main thread while the app solves (animated): ${inst.uid} (n=${inst.n}), budget ${o.respTime} s, seed ${o.seed}`);
      const rows = [];
      const details = [];
      const results = [];
      for (const speed of o.speeds) {
        const r = await responsive(o, inst, baseUrl, browser, speed);
        results.push(r);
        rows.push([r.speed, r.count, f1(r.longest), f1(r.total), f0(r.observedMs), r.snapshots, r.status ?? '', `${r.before} (max ${f1(r.beforeMax)})`]);
        if (r.list.length) details.push(`speed ${r.speed}: ${r.list.slice(0, 12).map((t) => `${f0(t.duration)} ms @${f0(t.start)}`).join(', ')}${r.list.length > 12 ? ', …' : ''}`);
      }
      table(['speed', 'long_tasks', 'longest_ms', 'sum_ms', 'observed_ms', 'snapshots_drawn', 'result', 'before_start'], rows);
      console.log('');
      const traced = results.filter((r) => r.trace);
      if (traced.length) {
        console.log('Chromium trace of the same runs (main thread, tasks > 50 ms wall time):');
        table(
          ['speed', 'long_tasks', 'wall_sum_ms', 'cpu_sum_ms', 'max_cpu_ms', 'cpu>50ms', 'frames', 'raf_js_ms', 'commit_ms', 'layout_ms', 'onmessage_ms', 'max_frame_cpu_ms'],
          traced.map((r) => {
            const t = r.trace;
            return [r.speed, t.long, f0(t.wallSum), f0(t.cpuSum), f1(t.cpuMax), t.cpuOver, `${t.frames}/${t.long}`, f0(t.rafJs), f0(t.commit), f0(t.layout), f0(t.message), f1(t.frameCpuMax)];
          }),
        );
        console.log('cpu: the main thread\'s own CPU time in those tasks (wall - cpu = time descheduled by other load)');
        console.log('frames: long tasks that are rendering frames; raf_js: requestAnimationFrame callbacks (canvas draw, UI update);');
        console.log('commit: frame commit incl. software canvas raster (--disable-gpu); max_frame_cpu: costliest frame of the whole run, CPU');
        console.log('');
      }
      console.log('long tasks: main-thread tasks > 50 ms from Start until the result is shown (target: none)');
      console.log('before_start: long tasks during page load and file parsing (not part of the target)');
      for (const d of details) console.log(d);
    }
  } finally {
    await browser.close();
    await server.close();
  }
}

main().catch((e) => {
  console.error(`bench:wasm: ${e.stack ?? e}`);
  process.exit(1);
});
