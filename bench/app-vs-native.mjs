#!/usr/bin/env node
// Benchmark: the app's own solving path against the native CLI, side by side. A benchmark, not
// a test: it prints a table and asserts nothing.
//
//   npm run bench:app -- [options] [INSTANCE.json | UID ...]
//
// The page side is dist/bench.html's `benchApp`: a SolverPool of the app's solver.worker.ts
// workers, at the app's default pace (protocol.ts DEFAULT_PACE, "fast"), the job live (it
// streams snapshots as the viewed job does), portfolio on as in the app. The native side is
// `nonobtuse solve FILE --time S --seed N` (1 thread; with --workers W > 1, --jobs W). Runs
// alternate native/page (page/native on even reps). Per instance: steps, steps/s, Steiner count
// and the time to the first non-obtuse state on both sides, and the page's pause latency (a
// `pause` sent halfway until the worker's paused reply: how responsive the worker is).
//
// Options:
//   --set FILE     instance uids or paths, one per line; default bench/quick-set.txt (when no files)
//   --dir DIR      folder of <uid>.instance.json for --set; default ../shared/instances/challenge
//   --time S       budget per run in seconds; default 20
//   --seed N       seed on both sides; default 1
//   --workers W    page workers (= native --jobs); default 1
//   --reps R       repetitions per instance and side; default 1
//   --cli PATH     native binary; default $NONOBTUSE_CLI or target/release/nonobtuse
//   --no-build     do not build (scripts/build-wasm.sh, vite build, cargo build --release)
//   --dist DIR     serve this build instead of dist/

import { execFile } from 'node:child_process';
import { existsSync, mkdtempSync, readFileSync, rmSync } from 'node:fs';
import os from 'node:os';
import { join, resolve } from 'node:path';
import { COMMON_OPTIONS, ROOT, defaultCli, f0, f1, f2, launch, loadInstance, median, parseOptions, readSet, run, servePreview, table } from './common.mjs';

function usage(msg) {
  if (msg) console.error(`bench:app: ${msg}`);
  console.error('usage: npm run bench:app -- [--set FILE] [--dir DIR] [--time S] [--seed N] [--workers W] [--reps R] [--cli PATH] [--no-build] [--dist DIR] [FILE|UID ...]');
  process.exit(2);
}

function parseArgs(argv) {
  const defaults = { set: undefined, dir: join(ROOT, '../shared/instances/challenge'), time: 20, seed: 1, workers: 1, reps: 1, cli: undefined, build: true, dist: join(ROOT, 'dist') };
  const o = parseOptions(argv, defaults, {
    ...COMMON_OPTIONS,
    '--time': ['time', 'num', 0.1],
    '--seed': ['seed', 'int'],
    '--workers': ['workers', 'int', 1],
    '--reps': ['reps', 'int', 1],
  }, usage);
  if (o.set === undefined && o.files.length === 0) o.set = join(ROOT, 'bench/quick-set.txt');
  o.cli ??= defaultCli();
  return o;
}

/** `nonobtuse solve` into a temporary folder: Steiner count and first non-obtuse from its line,
 * steps from the written solution's meta. */
function nativeRun(o, inst) {
  const out = mkdtempSync(join(os.tmpdir(), 'bench-app-'));
  const args = ['solve', inst.path, '-o', out, '--time', String(o.time), '--seed', String(o.seed)];
  if (o.workers > 1) args.push('--jobs', String(o.workers));
  return new Promise((res, rej) => {
    execFile(o.cli, args, { cwd: ROOT, maxBuffer: 1 << 24 }, (err, stdout, stderr) => {
      try {
        const line = stdout.split('\n').find((l) => l.startsWith(`${inst.uid} `)) ?? '';
        const first = /first_non_obtuse=([\d.]+)s/.exec(line);
        const file = join(out, `${inst.uid}.solution.json`);
        if (!existsSync(file)) throw new Error(`no solution written (exit ${err?.code ?? 0}):\n${stdout}\n${stderr}`);
        const sol = JSON.parse(readFileSync(file, 'utf8'));
        res({ steps: sol.meta?.steps ?? null, steiner: sol.steiner_points_x.length, firstMs: first ? Number(first[1]) * 1000 : null, ok: /\bOK\b/.test(line) });
      } catch (e) {
        rej(new Error(`native run of ${inst.uid}: ${e.message}`));
      } finally {
        rmSync(out, { recursive: true, force: true });
      }
    });
  });
}

async function main() {
  const o = parseArgs(process.argv.slice(2));
  let instances;
  try {
    const asPath = (f) => (f.endsWith('.json') || f.includes('/') ? resolve(f) : join(o.dir, `${f}.instance.json`));
    instances = [...o.files.map(asPath), ...(o.set ? readSet(o.set, o.dir) : [])].map(loadInstance);
  } catch (e) {
    usage(e.message);
  }
  if (o.build) {
    run('bash', ['scripts/build-wasm.sh']);
    run('npx', ['vite', 'build', '--logLevel', 'warn']);
    run('cargo', ['build', '--release', '--quiet', '-p', 'nonobtuse-cli']);
  }
  if (!existsSync(o.cli)) usage(`native CLI not found at ${o.cli} (build it, or pass --cli PATH)`);
  if (!existsSync(join(o.dist, 'bench.html'))) usage(`${o.dist}/bench.html is missing: run without --no-build (or npx vite build)`);

  console.log('# nonobtuse bench:app — the app\'s worker path (default pace, live snapshots) vs the native CLI');
  console.log(`# ${new Date().toISOString()}  ${os.cpus().length} core(s); load average ${os.loadavg().map((x) => x.toFixed(2)).join(' ')}`);
  console.log(`# budget ${o.time} s, seed ${o.seed}, ${o.workers} page worker(s) vs native --jobs ${o.workers}, ${o.reps} rep(s); native ${o.cli}`);
  console.log('# the machine may be shared: quote ratios of these side-by-side runs, not absolute figures');
  console.log('');
  const server = await servePreview(o.dist);
  const port = server.port;
  const browser = await launch();
  const rows = [];
  const sums = { nSteps: 0, pSteps: 0, nSteiner: 0, pSteiner: 0, firstRatios: [] };
  try {
    const page = await browser.newPage();
    page.on('pageerror', (e) => console.error(`[bench page] page error: ${e.message}`));
    await page.goto(`http://127.0.0.1:${port}/bench.html`);
    console.log(`# wasm module: ${await page.evaluate(() => window.benchReady)}`);
    console.log('');
    const pageRun = (inst) => page.evaluate(([json, opts]) => window.benchApp(json, opts), [inst.json, { seed: o.seed, timeLimitMs: o.time * 1000, workers: o.workers }]);
    // One short untimed run so V8 has optimised the module's hot code (native is compiled ahead).
    await page.evaluate(([json]) => window.benchApp(json, { seed: 0, timeLimitMs: 1000, workers: 1 }), [instances[0].json]);
    for (const inst of instances) {
      const nat = [];
      const app = [];
      for (let rep = 0; rep < o.reps; rep++) {
        if (rep % 2 === 0) {
          nat.push(await nativeRun(o, inst));
          app.push(await pageRun(inst));
        } else {
          app.push(await pageRun(inst));
          nat.push(await nativeRun(o, inst));
        }
        console.error(`[bench:app] ${inst.uid} rep ${rep + 1}: native ${nat.at(-1).steps} steps ${nat.at(-1).steiner}, page ${app.at(-1).steps} steps ${app.at(-1).steiner}`);
      }
      const m = (xs, k) => median(xs.map((x) => x[k]));
      const [ns, ps] = [m(nat, 'steps'), m(app, 'steps')];
      const [nc, pc] = [m(nat, 'steiner'), m(app, 'steiner')];
      const [nf, pf] = [m(nat, 'firstMs'), m(app, 'firstFeasibleMs')];
      sums.nSteps += ns ?? 0;
      sums.pSteps += ps ?? 0;
      sums.nSteiner += nc ?? 0;
      sums.pSteiner += pc ?? 0;
      if (nf && pf) sums.firstRatios.push(pf / nf);
      rows.push([
        inst.uid, inst.n, f0(ns), f0(ps), ns && ps ? f2(ps / ns) : '-', f0(nc), f0(pc),
        f0(nf), f0(pf), nf && pf ? f2(pf / nf) : '-', f1(m(app, 'pauseLatencyMs')), f0(m(app, 'snapshots')),
        app.every((a) => a.valid && a.obtuse === 0) && nat.every((n) => n.ok) ? 'ok' : 'NOT all non-obtuse',
      ]);
    }
  } finally {
    await browser.close();
    await server.close();
  }
  table(['instance', 'n', 'native_steps', 'page_steps', 'steps_ratio', 'native_steiner', 'page_steiner', 'native_first_ms', 'page_first_ms', 'first_ratio', 'pause_ms', 'snapshots', 'result'], rows);
  console.log('');
  console.log('steps_ratio: page/native steps in the same wall-clock budget (= steps/s ratio); first_ratio: page/native time to the first non-obtuse state');
  console.log('pause_ms: page only, from `pause` to the paused reply; snapshots: live snapshots the page received');
  console.log(`total: steps ${f0(sums.pSteps)} / ${f0(sums.nSteps)} = ${f2(sums.pSteps / sums.nSteps)}; Steiner ${f0(sums.pSteiner)} / ${f0(sums.nSteiner)} = ${f2(sums.pSteiner / sums.nSteiner)}; first non-obtuse median ratio ${f2(median(sums.firstRatios))}`);
  console.log('(targets: steps >= 0.90, first non-obtuse <= 1.30, Steiner within 1%)');
}

main().catch((e) => {
  console.error(`bench:app: ${e.stack ?? e}`);
  process.exit(1);
});
