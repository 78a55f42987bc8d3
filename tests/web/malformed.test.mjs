// The malformed corpus in the page: every file of tests/fuzz/corpus/malformed dropped on the page, with
// the real engine, gets what EXPECTED.tsv pins for the CLI. A file the CLI rejects shows exactly one error
// message, "Could not read NAME: <the CLI's message>", and the page keeps working; a file the CLI reads (in part)
// loads with the same frames, markers and gaps as `gapfill info --json` reports, and every note of the partial
// read is shown as a message, never a silent load. No page error, no console error, no worker restart.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { execFileSync } from 'node:child_process';
import fs from 'node:fs';
import path from 'node:path';
import { root, openPage, dropFiles, idle, engineBuilt, siteAndBrowser } from './helpers.mjs';

const corpus = path.join(root, 'tests/fuzz/corpus/malformed');
const gapfillCli = process.env.GAPFILL_CLI || path.join(root, 'build/native/bin/gapfill');
const built = engineBuilt();
const noEngine = built ? false : 'build/web has no engine (wasm/worker.js + build/wasm/dist): build the wasm preset, then tools/build-web';

// EXPECTED.tsv: file, exit status of `gapfill info`, the message (or a report line). Read as UTF-8: the worker
// hands the core's message to the page decoded the same way (bytes that are not UTF-8 become U+FFFD).
const expected = fs.readFileSync(path.join(corpus, 'EXPECTED.tsv'), 'utf8').split('\n')
  .filter((l) => l && !l.startsWith('#'))
  .map((l) => { const [name, status, ...rest] = l.split('\t'); return { name, status: Number(status), message: rest.join('\t') }; });

// What the native reader says about a file it reads, or null when the CLI is not built.
function nativeInfo(file) {
  if (!fs.existsSync(gapfillCli)) return null;
  return JSON.parse(execFileSync(gapfillCli, ['info', '--json', file], { encoding: 'utf8' }));
}

const env = siteAndBrowser(built);

test('EXPECTED.tsv pins every file of the corpus', () => {
  const files = fs.readdirSync(corpus).filter((f) => f !== 'EXPECTED.tsv').sort();
  assert.deepEqual(expected.map((e) => e.name).sort(), files);
  assert.ok(files.length >= 29, `${files.length} files`);
});

test('every malformed file gets its clear, specific message in the page, or loads as the CLI reads it', { skip: noEngine }, async (t) => {
  const { page, context, errors, consoleErrors } = await openPage(env.browser, `${env.server.url}index.html`);
  assert.equal(await page.evaluate(() => window.gapfill.state.engine), 'ready');
  for (const [i, e] of expected.entries()) {
    const bytes = fs.readFileSync(path.join(corpus, e.name));
    t.diagnostic(`dropping ${e.name}`);
    const before = await page.evaluate(() => window.gapfill.state.messages.length);
    await dropFiles(page, [{ name: e.name, bytes }]);  // the empty file too: a drop tells it from a folder
    await page.waitForFunction((n) => window.gapfill.state.files.length === n
      && window.gapfill.state.files[n - 1].status !== 'not loaded', i + 1, { timeout: 60000 });
    await idle(page);
    const st = await page.evaluate((n) => {
      const s = window.gapfill.state;
      return { file: s.files[n - 1] && { status: s.files[n - 1].status, error: s.files[n - 1].error },
        messages: s.messages.map(({ level, text }) => ({ level, text })), engine: s.engine,
        summary: s.summary && { name: s.summary.name, frames: s.summary.frames, markers: s.summary.markers.length,
          missingFraction: s.summary.missingFraction, notes: s.summary.notes },
        gaps: s.gaps.length };
    }, i + 1);
    const shown = st.messages.slice(before);
    assert.equal(st.engine, 'ready', `${e.name}: the engine is ${st.engine}`);
    if (e.status !== 0) {
      const errs = shown.filter((m) => m.level === 'error');
      assert.equal(errs.length, 1, `${e.name}: ${JSON.stringify(shown)}`);
      const want = `Could not read ${e.name}: ${e.message}`;
      assert.ok(errs[0].text.startsWith(want), `${e.name}:\n  shown    ${errs[0].text}\n  expected ${want}`);
      assert.equal(st.file.status, 'error');
      assert.equal(st.file.error, e.message);
      continue;
    }
    assert.equal(st.file.status, 'loaded', `${e.name}: ${JSON.stringify(st.file)}`);
    assert.deepEqual(shown.filter((m) => m.level === 'error'), [], e.name);
    assert.equal(st.summary.name, e.name);
    const m = /missing: +([\d.]+) % of marker samples, (\d+) gaps/.exec(e.message);
    if (m) {
      assert.equal((100 * st.summary.missingFraction).toFixed(2), m[1], `${e.name}: missing fraction`);
      assert.equal(st.gaps, Number(m[2]), `${e.name}: gaps`);
    }
    // Every note of the reader is on screen, so a partial read is never silent.
    for (const note of st.summary.notes) {
      assert.ok(shown.some((s) => s.text.includes(note)), `${e.name}: the note "${note}" is not shown`);
    }
    const info = nativeInfo(path.join(corpus, e.name));
    if (!info) { t.diagnostic(`${gapfillCli} is missing: ${e.name} not compared with the native reader`); continue; }
    assert.equal(st.summary.frames, info.frames, `${e.name}: frames`);
    assert.equal(st.summary.markers, info.markers.length, `${e.name}: markers`);
    assert.equal(st.gaps, info.gaps.length, `${e.name}: gaps`);
    assert.deepEqual(st.summary.notes, info.notes, `${e.name}: notes`);
    if (info.frames === 0 || info.markers.length === 0) {
      // Nothing to fill or show: the page says so instead of an empty view.
      assert.ok(shown.some((s) => s.level !== 'error' && /no marker|no frame/i.test(s.text)), `${e.name}: ${JSON.stringify(shown)}`);
    }
  }
  assert.deepEqual(errors, []);
  assert.deepEqual(consoleErrors, []);
  await context.close();
});
