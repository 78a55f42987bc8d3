// One engine worker (wasm/worker.js) and everything about keeping it answering: the queue, cancel, restart and
// the watchdog. The messages are protocol.js's (wasm/protocol.js, copied beside this file by tools/build-web).
//
// Requests are queued and sent one at a time (the worker fills synchronously, so it could not interleave them
// anyway). Each reply carries the id of its request. Cancelling terminates the worker and starts a new one, as
// Squoosh's worker bridge does: a fill cannot be interrupted from outside any other way. A worker that dies
// (uncaught error, WebAssembly trap), answers with an internal error, or goes silent during a request that promises
// progress (at least every PROGRESS_INTERVAL_MS; this side waits `silenceLimitMs`) is restarted too. After a
// restart the last trial loaded is loaded again, so the new worker holds the trial as loaded (a fill is lost); the
// request that was running rejects with an EngineError whose `restarted` is true, so the page can offer a retry.
import { ErrorKind, Reply, Request } from './protocol.js';

export class CancelledError extends Error {
  constructor() { super('cancelled'); this.name = 'CancelledError'; this.kind = 'cancelled'; }
}

// An error reply of the worker as an Error: kind is one of protocol.js's ErrorKind.
// `restarted`: the worker died or was found broken and was restarted with the trial as loaded (retrying may work).
export class EngineError extends Error {
  constructor(kind, message, { restarted = false } = {}) {
    super(message); this.name = 'EngineError'; this.kind = kind; this.restarted = restarted;
  }
}

// The requests whose replies include progress (protocol.js's REPLIES): silence during them means the worker is
// dead or hung.
const TALKATIVE = new Set([Request.FILL, Request.FILL_PASS, Request.FUSE, Request.EVALUATE]);

export class EngineWorker {
  // createWorker(): a new Worker running the engine. hooks.onRestart(readyReply, loadedReplyOrNull) is called after
  // every restart (a cancel, a crash, an internal error); hooks.onRestartFailed(error) when the new worker does not
  // start.
  constructor(createWorker, hooks = {}) {
    this.createWorker = createWorker;
    this.hooks = hooks;
    this.silenceLimitMs = 30000;  // a talkative request with no message for this long: the worker is dead
    this.lastHeard = 0;
    this.watchdog = null;
    this.worker = null;
    this.nextId = 1;
    this.current = null;          // {id, type, resolve, reject, onProgress}
    this.queue = [];              // requests waiting for the current one
    this.ready = null;            // the 'ready' reply
    this.lastLoad = null;         // {name, bytes: ArrayBuffer} of the last successful load, kept for restarts
    this.restarting = false;      // true from a restart's terminate until its reload is queued first
    this.restarts = 0;
  }

  // Starts the worker and sends init; resolves with its 'ready' reply.
  start() {
    try {
      this.worker = this.createWorker();
    } catch (e) {
      this.worker = null;
      return Promise.reject(new EngineError(ErrorKind.INTERNAL, e && e.message ? e.message : String(e)));
    }
    this.worker.onmessage = (e) => this.onMessage(e.data);
    this.worker.onerror = (e) => { e.preventDefault?.(); this.onCrash(e.message || ''); };
    this.worker.onmessageerror = () => this.onCrash('a message from the engine could not be read');
    const id = this.nextId++;
    const ready = new Promise((resolve, reject) => {
      this.current = { id, type: Request.INIT, resolve, reject, onProgress: null };
    }).then((reply) => { this.ready = reply; return reply; });
    this.worker.postMessage({ type: Request.INIT, id });
    return ready;
  }

  get busy() { return this.current !== null && this.current.type !== Request.INIT; }

  // Sends one request after those queued before it. Resolves with the final reply, rejects with EngineError or
  // CancelledError. `transfer` lists buffers to transfer; `onProgress(fraction, stage)` gets progress replies.
  request(message, { transfer = [], onProgress = null } = {}) {
    return new Promise((resolve, reject) => {
      this.queue.push({ message, transfer, onProgress, resolve, reject });
      this.pump();
    });
  }

  // Loads a file, keeping a copy of the bytes to reload the trial into a restarted worker.
  async load(name, bytes) {
    const keep = bytes.slice(0);
    const reply = await this.request({ type: Request.LOAD, name, bytes }, { transfer: [bytes] });
    this.lastLoad = { name, bytes: keep };
    return reply;
  }

  pump() {
    // While restarting, nothing goes out before the reload of the last trial is at the front of the queue: a
    // request queued meanwhile (a click on Fill during the restart) must act on the reloaded trial.
    if (this.restarting || this.current || this.queue.length === 0 || !this.worker) return;
    const next = this.queue.shift();
    const id = this.nextId++;
    this.current = { id, type: next.message.type, resolve: next.resolve, reject: next.reject, onProgress: next.onProgress };
    this.worker.postMessage({ ...next.message, id }, next.transfer);
    if (TALKATIVE.has(this.current.type)) this.watch();
  }

  // While a talkative request runs, checks that the worker still speaks; a silent one is treated as dead (killed
  // by the browser for its memory, or hung) and restarted.
  watch() {
    this.lastHeard = Date.now();
    if (this.watchdog) return;
    this.watchdog = setInterval(() => {
      const cur = this.current;
      if (!cur || !TALKATIVE.has(cur.type)) { this.unwatch(); return; }
      const silent = Date.now() - this.lastHeard;
      if (silent > this.silenceLimitMs) {
        this.unwatch();
        this.onCrash(`it sent nothing for ${(silent / 1000).toFixed(1)} s`);
      }
    }, Math.max(50, Math.min(1000, this.silenceLimitMs / 4)));
  }

  unwatch() {
    if (this.watchdog) clearInterval(this.watchdog);
    this.watchdog = null;
  }

  onMessage(reply) {
    const cur = this.current;
    if (!reply || typeof reply !== 'object') return;
    this.lastHeard = Date.now();
    // 'ready' answers init (which may carry no id); every other reply names its request.
    if (reply.type === Reply.READY) {
      if (cur && cur.type === Request.INIT) { this.current = null; cur.resolve(reply); this.pump(); }
      return;
    }
    if (!cur || (reply.id !== undefined && reply.id !== cur.id)) return;   // a reply to a cancelled request
    if (reply.type === Reply.PROGRESS) {
      if (cur.onProgress) cur.onProgress(reply.fraction, reply.stage);
      return;
    }
    this.current = null;
    if (reply.type === Reply.ERROR) {
      const kind = reply.kind || ErrorKind.INTERNAL;
      const internal = kind === ErrorKind.INTERNAL && cur.type !== Request.INIT;
      cur.reject(new EngineError(kind, reply.message || 'unknown error', { restarted: internal }));
      // An internal error may leave the module in a bad state: start afresh (the queue waits for the restart).
      if (internal) {
        this.restart().catch((e) => { if (this.hooks.onRestartFailed) this.hooks.onRestartFailed(e); });
        return;
      }
    } else {
      cur.resolve(reply);
    }
    this.pump();
  }

  onCrash(what) {
    const cur = this.current;
    this.current = null;
    // A worker that cannot even start (script missing, WebAssembly refused) is not restarted in a loop.
    if (cur && cur.type === Request.INIT) {
      const why = what || 'its script (worker.js) did not load or did not start';
      cur.reject(new EngineError(ErrorKind.INTERNAL, `${why}.`));
      if (this.worker) this.worker.terminate();
      this.worker = null;
      for (const q of this.queue.splice(0)) q.reject(new EngineError(ErrorKind.INTERNAL, `The fill engine could not start: ${why}.`));
      return;
    }
    if (cur) {
      cur.reject(new EngineError(ErrorKind.INTERNAL, `The fill engine stopped unexpectedly${what ? ` (${what})` : ''}; it was restarted with the trial as loaded`,
        { restarted: true }));
    }
    this.restart().catch((e) => { if (this.hooks.onRestartFailed) this.hooks.onRestartFailed(e); });
  }

  // Stops whatever runs now and everything queued; their promises reject with CancelledError. Resolves when the
  // new worker holds the last trial (null when it failed to start).
  cancel() {
    const cur = this.current;
    const queued = this.queue.splice(0);
    this.current = null;
    if (cur) cur.reject(new CancelledError());
    for (const q of queued) q.reject(new CancelledError());
    return this.restart().catch((e) => { if (this.hooks.onRestartFailed) this.hooks.onRestartFailed(e); return null; });
  }

  // Terminates the worker, starts a new one and reloads the last trial. Resolves when the new worker holds it.
  async restart() {
    this.restarts++;
    this.unwatch();
    if (this.worker) this.worker.terminate();
    this.worker = null;
    this.restarting = true;
    let ready;
    try {
      ready = await this.start();
    } finally {
      this.restarting = false;
    }
    let loaded = null;
    if (this.lastLoad) {
      const { name, bytes } = this.lastLoad;
      const copy = bytes.slice(0);
      // Goes to the front of the queue: requests made while restarting act on the reloaded trial.
      loaded = await new Promise((resolve, reject) => {
        this.queue.unshift({ message: { type: Request.LOAD, name, bytes: copy }, transfer: [copy], onProgress: null, resolve, reject });
        this.pump();
      }).catch(() => null);
    }
    this.pump();
    if (this.hooks.onRestart) this.hooks.onRestart(ready, loaded);
    return loaded;
  }

  terminate() {
    this.unwatch();
    if (this.worker) this.worker.terminate();
    this.worker = null;
  }
}
