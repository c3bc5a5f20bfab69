// Keyboard and screen readers: a skip link takes the keyboard to "Analyse the walks" in one Tab
// and Enter; every Tab stop shows its focus; "Open BVH files…", "Open folder…" and "Load model…"
// are Tab stops, the last within a few dozen presses (the 195-row file table is one Tab stop, a
// WAI-ARIA grid with arrow keys inside); the workflow tabs follow the WAI-ARIA tabs pattern; and
// axe-core finds no serious or critical violation on any tab, before and after a model is loaded;
// with the system's reduced-motion setting the walker waits for Play.
import { test, before, after } from 'node:test';
import assert from 'node:assert/strict';
import { readFileSync } from 'node:fs';
import { createRequire } from 'node:module';
import { startApp, stopApp, openApp } from '../support/browser.mjs';
import { loadWasm, smallDemoModelJson } from '../support/wasm.mjs';

const axeSource = readFileSync(createRequire(import.meta.url).resolve('axe-core/axe.min.js'), 'utf8');

let app;
let modelText;
before(async () => {
  app = await startApp();
  const wasm = await loadWasm();
  modelText = smallDemoModelJson(wasm);
});
after(() => stopApp(app));

/** The focused element: its id (or tag and text) and whether a person can see the focus on it. */
const focused = (page) => page.evaluate(() => {
  const el = document.activeElement;
  if (!el || el === document.body) return { name: 'body', visible: false };
  const style = getComputedStyle(el);
  const box = el.getBoundingClientRect();
  const onScreen = box.width > 0 && box.height > 0 && box.bottom > 0 && box.right > 0 && box.top < innerHeight && box.left < innerWidth;
  const ring = style.outlineStyle !== 'none' && parseFloat(style.outlineWidth) >= 2;
  return { name: el.id || `${el.tagName.toLowerCase()} “${(el.textContent || el.getAttribute('aria-label') || el.name || '').trim().slice(0, 30)}”`, id: el.id, visible: onScreen && ring,
    inFileTable: Boolean(el.closest('#file-table')), label: el.getAttribute('aria-label') ?? el.textContent.trim() };
});

/** The file table: one Tab stop, arrow keys between cells (WAI-ARIA grid), Enter edits a label. */
async function checkFileGrid(page) {
  await page.waitForFunction(() => /^195 files/.test(document.getElementById('file-summary').textContent));
  assert.equal(await page.getAttribute('#file-table', 'role'), 'grid');
  const first = await page.$eval('#file-table tbody tr', (row) => row.querySelector('[tabindex="0"]').getAttribute('aria-label'));
  assert.match(first, /^use .*\.bvh in the analysis$/);
  await page.focus('#file-table [tabindex="0"]');
  const at = () => focused(page);
  const path = [];
  for (const key of ['ArrowRight', 'ArrowRight', 'ArrowDown', 'ArrowDown', 'End', 'Home', 'PageDown', 'Control+End', 'Control+Home']) {
    await page.keyboard.press(key);
    const stop = await at();
    assert.ok(stop.inFileTable && stop.visible, `${key}: focus left the table or is not visible (${stop.name})`);
    path.push(stop.label);
  }
  const names = await page.$$eval('#file-table tbody tr[data-id] td.name button', (b) => b.map((x) => x.textContent));
  assert.equal(path[0], names[0], 'ArrowRight: the file name');
  assert.equal(path[1], `actor label of ${names[0]}`, 'ArrowRight: the actor');
  assert.equal(path[2], `actor label of ${names[1]}`, 'ArrowDown: the same column, next row');
  assert.equal(path[3], `actor label of ${names[2]}`);
  assert.match(path[4], /^\d+$|^none$|^…$/, 'End: the last cell (cycles)');
  assert.equal(path[5], `use ${names[2]} in the analysis`, 'Home: the row\'s first cell');
  assert.equal(path[6], `use ${names[12]} in the analysis`, 'Page Down: 10 rows on');
  assert.match(path[7], /^\d+$|^none$|^…$/, 'Control+End: the last row\'s last cell');
  assert.equal(path[8], `use ${names[0]} in the analysis`, 'Control+Home: the first cell');
  // Tab leaves the table; Shift+Tab comes back to the cell left.
  await page.keyboard.press('Tab');
  assert.equal((await at()).inFileTable, false);
  await page.keyboard.press('Shift+Tab');
  assert.equal((await at()).label, `use ${names[0]} in the analysis`);
  // A label edited from the keyboard: to the style field, Enter, type, Enter keeps it.
  for (const key of ['ArrowRight', 'ArrowRight', 'ArrowRight']) await page.keyboard.press(key);
  assert.equal((await at()).label, `style label of ${names[0]}`);
  await page.keyboard.press('Enter');
  await page.keyboard.press('End'); // editing: the caret moves, the focus stays
  assert.equal((await at()).label, `style label of ${names[0]}`);
  await page.keyboard.type('x');
  await page.keyboard.press('Enter');
  await page.waitForFunction((name) => [...document.querySelectorAll('#file-table tbody tr[data-id]')]
    .find((r) => r.querySelector('td.name button').textContent === name)?.querySelector('input.label-style').value.endsWith('x'), names[0]);
  // The rows were drawn again: the focus is still on that field, and the arrows move again.
  assert.equal((await at()).label, `style label of ${names[0]}`);
  await page.keyboard.press('ArrowDown');
  assert.equal((await at()).label, `style label of ${names[1]}`);
}

test('keyboard: skip link to the main action, the file pickers and model loading are Tab stops, the file table one of them (arrow keys inside), focus always visible', async () => {
  const { page, errors } = await openApp(app.browser, app.server.url, { width: 1280, height: 720 });
  // Every Tab stop of the page from its start, once round: focus is visible on each.
  const stops = [];
  for (let n = 0; n < 200; ++n) {
    await page.keyboard.press('Tab');
    const stop = await focused(page);
    if (stop.name === 'body') continue; // between the last stop and the first again
    if (stops.length && stop.name === stops[0].name) break;
    stops.push(stop);
  }
  const presses = (id) => stops.findIndex((s) => s.id === id) + 1;
  // The first Tab stop is the skip link, shown when focused.
  assert.match(stops[0].name, /Skip to the main action/);
  const hidden = stops.filter((s) => !s.visible).map((s) => s.name);
  assert.deepEqual(hidden, [], 'Tab stops without visible focus');
  for (const [id, limit] of [['open-files', 5], ['open-folder', 6], ['presenter-mode', 8]]) {
    assert.ok(presses(id) > 0 && presses(id) <= limit, `${id}: ${presses(id)} Tab presses from the start (at most ${limit})`);
  }
  for (const id of ['load-model', 'styles-analyse', 'tab-files', 'play', 'scrubber', 'export-video']) assert.ok(presses(id) > 0, `${id} is not a Tab stop`);
  // The file table (195 demo walks, about 10 controls and cells each) is one Tab stop.
  assert.equal(stops.filter((s) => s.inFileTable).length, 1, 'Tab stops inside the file table');
  assert.ok(presses('load-model') <= 60, `load-model: ${presses('load-model')} Tab presses from the start (at most 60)`);
  assert.ok(presses('open-files') < presses('tab-files') && presses('tab-files') < presses('styles-analyse') && presses('styles-analyse') < presses('load-model'),
    'Tab order: page tools, the workflow tabs, then the sliders and exports');
  // Focus is back on the skip link: Enter lands on "Analyse the walks" (1 Tab and Enter from the start).
  assert.match(await page.evaluate(() => document.activeElement.textContent), /Skip to the main action/);
  await page.keyboard.press('Enter');
  const analyse = await focused(page);
  assert.equal(analyse.id, 'styles-analyse', 'the skip link did not reach "Analyse the walks"');
  assert.ok(analyse.visible);
  console.log([`${stops.length} Tab stops in all`, ...['open-files', 'open-folder', 'tab-files', 'styles-analyse', 'load-model', 'play']
    .map((id) => `${id}: ${presses(id)} Tab presses from the start`), 'styles-analyse with the skip link: 1 Tab + Enter'].join('\n'));
  await checkFileGrid(page);
  assert.deepEqual(errors, []);
  await page.close();
});

test('workflow tabs: arrow keys, Home and End move the selection and the focus (WAI-ARIA tabs)', async () => {
  const { page, errors } = await openApp(app.browser, app.server.url, { width: 1280, height: 720 });
  await page.focus('#tab-files');
  const selected = () => page.evaluate(() => ({
    tab: document.querySelector('[role=tab][aria-selected=true]').id,
    focus: document.activeElement.id,
    panels: [...document.querySelectorAll('[role=tabpanel]')].filter((p) => !p.hidden).map((p) => p.id),
  }));
  for (const [key, tab, panel] of [['ArrowRight', 'tab-analysis', 'analysis-panel'], ['ArrowRight', 'tab-emotions', 'emotions-panel'],
    ['End', 'tab-stimuli', 'stimuli-panel'], ['ArrowRight', 'tab-files', 'files-panel'], ['ArrowLeft', 'tab-stimuli', 'stimuli-panel'],
    ['Home', 'tab-files', 'files-panel']]) {
    await page.keyboard.press(key);
    assert.deepEqual(await selected(), { tab, focus: tab, panels: [panel] }, key);
  }
  // One Tab stop for the tab list: Tab from the selected tab leaves it.
  await page.keyboard.press('Tab');
  assert.notEqual(await page.evaluate(() => document.activeElement.getAttribute('role')), 'tab');
  assert.deepEqual(errors, []);
  await page.close();
});

async function audit(page) {
  if (!(await page.evaluate(() => typeof window.axe !== 'undefined'))) await page.addScriptTag({ content: axeSource });
  return page.evaluate(async () => {
    const result = await window.axe.run(document, { resultTypes: ['violations'] });
    return result.violations.map((v) => ({ id: v.id, impact: v.impact, nodes: v.nodes.length, target: v.nodes[0]?.target.join(' ') }));
  });
}

test('reduced motion (the system asks for it, as these pages do): the walker waits for Play and says why', async () => {
  const { page, errors } = await openApp(app.browser, app.server.url, { width: 1280, height: 720 });
  await page.waitForFunction(() => document.body.dataset.loaded && !document.getElementById('play').disabled);
  assert.equal(await page.textContent('#play'), 'Play');
  assert.equal(await page.getAttribute('#play', 'aria-pressed'), 'false');
  assert.equal(await page.textContent('#paused-note'), 'Paused because your system asks for reduced motion: press Play to walk.');
  assert.equal(await page.isVisible('#paused-note'), true);
  const frame = () => page.textContent('#frame-label');
  const still = await frame();
  await page.waitForTimeout(500);
  assert.equal(await frame(), still, 'the walker moved before Play');
  await page.click('#play');
  assert.equal(await page.textContent('#play'), 'Pause');
  assert.equal(await page.isVisible('#paused-note'), false);
  await page.waitForFunction((f) => document.getElementById('frame-label').textContent !== f, still, { timeout: 5000 });
  assert.deepEqual(errors, []);
  await page.close();
});

test('axe-core: no serious or critical violation on any tab, with and without a model', async () => {
  // The page's CSP allows only its own scripts: the audit's script is let in for this test.
  const context = await app.browser.newContext({ bypassCSP: true });
  const { page, errors } = await openApp(context, app.server.url, { width: 1280, height: 720 });
  const seen = [];
  for (const stage of ['demo loaded', 'model loaded']) {
    if (stage === 'model loaded') {
      await page.setInputFiles('#model-input', { name: 'model.json', mimeType: 'application/json', buffer: Buffer.from(modelText) });
      await page.waitForFunction(() => document.getElementById('status').textContent === 'Loaded the model model.json');
    }
    for (const tab of ['tab-files', 'tab-analysis', 'tab-emotions', 'tab-compare', 'tab-stimuli']) {
      await page.click(`#${tab}`);
      const violations = await audit(page);
      for (const v of violations) seen.push(`${stage}, ${tab}: ${v.impact} ${v.id} (${v.nodes} nodes, e.g. ${v.target})`);
      const bad = violations.filter((v) => v.impact === 'serious' || v.impact === 'critical');
      assert.deepEqual(bad, [], `${stage}, ${tab}: serious or critical axe violations`);
    }
  }
  // The phone layout (one column) and the larger-text mode, too.
  await page.setViewportSize({ width: 390, height: 844 });
  await page.click('#presenter-mode');
  for (const tab of ['tab-files', 'tab-analysis', 'tab-emotions', 'tab-compare', 'tab-stimuli']) {
    await page.click(`#${tab}`);
    const violations = await audit(page);
    for (const v of violations) seen.push(`390x844 larger text, ${tab}: ${v.impact} ${v.id} (${v.nodes} nodes, e.g. ${v.target})`);
    assert.deepEqual(violations.filter((v) => v.impact === 'serious' || v.impact === 'critical'), [], `390x844, ${tab}: serious or critical axe violations`);
  }
  console.log(seen.length ? seen.join('\n') : 'axe: no violations of any impact on any tab (1280x720, and 390x844 with larger text)');
  assert.deepEqual(errors, []);
  await context.close();
});
