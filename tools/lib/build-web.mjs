#!/usr/bin/env node
// Assembles the page into build/web/:
//   index.html + ES modules + styles (import map to vendor/three), worker.js + protocol.js + split_fill.js (the
//   bridge imports it) + the engine module
//   (from wasm/ and build/wasm/), demo.c3d (made by gapfill-synth when it is built), sw.js (cache-first service
//   worker for the served site), lesson.html (the guided lesson of web/lesson/ as a page of its own; its modules
//   go to lesson/), and gapfill-offline.html: one self-contained file (page, three.js, worker and
//   WebAssembly inlined; the worker starts from a Blob URL) that works when opened from file://.
// Each page carries a Content-Security-Policy that forbids connections beyond its own origin (served) or any
// connection at all (offline); the inline scripts are allowed by their SHA-256 hashes only.
//
// Environment: GAPFILL_WASM_SRC (folder with worker.js and protocol.js; default wasm/), GAPFILL_WASM_BUILD (the
// wasm preset's output; default build/wasm/), GAPFILL_SYNTH (the generator; default build/native/bin/gapfill-synth).
import { createHash } from 'node:crypto';
import { execFileSync } from 'node:child_process';
import fs from 'node:fs';
import path from 'node:path';
import { fileURLToPath } from 'node:url';

const root = path.resolve(path.dirname(fileURLToPath(import.meta.url)), '../..');
const out = path.join(root, 'build/web');
const web = path.join(root, 'web');
const wasmSrc = path.resolve(root, process.env.GAPFILL_WASM_SRC || 'wasm');
const wasmBuild = path.resolve(root, process.env.GAPFILL_WASM_BUILD || 'build/wasm');
const synth = path.resolve(root, process.env.GAPFILL_SYNTH || 'build/native/bin/gapfill-synth');
const nm = path.join(root, 'node_modules');

const log = (...a) => console.log('build-web:', ...a);
const sha256 = (text) => `'sha256-${createHash('sha256').update(text, 'utf8').digest('base64')}'`;
const read = (p) => fs.readFileSync(p, 'utf8');
function copy(from, to) { fs.mkdirSync(path.dirname(to), { recursive: true }); fs.copyFileSync(from, to); }

// Text safe inside <script>…</script>: no "</script" and no "<!--" (which would change how the HTML parser ends it).
const scriptSafe = (js) => js.replace(/<\/(script)/gi, '<\\/$1').replace(/<!--/g, '<\\!--');

fs.rmSync(out, { recursive: true, force: true });
fs.mkdirSync(out, { recursive: true });

// --- the page's own modules and styles ---------------------------------------------------------------------------
const pageFiles = fs.readdirSync(web).filter((f) => /\.(js|css)$/.test(f) && f !== 'sw.js');
// The lesson's modules and styles (web/lesson/), imported by main.js and by lesson.html's entry lesson/page.js.
pageFiles.push(...fs.readdirSync(path.join(web, 'lesson')).filter((f) => /\.(js|css)$/.test(f)).map((f) => `lesson/${f}`));
for (const f of pageFiles) copy(path.join(web, f), path.join(out, f));

// --- three.js (two files since r187: three.module.js imports ./three.core.js), OrbitControls, fflate -------------
copy(path.join(nm, 'three/build/three.module.js'), path.join(out, 'vendor/three/three.module.js'));
copy(path.join(nm, 'three/build/three.core.js'), path.join(out, 'vendor/three/three.core.js'));
copy(path.join(nm, 'three/examples/jsm/controls/OrbitControls.js'), path.join(out, 'vendor/three/addons/controls/OrbitControls.js'));
copy(path.join(nm, 'fflate/esm/browser.js'), path.join(out, 'vendor/fflate.js'));
for (const lic of [['three/LICENSE', 'vendor/three/LICENSE'], ['fflate/LICENSE', 'vendor/fflate.LICENSE']]) {
  if (fs.existsSync(path.join(nm, lic[0]))) copy(path.join(nm, lic[0]), path.join(out, lic[1]));
}
const importMap = JSON.stringify({
  imports: {
    three: './vendor/three/three.module.js',
    'three/addons/': './vendor/three/addons/',
    fflate: './vendor/fflate.js',
  },
});

// --- the engine: wasm/worker.js + wasm/protocol.js and the module the wasm preset built ---------------------------
// build/wasm/dist/ (wasm/CMakeLists.txt) holds gapfill_core.mjs + gapfill_core.wasm (imported by worker.js, which
// expects them beside it) and gapfill_worker_single.js (one classic worker script with the wasm inlined, for the
// offline file).
const dist = path.join(wasmBuild, 'dist');
const engine = [];
if (fs.existsSync(path.join(wasmSrc, 'worker.js'))) {
  for (const f of ['worker.js', 'protocol.js', 'split_fill.js']) engine.push([path.join(wasmSrc, f), f]);
  for (const f of ['gapfill_core.mjs', 'gapfill_core.wasm']) if (fs.existsSync(path.join(dist, f))) engine.push([path.join(dist, f), f]);
}
const hasModule = engine.some(([, f]) => f === 'gapfill_core.wasm');
const singleWorker = path.join(dist, 'gapfill_worker_single.js');
for (const [from, name] of engine) copy(from, path.join(out, name));
if (!engine.length) log(`engine: not built (no ${path.relative(root, wasmSrc)}/worker.js); the page will say so`);
else if (!hasModule) log(`engine: ${path.relative(root, dist)} has no module yet (build the wasm preset); the page will say so`);
else log(`engine: ${engine.map(([, f]) => f).join(', ')}`);

// --- the demo trial ----------------------------------------------------------------------------------------------
let demo = null;
if (fs.existsSync(synth)) {
  const target = path.join(out, 'demo.c3d');
  // The generator is deterministic: if it is built but fails, that is a bug to see, not a reason to retry or to
  // ship the page without its demo.
  try {
    execFileSync(synth, ['--gaps', '-o', target], { stdio: ['ignore', 'ignore', 'pipe'] });
  } catch (e) {
    console.error(`build-web: gapfill-synth failed: ${String(e.stderr || e.message).trim()}`);
    process.exit(1);
  }
  demo = 'demo.c3d';
  log(`demo: ${demo} (${fs.statSync(target).size} bytes) by ${path.relative(root, synth)}`);
} else {
  log(`demo: not built (${path.relative(root, synth)} is missing)`);
}

// --- served index.html + service worker --------------------------------------------------------------------------
const template = read(path.join(web, 'index.html'));
const version = createHash('sha256').update(JSON.stringify(fs.readdirSync(out).sort()) + pageFiles.map((f) => read(path.join(web, f))).join('')).digest('hex').slice(0, 12);

function configScript(extra) {
  return `<script type="application/json" id="gapfill-config">${JSON.stringify({ version, ...extra })}</script>`;
}

const importMapTag = `<script type="importmap">${importMap}</script>`;
const servedCsp = [
  "default-src 'none'",
  `script-src 'self' ${sha256(importMap)}`,   // the page compiles no WebAssembly itself: its worker does
  "style-src 'self'",
  "img-src 'self' data: blob:",
  "connect-src 'self'",
  "worker-src 'self'",
  "manifest-src 'self'",
  "base-uri 'none'",
  "form-action 'none'",
].join('; ');
const served = template
  .replace('%CSP%', servedCsp)
  .replace('<!--IMPORTMAP-->', importMapTag)
  .replace('<!--APP-->', `${configScript({ demo, serviceWorker: 'sw.js' })}\n<script type="module" src="main.js"></script>`);
fs.writeFileSync(path.join(out, 'index.html'), served);
// The lesson as a page of its own, under the same policy; it starts on the demo trial.
fs.writeFileSync(path.join(out, 'lesson.html'), read(path.join(web, 'lesson/lesson.html'))
  .replace('%CSP%', servedCsp)
  .replace('<!--IMPORTMAP-->', importMapTag)
  .replace('<!--APP-->', `${configScript({ demo })}\n<script type="module" src="lesson/page.js"></script>`));

// --- offline single file -----------------------------------------------------------------------------------------
const { build } = await import('vite');

// Bundles one ES module entry (and everything it imports) into a single ES module text.
async function bundle(entry, rootDir) {
  const res = await build({
    configFile: false, logLevel: 'warn', root: rootDir, publicDir: false,
    // The engine's client module, which the served site has beside the page's modules (copied above).
    resolve: { alias: [{ find: /^\.\/split_fill\.js$/, replacement: path.join(wasmSrc, 'split_fill.js') },
                       { find: /^(\.\.?)\/protocol\.js$/, replacement: path.join(wasmSrc, 'protocol.js') }] },
    build: {
      write: false, minify: true, target: 'es2022', modulePreload: false, reportCompressedSize: false,
      assetsInlineLimit: 1 << 30,
      lib: { entry, formats: ['es'], fileName: 'bundle' },
    },
  });
  const outputs = (Array.isArray(res) ? res : [res]).flatMap((r) => r.output);
  const chunks = outputs.filter((o) => o.type === 'chunk');
  if (chunks.length !== 1) throw new Error(`bundling ${entry} gave ${chunks.length} chunks, expected 1`);
  return chunks[0].code;
}

const appJs = scriptSafe(await bundle(path.join(web, 'main.js'), web));
// The offline worker is the wasm preset's self-contained classic script, started from a Blob URL.
const workerB64 = engine.length && fs.existsSync(singleWorker) ? fs.readFileSync(singleWorker).toString('base64') : '';
// The Blob worker runs under this page's policy. Embind generates code with `new Function` unless the module is
// linked with -sDYNAMIC_EXECUTION=0; only then may the policy leave out 'unsafe-eval'.
const workerEvals = workerB64 !== '' && /new Function\(/.test(Buffer.from(workerB64, 'base64').toString('utf8'));
if (workerEvals) log("offline: the engine's worker uses new Function (link it with -sDYNAMIC_EXECUTION=0): policy allows 'unsafe-eval'");
// The page's styles and the lesson's, as one inline style block (allowed by its hash).
const css = `${read(path.join(web, 'styles.css'))}\n${read(path.join(web, 'lesson/lesson.css'))}`;
const offlineCsp = [
  "default-src 'none'",
  `script-src ${sha256(appJs)} blob: 'wasm-unsafe-eval'${workerEvals ? " 'unsafe-eval'" : ''}`,
  `style-src ${sha256(css)}`,
  'img-src data: blob:',
  "connect-src 'none'",
  'worker-src blob:',
  "base-uri 'none'",
  "form-action 'none'",
].join('; ');
const blocks = [configScript({ offline: true, demoName: demo ? 'demo-walker.c3d' : undefined })];
if (workerB64) blocks.push(`<script type="text/plain" id="gapfill-worker">${workerB64}</script>`);
if (demo) blocks.push(`<script type="application/octet-stream" id="gapfill-demo">${fs.readFileSync(path.join(out, demo)).toString('base64')}</script>`);
blocks.push(`<script type="module">${appJs}</script>`);
const offline = template
  .replace('%CSP%', offlineCsp)
  .replace('<!--IMPORTMAP-->', '')
  .replace('<link rel="stylesheet" href="styles.css">', () => `<style>${css}</style>`)
  .replace('<link rel="stylesheet" href="lesson/lesson.css">\n', '')
  .replace('<!--APP-->', () => blocks.join('\n'));
fs.writeFileSync(path.join(out, 'gapfill-offline.html'), offline);
log(`offline: gapfill-offline.html ${(offline.length / 1e6).toFixed(2)} MB${workerB64 ? '' : ' (without the engine: not built)'}`);

// Cache-first service worker over every file of the served site (not the offline file, which is for file://).
const cached = [];
(function walk(dir, rel) {
  for (const f of fs.readdirSync(dir)) {
    const p = path.join(dir, f), r = rel ? `${rel}/${f}` : f;
    if (fs.statSync(p).isDirectory()) walk(p, r);
    else if (!/LICENSE$/.test(f) && f !== 'gapfill-offline.html') cached.push(`./${r}`);
  }
})(out, '');
cached.push('./');
fs.writeFileSync(path.join(out, 'sw.js'), read(path.join(web, 'sw.js'))
  .replace("'%VERSION%'", JSON.stringify(version))
  .replace("['%FILES%']", JSON.stringify(cached.sort())));
log(`site: ${path.relative(root, out)}/ (${cached.length} cached files, version ${version})`);
