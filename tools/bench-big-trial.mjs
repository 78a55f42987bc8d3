#!/usr/bin/env node
// A big trial in the page: loads FILE through the page's file picker, fills it with each method, plays
// it, and reports wall time and memory for each phase. Not a test (no asserts on time); run it on a quiet machine
// under `nice -n 19` and write the figures, with `uptime`, into docs/results.md (Robustness).
//
//   node tools/bench-big-trial.mjs FILE [--methods linear,gomes2021] [--play-seconds 5] [--json OUT]
//   e.g. FILE from: build/native/bin/gapfill-synth --frames 216000 --markers 100 --gaps -o /tmp/big/walk.c3d
//
// Memory, sampled every 250 ms from /proc (the page and its dedicated worker share one renderer process):
//   renderer RSS     VmRSS of each renderer process of this Chromium (found as descendants of the browser that
//                    this script launched), and its VmHWM (the kernel's peak RSS) at the end;
//   worker heap      the worker's WebAssembly memory in bytes after each phase (self.gapfillHeapBytes() of
//                    wasm/worker.js; the memory only grows, so it is the peak), and the resident bytes of V8's
//                    large anonymous reservations (the sandbox holding wasm memory and array buffers) sampled;
//   page JS heap     JSHeapUsedSize of the page's isolate (CDP Performance.getMetrics).
// Needs build/web with the engine (tools/build-web after the wasm preset) and /usr/bin/chromium.
import fs from 'node:fs';
import path from 'node:path';
import { serve, launch, openPage } from '../tests/web/helpers.mjs';

const args = process.argv.slice(2);
const file = args.find((a, i) => !a.startsWith('--') && !(i > 0 && args[i - 1].startsWith('--')));
const opt = (name, dflt) => { const i = args.indexOf(`--${name}`); return i >= 0 ? args[i + 1] : dflt; };
if (!file || !fs.existsSync(file)) {
  console.error('usage: node tools/bench-big-trial.mjs FILE [--methods linear,gomes2021] [--play-seconds 5] [--json OUT]');
  process.exit(2);
}
const methods = opt('methods', 'linear,gomes2021').split(',').filter(Boolean);
const playSeconds = Number(opt('play-seconds', '5'));
const MiB = 1024 * 1024;

// --- /proc ------------------------------------------------------------------------------------------------------
function readProc(pid, what) { try { return fs.readFileSync(`/proc/${pid}/${what}`, 'utf8'); } catch { return ''; } }
function children() {
  const kids = new Map();
  for (const d of fs.readdirSync('/proc')) {
    if (!/^\d+$/.test(d)) continue;
    const stat = readProc(d, 'stat');
    const ppid = Number(stat.slice(stat.lastIndexOf(')') + 2).split(' ')[1]);
    if (!kids.has(ppid)) kids.set(ppid, []);
    kids.get(ppid).push(Number(d));
  }
  return kids;
}
// The renderer processes descending from this script (node → chromium → zygote → renderers).
function renderers() {
  const kids = children();
  const out = [];
  const walk = (pid) => {
    for (const c of kids.get(pid) || []) {
      if (readProc(c, 'cmdline').includes('--type=renderer')) out.push(c);
      walk(c);
    }
  };
  walk(process.pid);
  return out;
}
const statusKb = (pid, key) => { const m = new RegExp(`^${key}:\\s+(\\d+) kB`, 'm').exec(readProc(pid, 'status')); return m ? Number(m[1]) * 1024 : 0; };
// Resident bytes of runs of adjacent anonymous mappings spanning at least 6 GiB (V8's reservations for wasm memory
// and, with its sandbox, array buffers; the JS heap's 4 GiB pointer-compression cage is not counted).
function wasmResident(pid) {
  const maps = [];
  for (const line of readProc(pid, 'smaps').split('\n')) {
    let m;
    if ((m = /^([0-9a-f]+)-([0-9a-f]+) \S+ \S+ \S+ (\d+)\s*(.*)$/.exec(line))) {
      maps.push({ start: BigInt(`0x${m[1]}`), end: BigInt(`0x${m[2]}`), anonymous: m[3] === '0' && !m[4], rss: 0 });
    } else if ((m = /^Rss:\s+(\d+) kB/.exec(line)) && maps.length) maps[maps.length - 1].rss = Number(m[1]) * 1024;
  }
  let total = 0;
  for (let i = 0; i < maps.length;) {
    let j = i, rss = 0;
    while (j < maps.length && maps[j].anonymous && (j === i || maps[j].start === maps[j - 1].end)) rss += maps[j++].rss;
    if (j > i && maps[j - 1].end - maps[i].start >= 6n * 1024n ** 3n) total += rss;
    i = Math.max(j, i + 1);
  }
  return total;
}

// --- the run ------------------------------------------------------------------------------------------------------
const server = await serve();
const browser = await launch();
const { page, context, errors } = await openPage(browser, `${server.url}index.html`);
if (await page.evaluate(() => window.gapfill.state.engine) !== 'ready') throw new Error('the engine did not start');
const cdp = await context.newCDPSession(page);
await cdp.send('Performance.enable');

let phase = 'idle';
const peaks = {};  // phase → {rss, wasm, jsHeap}
async function sample() {
  const pids = renderers();
  const rss = pids.reduce((n, p) => n + statusKb(p, 'VmRSS'), 0);
  const wasm = pids.reduce((n, p) => n + wasmResident(p), 0);
  let jsHeap = 0;
  try { jsHeap = (await cdp.send('Performance.getMetrics')).metrics.find((m) => m.name === 'JSHeapUsedSize').value; } catch { /* busy */ }
  const p = (peaks[phase] ??= { rss: 0, wasm: 0, jsHeap: 0 });
  p.rss = Math.max(p.rss, rss); p.wasm = Math.max(p.wasm, wasm); p.jsHeap = Math.max(p.jsHeap, jsHeap);
}
let sampling = true;
const sampler = (async () => { while (sampling) { await sample(); await new Promise((r) => setTimeout(r, 250)); } })();

const state = () => page.evaluate(() => {
  const s = window.gapfill.state;
  return { busy: s.busy, frames: s.frames, markers: s.markers, gaps: s.gaps.length, filled: s.filled, frame: s.frame,
    file: s.files[0] && { status: s.files[0].status, error: s.files[0].error },
    errors: s.messages.filter((m) => m.level === 'error').map((m) => m.text) };
});
const waitIdle = () => page.waitForFunction(() => !window.gapfill.state.busy, null, { timeout: 3600e3, polling: 500 });
const results = { file: path.basename(file), bytes: fs.statSync(file).size, phases: [] };

async function timed(name, start, done) {
  phase = name;
  await sample();
  const t0 = performance.now();
  await start();
  await done();
  const seconds = (performance.now() - t0) / 1000;
  await sample();
  const s = await state();
  const worker = page.workers()[0];
  s.workerHeapMiB = worker ? Math.round((await worker.evaluate(() => self.gapfillHeapBytes?.() ?? 0)) / MiB) : null;
  results.phases.push({ phase: name, seconds: Number(seconds.toFixed(2)), state: s });
  console.log(`${name}: ${seconds.toFixed(1)} s`, JSON.stringify(s));
  return s;
}

const loaded = await timed('load', () => page.setInputFiles('#file-input', file), async () => {
  await page.waitForFunction(() => window.gapfill.state.files.length && window.gapfill.state.files[0].status !== 'not loaded', null, { timeout: 3600e3, polling: 500 });
  await waitIdle();
});
if (loaded.file.status === 'error') console.log('load failed:', loaded.file.error);
else {
  for (const method of methods) {
    await page.selectOption('#method', method);
    await timed(`fill ${method}`, () => page.click('#fill-button'), waitIdle);
  }
  await timed(`play ${playSeconds} s`, async () => {
    await page.evaluate(() => { window.gapfill.state.frame = 0; });
    await page.click('#play');
  }, async () => {
    const f0 = (await state()).frame;
    await new Promise((r) => setTimeout(r, playSeconds * 1000));
    const f1 = (await state()).frame;
    await page.click('#play');
    results.playedFrames = f1 - f0;
  });
}
sampling = false;
await sampler;
results.peakRendererHwm = renderers().reduce((n, p) => n + statusKb(p, 'VmHWM'), 0);
results.peaks = Object.fromEntries(Object.entries(peaks).map(([k, v]) => [k, { rendererRssMiB: Math.round(v.rss / MiB),
  largeReservationsResidentMiB: Math.round(v.wasm / MiB), pageJsHeapMiB: Math.round(v.jsHeap / MiB) }]));
results.peakRendererHwmMiB = Math.round(results.peakRendererHwm / MiB);
results.pageErrors = errors;
console.log(JSON.stringify(results, null, 2));
const out = opt('json', null);
if (out) fs.writeFileSync(out, JSON.stringify(results, null, 2));
await context.close();
await browser.close();
await server.close();
