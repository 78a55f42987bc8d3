// The files a user opened: the list on screen, and "Fill all files", which loads each one, fills it with the
// same options and writes it back in its own format (the engine's summary.writeBack) under the engine's name.
import { CancelledError } from './engine.js';

// files: [{name, status, error, result}]; current: the index shown; onPick(index) when an entry is clicked.
export function renderFileList(ul, files, current, onPick) {
  ul.replaceChildren();
  if (!files.length) {
    ul.append(Object.assign(document.createElement('li'), { className: 'muted', textContent: 'No files yet.' }));
  }
  files.forEach((f, i) => {
    const li = document.createElement('li');
    li.className = i === current ? 'current' : '';
    li.title = f.error || f.name;
    const name = Object.assign(document.createElement('span'), { className: 'name', textContent: f.name });
    const st = Object.assign(document.createElement('span'), {
      className: `status ${f.status === 'error' ? 'error' : f.result ? 'done' : ''}`,
      textContent: f.result ? 'filled' : f.status,
    });
    li.append(name, st);
    li.addEventListener('click', () => onPick(i));
    ul.append(li);
  });
}

/**
 * Fills every file in `files` ({name, file: Blob, status, error, result}, updated in place: result = {name,
 * bytes, format, writtenFormat}) through `engine` (engine.js). The file at index `shown` goes last, so the engine
 * holds its fill at the end: `shown` in the outcome is then {loaded, filled} (its replies), else null. A file that
 * cannot be read is said once: not again when the same error was already shown for it. Resolves with {done
 * (files written), failed, unread, shown, samplesFilled, samplesMissing (over the files written)}; rejects with CancelledError (its `done` says how many were filled) when cancelled.
 */
export async function fillAll({ engine, files, shown, options, messages, onProgress, onFile }) {
  const order = files.map((_, i) => i).filter((i) => i !== shown);
  if (shown >= 0 && shown < files.length) order.push(shown);
  const outcome = { done: 0, failed: 0, unread: 0, shown: null, samplesFilled: 0, samplesMissing: 0 };
  for (const [k, i] of order.entries()) {
    const entry = files[i];
    const part = (f, stage) => onProgress((k + f) / order.length, `${entry.name}: ${stage || ''}`);
    try {
      let loaded;
      try {
        part(0, 'reading');
        loaded = await engine.load(entry.name, await entry.file.arrayBuffer());
      } catch (e) {
        if (e instanceof CancelledError) throw e;
        if (!(entry.status === 'error' && entry.error === e.message)) messages.fromError('Could not read', entry.name, e);
        entry.status = 'error';
        entry.error = e.message;
        outcome.unread++;
        continue;
      }
      try {
        part(0, 'filling');
        const filled = await engine.fill(options, part);
        const written = await engine.exportAs(loaded.summary.writeBack);
        entry.result = { name: written.suggestedName, bytes: written.bytes, format: written.format, writtenFormat: written.writtenFormat };
        entry.status = 'filled';
        entry.error = null;
        outcome.shown = i === shown ? { loaded, filled } : null;
        outcome.done++;
        outcome.samplesFilled += filled.report.samplesFilled;
        outcome.samplesMissing += filled.report.samplesMissing;
      } catch (e) {
        if (e instanceof CancelledError) throw e;
        entry.status = 'error';
        entry.error = e.message;
        outcome.failed++;
        messages.fromError('Could not fill', entry.name, e);
      }
    } catch (e) {
      if (e instanceof CancelledError) e.done = outcome.done;
      throw e;
    } finally {
      onFile();
    }
  }
  return outcome;
}

// "4 written (120 of 300 missing samples filled), 1 could not be read. Use “Download all” for the results."
export function batchSummary({ done, failed, unread, samplesFilled = 0, samplesMissing = 0 }) {
  const problems = [failed ? `${failed} could not be filled` : '', unread ? `${unread} could not be read` : ''].filter(Boolean).join(', ');
  const written = `${done} written${done ? ` (${samplesFilled} of ${samplesMissing} missing samples filled)` : ''}`;
  return `${written}${problems ? `, ${problems}` : ''}.${done ? ' Use “Download all” for the results.' : ''}`;
}
