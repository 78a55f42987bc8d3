// The gapfill worker in Node: the protocol of protocol.js served on a worker_threads thread (the same `serve` and
// request functions of worker.js the browser's Web Worker runs), and a small client for it. For Node tests, the
// benchmark (tools/bench-wasm.mjs) and anyone driving the engine from Node.
//
//   const engine = await startNodeWorker('/path/to/build/wasm/dist');   // a thread with its own module instance
//   const loaded = await engine.request({ type: 'load', name, bytes });
//   const filled = await splitFill([engineA, engineB], { method: 'gomes2021' });  // passes and parts in two threads
//   await engine.terminate();
//
// In the thread, this file is the entry (workerData.gapfillDist says where gapfill_core.mjs and .wasm are).
import fs from 'node:fs';
import path from 'node:path';
import { fileURLToPath, pathToFileURL } from 'node:url';
import { Worker, isMainThread, parentPort, workerData } from 'node:worker_threads';

import { Reply, Request } from './protocol.js';
import { serve } from './worker.js';

if (!isMainThread && workerData && workerData.gapfillDist) {
  const dist = workerData.gapfillDist;
  const scope = {
    postMessage: (message, transfer) => parentPort.postMessage(message, transfer),
    set onmessage(fn) { parentPort.on('message', (data) => fn({ data })); },
  };
  serve(scope, async () => {
    const { default: createGapfillCore } = await import(pathToFileURL(path.join(dist, 'gapfill_core.mjs')).href);
    return createGapfillCore({ wasmBinary: fs.readFileSync(path.join(dist, 'gapfill_core.wasm')) });
  });
}

/**
 * Starts a thread serving the protocol with its own core instance. Resolves, after `init`, with
 * {ready, request(message, {onProgress, transfer}) → Promise<final reply>, terminate()}. An error reply resolves
 * too (check reply.type); a thread that dies rejects the request it was answering.
 */
export async function startNodeWorker(dist) {
  const thread = new Worker(fileURLToPath(import.meta.url), { workerData: { gapfillDist: dist } });
  let nextId = 1;
  const pending = new Map();  // id → {resolve, reject, onProgress}
  thread.on('message', (reply) => {
    const p = pending.get(reply.id);
    if (!p) return;
    if (reply.type === Reply.PROGRESS) { p.onProgress?.(reply.fraction, reply.stage); return; }
    pending.delete(reply.id);
    p.resolve(reply);
  });
  const fail = (e) => { for (const p of pending.values()) p.reject(e); pending.clear(); };
  thread.on('error', fail);
  thread.on('exit', (code) => fail(new Error(`the worker thread exited (code ${code})`)));
  const request = (message, { onProgress = null, transfer = [] } = {}) => new Promise((resolve, reject) => {
    const id = nextId++;
    pending.set(id, { resolve, reject, onProgress });
    thread.postMessage({ ...message, id }, transfer);
  });
  const ready = await request({ type: Request.INIT });
  return { ready, request, terminate: () => thread.terminate() };
}

// The fill of gomes2021 in several threads at once (split_fill.js): splitFill([engineA, engineB], options).
export { splitFill } from './split_fill.js';
