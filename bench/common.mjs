// Helpers shared by the benchmark commands (bench/wasm-vs-native.mjs, bench/app-vs-native.mjs,
// bench/steps-cpu.mjs): options, instance sets, build commands, the preview server's port,
// Chromium, medians and tables.

import { spawnSync } from 'node:child_process';
import { readFileSync } from 'node:fs';
import { createServer as netServer } from 'node:net';
import { basename, dirname, join, resolve } from 'node:path';
import { fileURLToPath } from 'node:url';
import { chromium } from 'playwright-core';

export const ROOT = resolve(dirname(fileURLToPath(import.meta.url)), '..');

/** The native CLI the benchmarks compare against: $NONOBTUSE_CLI, else the release build. */
export function defaultCli() {
  return process.env.NONOBTUSE_CLI ?? resolve(ROOT, process.env.CARGO_TARGET_DIR ?? 'target', 'release/nonobtuse');
}

/** Options every page-against-CLI benchmark takes (see `parseOptions`). */
export const COMMON_OPTIONS = {
  '--set': ['set', 'path'],
  '--dir': ['dir', 'path'],
  '--cli': ['cli', 'path'],
  '--dist': ['dist', 'path'],
  '--no-build': ['build', false],
};

/**
 * Command-line options by table. `spec` maps an option to `[key, kind, min]`: kind 'text' (the
 * next argument), 'path' (the next argument, resolved against the working directory), 'int' or
 * 'num' (a number >= min, default 0), 'ints' (comma-separated integers >= min), or any other
 * value, which the bare flag stores (`false` for `--no-build`). Other arguments starting with
 * '-' are errors, the rest go to `files`; `usage(msg)` reports an error and exits.
 */
export function parseOptions(argv, defaults, spec, usage) {
  const o = { ...defaults, files: [] };
  const number = (name, v, int, min) => {
    const x = Number(v);
    if (v === '' || !Number.isFinite(x) || x < min || (int && !Number.isInteger(x))) {
      usage(`${name} needs ${int ? 'an integer' : 'a number'} >= ${min}, got ${JSON.stringify(v)}`);
    }
    return x;
  };
  for (let i = 0; i < argv.length; i++) {
    const a = argv[i];
    if (a === '-h' || a === '--help') usage();
    const s = spec[a];
    if (s === undefined) {
      if (a.startsWith('-')) usage(`unknown option ${a}`);
      o.files.push(a);
      continue;
    }
    const [key, kind, min = 0] = s;
    if (!['text', 'path', 'int', 'num', 'ints'].includes(kind)) {
      o[key] = kind;
      continue;
    }
    const v = argv[++i];
    if (v === undefined) usage(`${a} needs a value`);
    if (kind === 'text') o[key] = v;
    else if (kind === 'path') o[key] = resolve(v);
    else if (kind === 'ints') o[key] = v.split(',').map((x) => number(a, x.trim(), true, min));
    else o[key] = number(a, v, kind === 'int', min);
  }
  return o;
}

export function readSet(file, dir) {
  let text;
  try {
    text = readFileSync(file, 'utf8');
  } catch (e) {
    throw new Error(`cannot read set file ${file}: ${e.message}`);
  }
  return text.split('\n')
    .map((l) => l.split('#')[0].trim())
    .filter((l) => l !== '')
    .map((l) => (l.endsWith('.json') || l.includes('/') ? resolve(l) : join(dir, `${l}.instance.json`)));
}

export function loadInstance(path) {
  let json;
  try {
    json = readFileSync(path, 'utf8');
  } catch (e) {
    throw new Error(`cannot read instance ${path}: ${e.message}`);
  }
  let data;
  try {
    data = JSON.parse(json);
  } catch (e) {
    throw new Error(`${path}: not JSON: ${e.message}`);
  }
  const uid = typeof data.instance_uid === 'string' ? data.instance_uid : basename(path).replace(/\.instance\.json$/, '');
  const n = Array.isArray(data.points_x) ? data.points_x.length : Number(data.num_points);
  return { path, json, uid, n };
}

export function run(cmd, args) {
  console.error(`[bench] $ ${cmd} ${args.join(' ')}`);
  const r = spawnSync(cmd, args, { cwd: ROOT, stdio: 'inherit' });
  if (r.status !== 0) {
    console.error(`bench:wasm: \`${cmd} ${args.join(' ')}\` failed (exit ${r.status ?? r.signal})`);
    process.exit(1);
  }
}

export async function freePort() {
  return new Promise((res, rej) => {
    const s = netServer();
    s.unref();
    s.on('error', rej);
    s.listen(0, '127.0.0.1', () => {
      const { port } = s.address();
      s.close(() => res(port));
    });
  });
}

export function median(xs) {
  const v = xs.filter((x) => x !== null && Number.isFinite(x)).sort((a, b) => a - b);
  if (v.length === 0) return null;
  const m = v.length >> 1;
  return v.length % 2 ? v[m] : (v[m - 1] + v[m]) / 2;
}

export function geomean(xs) {
  const v = xs.filter((x) => x !== null && Number.isFinite(x) && x > 0);
  if (v.length === 0) return null;
  return Math.exp(v.reduce((s, x) => s + Math.log(x), 0) / v.length);
}

export const f0 = (x) => (x === null || x === undefined ? '-' : x.toFixed(0));
export const f1 = (x) => (x === null || x === undefined ? '-' : x.toFixed(1));
export const f2 = (x) => (x === null || x === undefined ? '-' : x.toFixed(2));

export function table(head, rows) {
  const w = head.map((h, i) => Math.max(h.length, ...rows.map((r) => String(r[i]).length)));
  const line = (r) => r.map((c, i) => (i < 1 ? String(c).padEnd(w[i]) : String(c).padStart(w[i]))).join('  ');
  console.log(line(head));
  for (const r of rows) console.log(line(r));
}

/** Serves the built app in `dist` on a free 127.0.0.1 port (vite preview): its base URL and a
 * close function. */
export async function servePreview(dist) {
  const { preview } = await import('vite');
  const port = await freePort();
  const server = await preview({
    configFile: join(ROOT, 'vite.config.ts'),
    root: join(ROOT, 'web'),
    logLevel: 'warn',
    build: { outDir: dist },
    preview: { port, strictPort: true, host: '127.0.0.1' },
  });
  return { port, url: `http://127.0.0.1:${port}/`, close: () => new Promise((r) => server.httpServer.close(() => r())) };
}

export async function launch() {
  return chromium.launch({
    executablePath: process.env.CHROMIUM_PATH ?? '/usr/bin/chromium',
    headless: true,
    args: ['--no-sandbox', '--disable-gpu', '--disable-dev-shm-usage', '--disable-quic', '--no-first-run',
      '--disable-background-networking', '--disable-component-update', '--disable-sync'],
  });
}

