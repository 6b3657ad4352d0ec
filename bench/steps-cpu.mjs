#!/usr/bin/env node
// Benchmark: CPU seconds of the same deterministic work in wasm and natively. A benchmark, not a
// test: it prints a table and asserts nothing.
//
//   node bench/steps-cpu.mjs [--steps N] [--seed S] [--reps R] [--wasm DIR] [--cli PATH] [INSTANCE.json | UID ...]
//
// Per instance and rep, alternating: the wasm module (web/src/wasm, built by scripts/build-wasm.sh)
// runs `Solver.stepUnits` in this Node process until N steps (V8, as in the browser's worker, but
// without the page around it), and `nonobtuse solve --steps N --seed S` runs natively. Both count
// CPU time (wasm: process.cpuUsage around the steps; native: the child's user+sys from
// /proc/self/stat, Linux only), so a loaded machine changes the figures far less than wall-clock
// runs do. The Steiner counts must match: the search is deterministic across targets, so a
// difference means the two builds are not the same code.
//
// Defaults: 4000 steps, seed 1, 3 reps, the instances point-set_150_982c9ab3,
// ortho_80_06ee55d4 and simple-polygon-exterior-20_100_512f0fc4 from ../shared/instances/challenge.

import { spawnSync } from 'node:child_process';
import { existsSync, mkdtempSync, readFileSync, rmSync } from 'node:fs';
import os from 'node:os';
import { join, resolve } from 'node:path';
import { ROOT, defaultCli, f2, loadInstance, median, parseOptions, table } from './common.mjs';

function usage(msg) {
  if (msg) console.error(`steps-cpu: ${msg}`);
  console.error('usage: node bench/steps-cpu.mjs [--steps N] [--seed S] [--reps R] [--wasm DIR] [--cli PATH] [FILE|UID ...]');
  process.exit(2);
}

const o = parseOptions(process.argv.slice(2), { steps: 4000, seed: 1, reps: 3, wasm: join(ROOT, 'web/src/wasm'), cli: defaultCli() }, {
  '--steps': ['steps', 'int', 1],
  '--seed': ['seed', 'int', 1],
  '--reps': ['reps', 'int', 1],
  '--wasm': ['wasm', 'path'],
  '--cli': ['cli', 'path'],
}, usage);
if (o.files.length === 0) o.files = ['point-set_150_982c9ab3', 'ortho_80_06ee55d4', 'simple-polygon-exterior-20_100_512f0fc4'];
const dir = join(ROOT, '../shared/instances/challenge');
let instances;
try {
  instances = o.files.map((f) => loadInstance(f.endsWith('.json') || f.includes('/') ? resolve(f) : join(dir, `${f}.instance.json`)));
} catch (e) {
  usage(e.message);
}
if (!existsSync(o.cli)) usage(`native CLI not found at ${o.cli} (cargo build --release -p nonobtuse-cli, or --cli PATH)`);
const glue = join(o.wasm, 'nonobtuse_wasm.js');
if (!existsSync(glue)) usage(`${glue} is missing: run scripts/build-wasm.sh (or pass --wasm DIR)`);

const wasm = await import(glue);
wasm.initSync({ module: readFileSync(join(o.wasm, 'nonobtuse_wasm_bg.wasm')) });

function wasmRun(inst, steps = o.steps) {
  const solver = new wasm.Solver(inst.json, { seed: o.seed, maxSteps: steps });
  const start = process.cpuUsage();
  let p;
  do p = solver.stepUnits(200); while (!p.done);
  const used = process.cpuUsage(start);
  solver.free();
  return { cpu: (used.user + used.system) / 1e6, steps: p.steps, steiner: p.steiner };
}

function nativeRun(inst) {
  const out = mkdtempSync(join(os.tmpdir(), 'steps-cpu-'));
  try {
    const cpu0 = childrenCpu();
    const r = spawnSync(o.cli, ['solve', inst.path, '-o', out, '--steps', String(o.steps), '--seed', String(o.seed)], { encoding: 'utf8' });
    if (r.status !== 0 && r.status !== 3) throw new Error(`native run of ${inst.uid} failed (exit ${r.status ?? r.signal}): ${r.stderr}`);
    const sol = JSON.parse(readFileSync(join(out, `${inst.uid}.solution.json`), 'utf8'));
    return { cpu: childrenCpu() - cpu0, steps: sol.meta?.steps ?? null, steiner: sol.steiner_points_x.length };
  } finally {
    rmSync(out, { recursive: true, force: true });
  }
}

/** CPU seconds (user + sys) of this process's children that have been waited for: fields
 * cutime and cstime of /proc/self/stat, in clock ticks (100 per second on Linux). */
function childrenCpu() {
  const stat = readFileSync('/proc/self/stat', 'utf8');
  const fields = stat.slice(stat.lastIndexOf(')') + 2).split(' ');
  return (Number(fields[13]) + Number(fields[14])) / 100;
}

console.log('# nonobtuse steps-cpu — CPU seconds of the same deterministic steps, wasm (Node, V8) vs native');
console.log(`# ${new Date().toISOString()}  ${os.cpus().length} core(s); load average ${os.loadavg().map((x) => x.toFixed(2)).join(' ')}`);
console.log(`# ${o.steps} steps, seed ${o.seed}, ${o.reps} rep(s); wasm ${o.wasm}; native ${o.cli}`);
console.log('');
// One short untimed run so that V8 has optimised the module's hot code (native is compiled ahead).
wasmRun(instances[0], Math.min(o.steps, 1000));
const rows = [];
const ratios = [];
for (const inst of instances) {
  const nat = [];
  const wa = [];
  for (let rep = 0; rep < o.reps; rep++) {
    wa.push(wasmRun(inst));
    nat.push(nativeRun(inst));
    console.error(`[steps-cpu] ${inst.uid} rep ${rep + 1}: wasm ${wa.at(-1).cpu.toFixed(2)} s, native ${nat.at(-1).cpu.toFixed(2)} s`);
  }
  const [w, n] = [median(wa.map((x) => x.cpu)), median(nat.map((x) => x.cpu))];
  ratios.push(n / w);
  const same = wa.every((x) => x.steiner === nat[0].steiner) && nat.every((x) => x.steiner === nat[0].steiner);
  rows.push([inst.uid, inst.n, String(o.steps), f2(n), f2(w), f2(n / w), String(nat[0].steiner), String(wa[0].steiner), same ? 'same' : 'DIFFERENT']);
}
table(['instance', 'n', 'steps', 'native_cpu_s', 'wasm_cpu_s', 'wasm_speed', 'native_steiner', 'wasm_steiner', 'result'], rows);
console.log('');
console.log('wasm_speed: native CPU / wasm CPU for the same steps (1.00 = native speed); medians over the reps');
console.log(`median wasm_speed ${f2(median(ratios))}`);
