#!/usr/bin/env node
// The WASM speed benchmark, one command that prints everything:
//   node tools/bench-wasm.mjs [--trial FILE] [--runs N] [--no-browser]
// On the paper's heaviest configuration (14 markers missing in two 600-frame gaps; the knock-out of
// docs/results.md, made by the native `gapfill knockout --seed 3` so native and WASM fill the same file):
//   native    `gapfill fill` of that file, N runs (the fill's own time from --report, and the process's wall time)
//   WASM      the browser module (build/wasm/dist) in Node: first fill of a fresh instance, then N warm fills
//   threads   the worker protocol on worker_threads: one worker filling, and two workers (wasm/split_fill.js: the
//             passes and their parts shared out between them, then the fusion), first and warm
//   size      gapfill_core.wasm raw and gzip -9; load time (import + instantiate) in fresh Node processes, and in
//             headless Chromium (module worker, from new Worker to 'ready') when playwright-core and chromium exist
// Every figure is printed with the load average (os.loadavg) measured beside it. Needs build/native (the CLI) and
// the wasm preset built. Targets: WASM ≤ 1.6 × native; two workers ≥ 1.6 × faster than one.
import { execFileSync, spawnSync } from 'node:child_process';
import fs from 'node:fs';
import os from 'node:os';
import path from 'node:path';
import { fileURLToPath, pathToFileURL } from 'node:url';
import { performance } from 'node:perf_hooks';

import { splitFill, startNodeWorker } from '../wasm/node_worker.mjs';

const repo = path.resolve(path.dirname(fileURLToPath(import.meta.url)), '..');
const args = process.argv.slice(2);
const arg = (name, fallback) => { const i = args.indexOf(name); return i >= 0 ? args[i + 1] : fallback; };
const trialPath = path.resolve(arg('--trial', path.join(repo, '../shared/data/fullbody/hdm05_mm_01-02_03.c3d')));
const runs = Number(arg('--runs', 5));
const cli = process.env.GAPFILL_NATIVE_CLI || path.join(repo, 'build/native/bin/gapfill');
const dist = process.env.GAPFILL_WASM_DIST || path.join(repo, 'build/wasm/dist');
for (const [what, p] of [['the trial', trialPath], ['the native CLI (build the native preset)', cli],
                         ['the WASM module (build the wasm preset)', path.join(dist, 'gapfill_core.wasm')]]) {
  if (!fs.existsSync(p)) { console.error(`bench-wasm: ${what} is missing: ${p}`); process.exit(2); }
}

const load = () => os.loadavg().map((x) => x.toFixed(2)).join(' ');
const median = (v) => { const s = [...v].sort((a, b) => a - b); const h = s.length >> 1; return s.length % 2 ? s[h] : (s[h - 1] + s[h]) / 2; };
const ms = (x) => `${x.toFixed(1)} ms`;
const line = (label, value, extra = '') => console.log(`${label.padEnd(50)} ${value.padStart(11)}   load ${load()}${extra ? `   ${extra}` : ''}`);
const series = (label, values) => line(label, ms(median(values)), `(median of ${values.length}: ${values.map((v) => v.toFixed(0)).join(', ')})`);

console.log(`bench-wasm: ${os.cpus().length} cores (${os.cpus()[0]?.model ?? '?'}), node ${process.version}, load average ${load()}`);

// --- the input: the knock-out of docs/results.md ----------------------------------------------------------------
const work = fs.mkdtempSync(path.join(os.tmpdir(), 'gapfill-bench-wasm-'));
process.on('exit', () => fs.rmSync(work, { recursive: true, force: true }));
const input = path.join(work, 'knocked-out.c3d');
execFileSync(cli, ['knockout', trialPath, '-o', input, '--length', '600', '--markers', '14', '--where', 'middle',
                   '--seed', '3', '--mask', path.join(work, 'mask.json')], { stdio: 'ignore' });
const bytes = fs.readFileSync(input);
console.log(`input: ${path.basename(trialPath)} knocked out (600 frames × 14 markers × 2 gaps, seed 3), ${bytes.length} bytes`);

// --- native --------------------------------------------------------------------------------------------------
const nativeFill = [], nativeWall = [];
for (let i = 0; i < runs; i++) {
  const report = path.join(work, 'report.json');
  const t0 = performance.now();
  execFileSync(cli, ['fill', input, '-o', path.join(work, 'filled.c3d'), '--report', report], { stdio: 'ignore' });
  nativeWall.push(performance.now() - t0);
  nativeFill.push(1000 * JSON.parse(fs.readFileSync(report, 'utf8')).seconds);
}
series('native: gapfill fill, the fill (report)', nativeFill);
coreSpeeds('before');
series('native: gapfill fill, whole process', nativeWall);
const native = median(nativeFill);

// --- WASM in this process: first fill of a fresh instance, then warm fills -----------------------------------
const t0 = performance.now();
const { default: createGapfillCore } = await import(pathToFileURL(path.join(dist, 'gapfill_core.mjs')).href);
const core = await createGapfillCore({ wasmBinary: fs.readFileSync(path.join(dist, 'gapfill_core.wasm')) });
const instantiateMs = performance.now() - t0;
const loaded = core.load(new Uint8Array(bytes), 'knocked-out.c3d', false);
if (loaded.error) throw new Error(loaded.error.message);
function options0() { return { method: 'gomes2021' }; }
const timeFill = () => {
  const t = performance.now();
  const r = core.fill({ method: 'gomes2021' }, false, null, true);
  if (r.error) throw new Error(r.error.message);
  return { wall: performance.now() - t, fill: 1000 * r.report.seconds, r };
};
const first = timeFill();
line('WASM (Node): first fill of a fresh instance', ms(first.fill), `(call ${ms(first.wall)})`);
const warm = [];
for (let i = 0; i < runs; i++) warm.push(timeFill().fill);
series('WASM (Node): warm fill', warm);
const wasm = median(warm);

// CPU time (this process: the main thread plus V8's helpers) of a whole fill and of its parts, which a loaded
// machine inflates far less than wall time: the two-worker fill's best case on two idle cores is the slower pass
// plus the fusion.
const cpu = (f) => { const c = process.cpuUsage(); const r = f(); const d = process.cpuUsage(c); if (r.error) throw new Error(r.error.message); return { ms: (d.user + d.system) / 1000, r }; };
const cpuParts = { whole: [], forward: [], backward: [], fuse: [] };
for (let i = 0; i < runs; i++) {
  cpuParts.whole.push(cpu(() => core.fill(options0(), false, null, false)).ms);
  const f = cpu(() => core.fillPass(options0(), 'forward', null, null));
  const bw = cpu(() => core.fillPass(options0(), 'backward', null, null));
  cpuParts.forward.push(f.ms);
  cpuParts.backward.push(bw.ms);
  cpuParts.fuse.push(cpu(() => core.fuse(options0(), [f.r, bw.r], null, false)).ms);
}
for (const k of Object.keys(cpuParts)) series(`WASM (Node) CPU time: ${k === 'whole' ? 'whole fill' : k === 'fuse' ? 'fuse' : `${k} pass alone`}`, cpuParts[k]);
const cpuIdeal = median(cpuParts.whole) / (Math.max(median(cpuParts.forward), median(cpuParts.backward)) + median(cpuParts.fuse));

// --- worker threads: one worker, then two workers (one pass each) ----------------------------------------------
const options = { method: 'gomes2021' };
const [a, b] = await Promise.all([startNodeWorker(dist), startNodeWorker(dist)]);
for (const w of [a, b]) {
  const r = await w.request({ type: 'load', name: 'knocked-out.c3d', bytes: bytes.slice().buffer });
  if (r.type !== 'loaded') throw new Error(r.message);
}
const timed = async (f) => { const t = performance.now(); const r = await f(); if (r.type !== 'filled') throw new Error(r.message); return { ms: performance.now() - t, r }; };
const oneThread = (w = b) => timed(() => w.request({ type: 'fill', options, float64: true }));
const twoThreads = () => timed(() => splitFill([a, b], options, { float64: true }));
const firstTwo = await twoThreads();  // both instances' first fill work (each ran one pass)
const firstOne = await oneThread();
line('threads: two workers, first fill', ms(firstTwo.ms));
line('threads: one worker, second fill of its instance', ms(firstOne.ms));
// One worker is timed in each thread (the OS keeps a busy thread on its core, and the cores of a virtual machine
// need not be equally fast); the faster thread's median is the one-worker figure, so a slow core cannot flatter
// the two-worker ratio.
const oneA = [], oneB = [], two = [], busiest = [];
let schedule = null;
for (let i = 0; i < runs; i++) {
  oneA.push((await oneThread(a)).ms);
  oneB.push((await oneThread(b)).ms);
  const t2 = await twoThreads();
  two.push(t2.ms);
  schedule = t2.r.split;
  busiest.push(1000 * Math.max(...schedule.engines.map((e) => e.seconds)));
}
series('threads: one worker (thread 1), warm fill (request → reply)', oneA);
series('threads: one worker (thread 2), warm fill (request → reply)', oneB);
const one = median(oneA) <= median(oneB) ? oneA : oneB;
series('threads: two workers, warm fill (request → reply)', two);
console.log(`split: ${schedule.jobs} jobs (the two passes × their parts); last run: ` +
            schedule.engines.map((e, k) => `worker ${k + 1} ${e.jobs} jobs, ${(1000 * e.seconds).toFixed(1)} ms, ${e.iterations} iterations`).join('; '));
series('split: the busier worker\'s jobs (their own clocks)', busiest);
// The parts of a two-worker fill, run one after the other in one worker (their own clocks, so a loaded machine
// stretches them less than the end-to-end times): the best two free cores could do is the slower pass plus the
// fusion, against one worker's whole fill.
const parts = { forward: [], backward: [], fuse: [] };
for (let i = 0; i < runs; i++) {
  const f = await a.request({ type: 'fillPass', options, direction: 'forward' });
  const bw = await a.request({ type: 'fillPass', options, direction: 'backward' });
  if (i === 0) {
    console.log(`passes: forward ${f.samples.length} samples (${f.samples.byteLength + f.xyz.byteLength} bytes), ${f.problems} frame problems, ${f.iterations} solver iterations; ` +
                `backward ${bw.samples.length} samples, ${bw.problems} problems, ${bw.iterations} iterations`);
  }
  const t = performance.now();
  const fused = await a.request({ type: 'fuse', options, forward: f, backward: bw }, { transfer: [f.samples.buffer, f.xyz.buffer, bw.samples.buffer, bw.xyz.buffer] });
  parts.fuse.push(performance.now() - t);
  if (fused.type !== 'filled') throw new Error(fused.message);
  parts.forward.push(1000 * f.seconds);
  parts.backward.push(1000 * bw.seconds);
}
series('parts: forward pass alone (its clock)', parts.forward);
series('parts: backward pass alone (its clock)', parts.backward);
series('parts: fuse (request → reply)', parts.fuse);
const ideal = median(one) / (Math.max(median(parts.forward), median(parts.backward)) + median(parts.fuse));
const same = Buffer.compare(Buffer.from(firstTwo.r.points64.buffer), Buffer.from(first.r.points64.buffer)) === 0 &&
             Buffer.compare(Buffer.from(firstOne.r.points64.buffer), Buffer.from(first.r.points64.buffer)) === 0;
console.log(`two-worker fill identical to the one-worker fill (every coordinate bit): ${same ? 'yes' : 'NO'}`);
await Promise.all([a.terminate(), b.terminate()]);

// --- size and load time -------------------------------------------------------------------------------------
const wasmFile = path.join(dist, 'gapfill_core.wasm');
const raw = fs.statSync(wasmFile).size;
const gz = Number(execFileSync('sh', ['-c', `gzip -9c '${wasmFile}' | wc -c`]).toString().trim());
const mjs = fs.statSync(path.join(dist, 'gapfill_core.mjs')).size;
console.log(`size: gapfill_core.wasm ${raw} bytes, gzip -9 ${gz} bytes; gapfill_core.mjs ${mjs} bytes`);
const loadScript = `const t0 = performance.now();
const { default: c } = await import(${JSON.stringify(pathToFileURL(path.join(dist, 'gapfill_core.mjs')).href)});
const bin = (await import('node:fs')).readFileSync(${JSON.stringify(wasmFile)});
const core = await c({ wasmBinary: bin });
core.version();
console.log(performance.now() - t0);`;
const nodeLoads = [];
for (let i = 0; i < 3; i++) {
  const r = spawnSync(process.execPath, ['--input-type=module', '-e', loadScript], { encoding: 'utf8' });
  nodeLoads.push(Number(r.stdout.trim()));
}
series('load: import + instantiate, fresh Node process', nodeLoads);
line('load: the same in this process (first)', ms(instantiateMs));

if (!args.includes('--no-browser')) await browserLoad();

// --- the verdict ---------------------------------------------------------------------------------------------
const ratio = wasm / native, speedup = median(one) / median(two);
console.log('');
console.log(`WASM warm / native:            ${ratio.toFixed(2)} ×  (target ≤ 1.6)  ${ratio <= 1.6 ? 'met' : 'MISSED'}`);
console.log(`WASM first / native:           ${(first.fill / native).toFixed(2)} ×`);
console.log(`one worker / two workers:      ${speedup.toFixed(2)} ×  (target ≥ 1.6)  ${speedup >= 1.6 ? 'met' : 'MISSED'}  (one worker: the faster thread's median)`);
console.log(`two workers / native:          ${(median(two) / native).toFixed(2)} ×`);
console.log(`one worker / (slower pass + fuse): ${ideal.toFixed(2)} × wall, ${cpuIdeal.toFixed(2)} × CPU time  (the best two whole passes could give)`);
console.log(`one worker / (busier worker's jobs + fuse): ${(median(one) / (median(busiest) + median(parts.fuse))).toFixed(2)} ×  (the best this split could give)`);
coreSpeeds('after');
console.log(`load average at the end: ${load()}`);

// What the machine's cores give (a virtual machine's cores need not be equal, nor stay so): the native fill pinned
// to each core alone, then on both at once (taskset, 3 runs each, medians). "Capacity" is the throughput of the two
// at once over the faster core's alone: the most two workers could be faster than one at that moment.
function coreSpeeds(when) {
  if (spawnSync('taskset', ['--version']).error) { console.log('cores: taskset not found, not compared'); return; }
  const fill = (c, tag) => ['-c', String(c), cli, 'fill', input, '-o', path.join(work, `filled-core${tag}.c3d`), '--report', path.join(work, `report-core${tag}.json`)];
  const seconds = (tag) => JSON.parse(fs.readFileSync(path.join(work, `report-core${tag}.json`), 'utf8')).seconds * 1000;
  const cores = os.cpus().length;
  const alone = [];
  for (let c = 0; c < cores; c++) {
    const t = [];
    for (let i = 0; i < 3; i++) { execFileSync('taskset', fill(c, c), { stdio: 'ignore' }); t.push(seconds(c)); }
    alone.push(median(t));
  }
  const together = Array.from({ length: cores }, () => []);
  for (let i = 0; i < 3; i++) {
    const script = Array.from({ length: cores }, (_, c) => `taskset ${fill(c, c).map((x) => `'${x}'`).join(' ')} >/dev/null 2>&1 &`).join(' ') + ' wait';
    execFileSync('sh', ['-c', script]);
    for (let c = 0; c < cores; c++) together[c].push(seconds(c));
  }
  const both = together.map(median);
  const capacity = both.reduce((a, t) => a + 1 / t, 0) * Math.min(...alone);
  line(`cores ${when}: native fill pinned, alone / all at once`, `${capacity.toFixed(2)} ×`,
       `capacity; ${alone.map((t, c) => `cpu${c} ${t.toFixed(0)} / ${both[c].toFixed(0)} ms`).join(', ')}`);
}

// Chromium: a module worker (worker.js + gapfill_core.mjs/.wasm streamed over HTTP) from new Worker to 'ready'.
async function browserLoad() {
  let helpers;
  try {
    helpers = await import('../tests/web/helpers.mjs');
  } catch (e) {
    console.log(`load in Chromium: skipped (${e.message.split('\n')[0]})`);
    return;
  }
  if (!fs.existsSync(helpers.chromiumPath)) { console.log(`load in Chromium: skipped (${helpers.chromiumPath} missing)`); return; }
  const server = await helpers.serve(dist);
  const browser = await helpers.launch();
  try {
    const times = [];
    for (let i = 0; i < 3; i++) {
      const context = await browser.newContext();
      const page = await context.newPage();
      await page.goto(`${server.url}blank`);  // a 404 page: same origin as the worker, no other script running
      times.push(await page.evaluate(() => new Promise((resolve, reject) => {
        const t = performance.now();
        const w = new Worker('./worker.js', { type: 'module' });
        w.onmessage = (e) => { if (e.data.type === 'ready') { resolve(performance.now() - t); w.terminate(); } };
        w.onerror = (e) => reject(new Error(e.message || 'worker error'));
        w.postMessage({ type: 'init', id: 1 });
      })));
      await context.close();
    }
    series('load: Chromium module worker, new → ready', times);
  } finally {
    await browser.close();
    await server.close();
  }
}
