// The fill options panel, with the real engine: for every method, the options the page sends when nobody touched
// the panel are exactly the engine's defaults, typed as its option table says (a checkbox read back as false,
// or a number sent as text, would fill with other settings than the CLI's defaults without anyone noticing).
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { openPage, engineBuilt, siteAndBrowser } from './helpers.mjs';

const built = engineBuilt();
const env = siteAndBrowser(built);

test('untouched, the options panel sends every method exactly the engine\'s typed defaults', { skip: built ? false : 'build/web has no engine: run tools/build-web' }, async () => {
  const { page, context, errors } = await openPage(env.browser, `${env.server.url}index.html`);
  assert.equal(await page.evaluate(() => window.gapfill.state.engine), 'ready');
  const ready = await page.evaluate(() => window.gapfill.state.ready);
  const applies = (o, method) => o.name !== 'method' && String(o.methods || 'all').split(/[,\s]+/).some((m) => m === 'all' || m === method);
  let bools = 0;
  for (const { name: method } of ready.methods) {
    await page.selectOption('#method', method);
    const sent = await page.evaluate(() => window.gapfill.fillOptions());
    const expected = { method };
    for (const o of ready.options.filter((x) => applies(x, method))) {
      expected[o.name] = o.default;
      if (o.type === 'bool') bools += 1;
    }
    assert.deepEqual(sent, expected, `method ${method}`);
  }
  assert.ok(bools >= 1, 'some method reads a bool option (gomes2021: bidirectional), so checkboxes were checked');
  assert.deepEqual(errors, []);
  await context.close();
});
