// The gapfill worker: one plain function per request of protocol.js, each taking the instantiated core module
// (the Embind module of bindings.cc) and the request and returning its final reply; progress replies go through
// `post`. The functions hold no state of their own (the trial lives inside the core instance), so Node tests
// import them with a core passed in. At the bottom, `serve` is the short onmessage dispatcher.
//
// Started as a module worker, this file is its own entry and imports ./gapfill_core.mjs next to it:
//   new Worker(new URL('./worker.js', import.meta.url), {type: 'module'})
import { ErrorKind, Reply, Request, transferablesOf } from './protocol.js';

function errorReply(request, kind, message) {
  return { type: Reply.ERROR, id: request.id, request: request.type, kind, message };
}

// A core result {error:{kind, message}} becomes the error reply; otherwise the result is spread into `type`.
function reply(request, type, result) {
  if (result.error) return errorReply(request, result.error.kind, result.error.message);
  return { type, id: request.id, ...result };
}

// Forwards core progress (fraction, stage) as progress replies. Core's Progress already limits the rate (at most
// every 50 ms), so every call is posted. Returns true: the fill is never cancelled from inside the worker.
function progressPoster(request, post) {
  return (fraction, stage) => {
    post({ type: Reply.PROGRESS, id: request.id, fraction, stage });
    return true;
  };
}

function bytesOf(request) {
  const { bytes } = request;
  if (Object.prototype.toString.call(bytes) === '[object ArrayBuffer]') return new Uint8Array(bytes);  // any realm
  if (ArrayBuffer.isView(bytes)) return new Uint8Array(bytes.buffer, bytes.byteOffset, bytes.byteLength);
  return null;
}

export function init(core, request) {
  return {
    type: Reply.READY,
    id: request.id,
    version: core.version(),
    methods: core.methods(),
    options: core.options(),
    formats: core.exportFormats(),
    exportFormats: core.exportFormats().map((f) => f.name),
    hasEvaluation: core.hasEvaluation,
  };
}

export function load(core, request) {
  const bytes = bytesOf(request);
  if (!bytes) return errorReply(request, ErrorKind.INTERNAL, 'load: bytes must be an ArrayBuffer or a Uint8Array');
  return reply(request, Reply.LOADED, core.load(bytes, String(request.name ?? ''), Boolean(request.float64)));
}

export function fill(core, request, post) {
  const from = request.from ?? 'loaded';
  if (from !== 'loaded' && from !== 'current')
    return errorReply(request, ErrorKind.INVALID_OPTIONS, `from = ${from}: must be 'loaded' or 'current'`);
  post({ type: Reply.PROGRESS, id: request.id, fraction: 0, stage: 'starting' });
  const result = core.fill(request.options ?? {}, from === 'current', progressPoster(request, post),
                           Boolean(request.float64));
  return reply(request, Reply.FILLED, result);
}

export function undo(core, request) {
  return reply(request, Reply.LOADED, core.undo(Boolean(request.float64)));
}

export function exportTrial(core, request) {
  const result = core.write(String(request.format));
  if (result.error) return reply(request, Reply.EXPORTED, result);
  return {
    type: Reply.EXPORTED,
    id: request.id,
    format: request.format,
    writtenFormat: result.format,
    bytes: result.bytes,
    suggestedName: result.suggestedName,
  };
}

export function evaluate(core, request, post) {
  post({ type: Reply.PROGRESS, id: request.id, fraction: 0, stage: 'starting' });
  return reply(request, Reply.EVALUATED, core.evaluate(request.spec ?? {}, progressPoster(request, post)));
}

export function knockout(core, request) {
  return reply(request, Reply.KNOCKED_OUT, core.knockout(request.spec ?? {}, Boolean(request.float64)));
}

export function metrics(core, request) {
  return reply(request, Reply.MEASURED, core.metrics());
}

/** Explains the fill at one missing sample of the trial as loaded or knocked out. */
export function explain(core, request) {
  return reply(request, Reply.EXPLAINED,
               core.explain(request.marker, request.frame, request.options ?? {}, request.principles ?? {}));
}

// Split fills (two workers): which passes a fill needs, one pass, and the fusion of two passes into a fill.
export function passesNeeded(core, request) {
  return reply(request, Reply.PASS_PLAN, core.passesNeeded(request.options ?? {}));
}

export function fillPass(core, request, post) {
  post({ type: Reply.PROGRESS, id: request.id, fraction: 0, stage: 'starting' });
  return reply(request, Reply.PASSED, core.fillPass(request.options ?? {}, String(request.direction),
                                                    request.parts ?? null, progressPoster(request, post)));
}

export function fuse(core, request, post) {
  post({ type: Reply.PROGRESS, id: request.id, fraction: 0, stage: 'starting' });
  const passes = request.passes ?? { forward: request.forward ?? null, backward: request.backward ?? null };
  return reply(request, Reply.FILLED, core.fuse(request.options ?? {}, passes, progressPoster(request, post),
                                                Boolean(request.float64)));
}

const handlers = {
  [Request.INIT]: init,
  [Request.LOAD]: load,
  [Request.FILL]: fill,
  [Request.UNDO]: undo,
  [Request.EXPORT]: exportTrial,
  [Request.EVALUATE]: evaluate,
  [Request.KNOCKOUT]: knockout,
  [Request.METRICS]: metrics,
  [Request.EXPLAIN]: explain,
  [Request.PASSES_NEEDED]: passesNeeded,
  [Request.FILL_PASS]: fillPass,
  [Request.FUSE]: fuse,
};

/** Answers one request: returns the final reply; progress replies go to `post` before it. Never throws. */
export function handle(core, request, post = () => {}) {
  const handler = request && Object.hasOwn(handlers, request.type) ? handlers[request.type] : null;
  if (!handler) return errorReply(request ?? {}, ErrorKind.INTERNAL, `unknown request type '${request?.type}'`);
  try {
    return handler(core, request, post);
  } catch (e) {
    // Only a bug gets here (core reports user errors as data), e.g. a page passing a wrong type to a field.
    return errorReply(request, ErrorKind.INTERNAL, String(e?.message ?? e));
  }
}

/**
 * Installs the dispatcher on a worker scope. `loadCore` returns (a promise of) the instantiated core; it is
 * called once, and requests that arrive meanwhile wait, in order. Replies transfer their typed arrays.
 */
export function serve(scope, loadCore) {
  let core = null;
  let queue = Promise.resolve();
  const post = (message) => scope.postMessage(message, transferablesOf(message));
  // For tools/bench-big-trial.mjs: the WebAssembly heap in bytes (it only grows, so this is its peak so far).
  scope.gapfillHeapBytes = () => core?.HEAPU8?.length ?? 0;
  const answer = async (request) => {
    try {
      core ??= await loadCore();
    } catch (e) {
      post(errorReply(request ?? {}, ErrorKind.INTERNAL, `the WASM core did not start: ${e?.message ?? e}`));
      return;
    }
    post(handle(core, request, post));
  };
  scope.onmessage = (event) => {
    queue = queue.then(() => answer(event.data));
  };
}

// module-worker-start-begin (cut out of the offline single-file worker, which starts itself with its own core)
if (typeof WorkerGlobalScope !== 'undefined' && globalThis instanceof WorkerGlobalScope) {
  serve(globalThis, async () => (await import('./gapfill_core.mjs')).default());
}
// module-worker-start-end
