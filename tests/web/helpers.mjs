// Shared pieces of the browser tests: a static server for build/web (loopback only), headless Chromium through
// playwright-core (/usr/bin/chromium; never a downloaded browser), and generated trials in the shape of the
// worker's 'loaded' reply.
import { before, after } from 'node:test';
import http from 'node:http';
import fs from 'node:fs';
import path from 'node:path';
import { fileURLToPath } from 'node:url';
import { chromium } from 'playwright-core';

export const root = path.resolve(path.dirname(fileURLToPath(import.meta.url)), '../..');
export const site = path.join(root, 'build/web');
export const shots = path.join(root, 'tests/web/screenshots');
export const sharedData = process.env.GAPFILL_DATA || path.resolve(root, '../shared/data');
export const chromiumPath = process.env.CHROMIUM || '/usr/bin/chromium';

const MIME = { '.html': 'text/html; charset=utf-8', '.js': 'text/javascript', '.mjs': 'text/javascript', '.css': 'text/css',
  '.wasm': 'application/wasm', '.json': 'application/json', '.c3d': 'application/octet-stream' };

// Serves `dir` on 127.0.0.1 (a free port). Returns {url, port, close(), hits: [paths]}.
export async function serve(dir = site) {
  const hits = [];
  const server = http.createServer((req, res) => {
    const u = new URL(req.url, 'http://x');
    hits.push(u.pathname);
    let p = path.join(dir, decodeURIComponent(u.pathname));
    if (!p.startsWith(dir)) { res.writeHead(403).end(); return; }
    if (fs.existsSync(p) && fs.statSync(p).isDirectory()) p = path.join(p, 'index.html');
    if (!fs.existsSync(p)) { res.writeHead(404).end('not found'); return; }
    res.writeHead(200, { 'content-type': MIME[path.extname(p)] || 'application/octet-stream', 'cache-control': 'no-store' });
    fs.createReadStream(p).pipe(res);
  });
  await new Promise((r) => server.listen(0, '127.0.0.1', r));
  const { port } = server.address();
  const sockets = new Set();
  server.on('connection', (s) => { sockets.add(s); s.on('close', () => sockets.delete(s)); });
  return {
    url: `http://127.0.0.1:${port}/`, port, hits,
    close: () => new Promise((r) => { for (const s of sockets) s.destroy(); server.close(() => r()); }),
  };
}

// The flags of shared/notes/toolchain.md §6 (software WebGL through SwiftShader, nothing that phones home).
export const chromiumArgs = ['--no-sandbox', '--disable-gpu', '--enable-unsafe-swiftshader', '--disable-quic', '--no-first-run',
  '--disable-background-networking', '--disable-component-update', '--disable-sync'];

export async function launch(extraArgs = []) {
  return chromium.launch({ executablePath: chromiumPath, headless: true, args: [...chromiumArgs, ...extraArgs] });
}

// A page that records console errors, page errors and every request.
/**
 * The static site (`serve()`) and one headless Chromium (`launch()`) for a test file, started before its tests
 * when `enabled` and closed after them. The tests read `env.server` and `env.browser`.
 */
export function siteAndBrowser(enabled = true) {
  const env = { server: null, browser: null };
  before(async () => {
    if (!enabled) return;
    env.server = await serve();
    env.browser = await launch();
  });
  after(async () => {
    await env.browser?.close();
    await env.server?.close();
  });
  return env;
}

export async function openPage(browser, url, { viewport = { width: 1440, height: 900 } } = {}) {
  const context = await browser.newContext({ viewport, acceptDownloads: true });
  const page = await context.newPage();
  const errors = [], requests = [], consoleErrors = [];
  page.on('pageerror', (e) => errors.push(String(e)));
  page.on('console', (m) => { if (m.type() === 'error') consoleErrors.push(m.text()); });
  context.on('request', (r) => requests.push(r.url()));   // the page's, its workers' and service worker's
  await page.goto(url);
  await page.waitForFunction(() => window.gapfill && window.gapfill.state.engine !== 'starting', null, { timeout: 30000 });
  return { context, page, errors, requests, consoleErrors };
}

// Opens the page and loads the demo trial with "Try a demo"; null, having skipped `t` and said why, when the
// build made no demo trial.
export async function openDemo(t, browser, url) {
  if (!fs.existsSync(path.join(site, 'demo.c3d'))) { t.skip('the demo trial is not built (build/native/bin/gapfill-synth missing when tools/build-web ran)'); return null; }
  const opened = await openPage(browser, url);
  await opened.page.click('#demo-button');
  await opened.page.waitForFunction(() => window.gapfill.state.summary && !window.gapfill.state.busy, null, { timeout: 60000 });
  return opened;
}

// True when the site was built with an engine (worker.js + module) that starts in the page.
export function engineBuilt() {
  return fs.existsSync(path.join(site, 'worker.js')) && fs.readdirSync(site).some((f) => /\.wasm$/.test(f) || /\.mjs$/.test(f));
}

// A generated trial as the worker's 'loaded' reply: `markers` markers on a body walking along X (Z up or Y up,
// mm, 100 Hz), with gaps at known places (every third marker, `gapsPerMarker` each). Its body (core's links, up
// axis and capture volume) says the up axis it was made with, the extent of its points and no links. Self-contained (no outer
// names), so the same function runs in Node and, as source text, inside the page.
export function syntheticLoaded({ markers = 40, frames = 600, up = 'z', gapsPerMarker = 1, seed = 1 } = {}) {
  let s = seed;
  const rand = () => { s = (s * 1103515245 + 12345) % 2147483648; return s / 2147483648; };
  const points = new Float32Array(frames * markers * 3);
  const states = new Uint8Array(frames * markers);
  const gaps = [];
  const body = [];
  for (let m = 0; m < markers; m++) body.push([(rand() - 0.5) * 400, (rand() - 0.5) * 300, 100 + rand() * 1600, rand() * 6.28]);
  for (let f = 0; f < frames; f++) {
    const t = f / 100;
    for (let m = 0; m < markers; m++) {
      const [bx, by, bz, ph] = body[m];
      const x = bx + 1200 * t - 1500 + 60 * Math.sin(2 * Math.PI * t + ph) * (bz < 900 ? 2 : 1);
      const y = by + 20 * Math.sin(Math.PI * t + ph);
      const z = bz + 25 * Math.abs(Math.sin(2 * Math.PI * t));
      const i = (f * markers + m) * 3;
      if (up === 'z') { points[i] = x; points[i + 1] = y; points[i + 2] = z; }
      else { points[i] = x; points[i + 1] = z; points[i + 2] = -y; }
    }
  }
  for (let m = 0; m < markers; m += 3) {
    for (let k = 0; k < gapsPerMarker; k++) {
      const slot = Math.floor((frames - 2) / gapsPerMarker);
      const len = Math.max(1, Math.min(slot - 2, 5 + Math.floor(rand() * 60)));
      const first = k * slot + 1 + Math.floor(rand() * Math.max(1, slot - len - 1));
      const last = first + len - 1;
      gaps.push({ marker: m, first, last });
      for (let f = first; f <= last; f++) {
        states[f * markers + m] = 1;
        const i = (f * markers + m) * 3;
        points[i] = points[i + 1] = points[i + 2] = NaN;
      }
    }
  }
  const labels = Array.from({ length: markers }, (_, m) => `M${String(m).padStart(3, '0')}`);
  const missing = gaps.reduce((n, g) => n + g.last - g.first + 1, 0);
  const low = [Infinity, Infinity, Infinity], high = [-Infinity, -Infinity, -Infinity];
  for (let i = 0; i < points.length; i++) {
    const v = points[i];
    if (Number.isNaN(v)) continue;
    low[i % 3] = Math.min(low[i % 3], v); high[i % 3] = Math.max(high[i % 3], v);
  }
  return {
    type: 'loaded', id: 1,
    summary: { name: 'generated.c3d', format: 'c3d', variant: 'generated in the test', markers: labels, fileLabels: labels,
      otherPoints: [], frames, firstFrame: 1, rate: 100, units: 'mm', analogChannels: 0, analogRate: 0,
      missingFraction: missing / (frames * markers), notes: [] },
    points, states, gaps,
    body: { bones: new Uint32Array(0), lengths: new Float32Array(0), tolerances: new Float32Array(0), unlinked: [],
      components: 0, upAxis: up, low, high },
  };
}

// Generates the trial inside the page (no copy of big arrays through the test channel) and shows it through the
// page's test hook. Returns the reply's gaps and summary.
export async function showGenerated(page, options = {}) {
  return page.evaluate(`(() => {
    const r = (${syntheticLoaded.toString()})(${JSON.stringify(options)});
    window.gapfill.showLoaded(r);
    return { gaps: r.gaps, summary: r.summary };
  })()`);
}

export function shot(page, name) {
  fs.mkdirSync(shots, { recursive: true });
  return page.screenshot({ path: path.join(shots, `${name}.png`) });
}

// Drops files on the page as a person would (a drop event with a DataTransfer holding File objects).
// files: [{name, bytes: Buffer|Uint8Array}]
export async function dropFiles(page, files) {
  const payload = files.map((f) => ({ name: f.name, b64: Buffer.from(f.bytes).toString('base64') }));
  const dt = await page.evaluateHandle((list) => {
    const d = new DataTransfer();
    for (const { name, b64 } of list) {
      const bin = atob(b64);
      const u = new Uint8Array(bin.length);
      for (let i = 0; i < bin.length; i++) u[i] = bin.charCodeAt(i);
      d.items.add(new File([u], name));
    }
    return d;
  }, payload);
  await page.dispatchEvent('body', 'dragenter', { dataTransfer: dt });
  await page.dispatchEvent('body', 'drop', { dataTransfer: dt });
}

// Waits until the page is idle again (no load, fill, export or validation running).
export function idle(page, timeout = 120000) {
  return page.waitForFunction(() => !window.gapfill.state.busy, null, { timeout });
}

// Every request must stay in the page's origin (or be a blob:/data: URL the page made itself).
export function foreignRequests(requests, origin) {
  return requests.filter((u) => !(u.startsWith(origin) || u.startsWith('blob:') || u.startsWith('data:')));
}
