// The one place the page shows messages: errors in words a user understands (what, in which file, what to do),
// warnings and short notices. Every message is also kept in `log` so tests and the state object can read it.

const HINTS = {
  'invalid input': 'Check that this is a C3D, TRC, CSV or TSV file from your capture software; if it is, export it again and retry.',
  'invalid options': 'Change the option named above and try again.',
  unsupported: 'This variant is not supported yet; exporting the trial as C3D or TRC from your capture software may help.',
  internal: 'This is a fault in gapfill, not in your file. The engine was restarted; please try again.',
};

// Writing fails for other reasons than reading: a trial that a format cannot hold, not a file the page cannot read.
const WRITE_HINTS = {
  unsupported: 'This format cannot hold this trial; choose another format (C3D keeps everything the file had).',
  'invalid input': 'This format cannot hold this trial; choose another format (C3D keeps everything the file had).',
};

// Turns a worker error reply into a sentence: "Could not read walk01.c3d: <core message>." plus what to do.
// `writing`: the action wrote a file, so the hints about reading files do not apply.
export function describeError(action, fileName, error, { writing = false } = {}) {
  const kind = error && error.kind ? error.kind : 'internal';
  let core = error && error.message ? String(error.message) : String(error);
  if (core && !/[.!?)]$/.test(core)) core += '.';
  const where = fileName ? ` ${fileName}` : '';
  const hint = (writing && WRITE_HINTS[kind]) || HINTS[kind] || HINTS.internal;
  return { what: `${action}${where}`, detail: core, hint, kind };
}

export class Messages {
  constructor(container) {
    this.container = container;
    this.log = [];          // every message shown, oldest first: {level, text, kind}
    this.nextId = 1;
  }

  // level: 'error' | 'warning' | 'info'. `what` is bold, `detail` follows, `hint` says what to do.
  show(level, what, detail = '', hint = '', { kind = '', timeoutMs = 0 } = {}) {
    const id = this.nextId++;
    const text = [what, detail, hint].filter(Boolean).join(' ');
    this.log.push({ id, level, text, kind, time: Date.now() });
    const el = document.createElement('div');
    el.className = `message ${level}`;
    el.dataset.id = String(id);
    el.setAttribute('role', level === 'error' ? 'alert' : 'status');
    const body = document.createElement('div');
    body.className = 'text';
    const b = document.createElement('b');
    b.textContent = what;
    body.append(b);
    if (detail) body.append(document.createTextNode(` ${detail}`));
    if (hint) {
      const h = document.createElement('div');
      h.className = 'muted';
      h.textContent = hint;
      body.append(h);
    }
    const close = document.createElement('button');
    close.type = 'button';
    close.title = 'Dismiss';
    close.textContent = '×';
    close.addEventListener('click', () => el.remove());
    el.append(body, close);
    this.container.append(el);
    // Keep the area short: at most four messages on screen, the oldest go first.
    while (this.container.children.length > 4) this.container.firstElementChild.remove();
    if (timeoutMs > 0) setTimeout(() => el.remove(), timeoutMs);
    return id;
  }

  error(what, detail, hint, kind) { return this.show('error', what, detail, hint, { kind }); }
  warning(what, detail, hint) { return this.show('warning', what, detail, hint); }
  info(what, detail = '', timeoutMs = 6000) { return this.show('info', what, detail, '', { timeoutMs }); }

  // Shows a worker error reply (or any thrown value) for an action on a file.
  fromError(action, fileName, error, how = {}) {
    const d = describeError(action, fileName, error, how);
    return this.error(`${d.what}:`, d.detail, d.hint, d.kind);
  }

  clear() { this.container.replaceChildren(); }
}
