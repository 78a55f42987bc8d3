// Shared pieces of the Node tests of the WASM build: where things are, loading the shipped module, running the
// native CLI. Paths come from the environment when ctest or tools/lib/test-wasm.sh sets them, else from the
// repository layout (build/wasm/dist, build/native/bin/gapfill, ../shared/data).
import { spawnSync } from 'node:child_process';
import fs from 'node:fs';
import os from 'node:os';
import path from 'node:path';
import { fileURLToPath } from 'node:url';
import assert from 'node:assert/strict';

import { REPLIES, Reply } from '../../wasm/protocol.js';
import { handle } from '../../wasm/worker.js';

export const repo = path.resolve(path.dirname(fileURLToPath(import.meta.url)), '../..');
export const dist = process.env.GAPFILL_WASM_DIST || path.join(repo, 'build/wasm/dist');
export const nativeCli = process.env.GAPFILL_NATIVE_CLI || path.join(repo, 'build/native/bin/gapfill');
const sharedDir = process.env.GAPFILL_DATA || process.env.GAPFILL_SHARED_DATA || path.join(repo, '../shared/data');

/** A fresh instance of the browser module (dist/gapfill_core.mjs), its .wasm handed over as bytes. */
export async function loadCore() {
  const { default: createGapfillCore } = await import(path.join(dist, 'gapfill_core.mjs'));
  return createGapfillCore({ wasmBinary: fs.readFileSync(path.join(dist, 'gapfill_core.wasm')) });
}

/**
 * Runs one request through the worker's `handle` with `core`; returns {final, progress}. Checks that every reply
 * is one the protocol allows for the request, carries its id, and that only progress replies come before the last.
 */
export function runRequest(core, request) {
  const progress = [];
  const final = handle(core, request, (m) => progress.push(m));
  for (const m of [...progress, final]) {
    assert.ok(REPLIES[request.type].includes(m.type), `${request.type} may answer ${m.type}`);
    assert.equal(m.id, request.id);
  }
  assert.ok(progress.every((m) => m.type === Reply.PROGRESS));
  return { final, progress };
}

/** The path of a shared recording, or null when ../shared/data is absent (a bare clone). */
export function sharedFile(relative) {
  const p = path.join(sharedDir, relative);
  return fs.existsSync(p) ? p : null;
}

/** Skips `t` saying what is missing, and returns true, when a shared recording is absent. */
export function skipWithoutShared(t, relative) {
  if (sharedFile(relative)) return false;
  t.skip(`SKIPPED: ../shared/data not found (bare clone); needs ${relative}`);
  return true;
}

/** Core readers and writers that are still placeholders say "... not built yet" (kind unsupported). */
export function notBuiltYet(result) {
  return result?.error?.kind === 'unsupported' && /not built yet/.test(result.error.message);
}

/** Runs the native CLI; null when it is not built. */
export function runCli(args) {
  if (!fs.existsSync(nativeCli)) return null;
  const r = spawnSync(nativeCli, args, { encoding: 'utf8' });
  return { status: r.status, stdout: r.stdout, stderr: r.stderr };
}

/** The CLI's message for an unreadable FILE: what it prints after "gapfill: FILE: ". */
export function cliErrorMessage(file) {
  const r = runCli(['info', file]);
  if (!r) return null;
  const prefix = `gapfill: ${file}: `;
  const line = r.stderr.split('\n').find((l) => l.startsWith(prefix));
  return { status: r.status, message: line === undefined ? null : line.slice(prefix.length), stderr: r.stderr };
}

/** A fresh temporary directory, removed when the process exits. */
export function tempDir() {
  const dir = fs.mkdtempSync(path.join(os.tmpdir(), 'gapfill-wasm-test-'));
  process.on('exit', () => fs.rmSync(dir, { recursive: true, force: true }));
  return dir;
}

/**
 * A plain CSV (core's "Frame,<label>_X,<label>_Y,<label>_Z,..." layout, empty cells = missing) of `markers`
 * markers moving on straight lines, so a linear fill has an exact answer: marker m at frame f is
 * (100 m + f, 2 f - 50 m, 1000 + 0.5 f). `missing(f, m)` says which samples to leave empty.
 */
export function straightLinesCsv(frames, markers, missing) {
  const labels = Array.from({ length: markers }, (_, m) => `M${m + 1}`);
  // The plain CSV states its rate in a comment line (docs/formats.md); without it the reader refuses the file.
  const lines = ['# rate=100, units=mm', ['Frame', ...labels.flatMap((l) => [`${l}_X`, `${l}_Y`, `${l}_Z`])].join(',')];
  for (let f = 0; f < frames; f++) {
    const cells = [String(f + 1)];
    for (let m = 0; m < markers; m++) {
      if (missing(f, m)) cells.push('', '', '');
      else cells.push(...straightLinePoint(f, m).map(String));
    }
    lines.push(cells.join(','));
  }
  return new TextEncoder().encode(lines.join('\n') + '\n');
}

export function straightLinePoint(f, m) {
  return [100 * m + f, 2 * f - 50 * m, 1000 + 0.5 * f];
}
