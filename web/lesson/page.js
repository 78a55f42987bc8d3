// lesson.html: the guided lesson as a page of its own, on the demo trial (build/web/demo.c3d, made by
// gapfill-synth), with its own engine worker (worker.js beside the page, as the main view's).
import { createLesson } from './lesson.js';

const configEl = document.getElementById('gapfill-config');
const config = configEl ? JSON.parse(configEl.textContent) : {};

const lesson = createLesson({
  host: document.getElementById('lesson-root'),
  standalone: true,
  createWorker: () => new Worker(new URL('./worker.js', document.baseURI), { type: 'module', name: 'gapfill lesson engine' }),
  async demo() {
    if (!config.demo) return null;
    const r = await fetch(config.demo);
    return r.ok ? { name: 'demo-walker.c3d', bytes: new Uint8Array(await r.arrayBuffer()) } : null;
  },
});
lesson.openDemo();
