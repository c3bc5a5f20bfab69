// Keyboard and screen readers: a skip link takes the keyboard to "Analyse the walks" in one Tab
// and Enter; every Tab stop shows its focus; "Open BVH files…", "Open folder…" and "Load model…"
// are Tab stops; the workflow tabs follow the WAI-ARIA tabs pattern (arrows, Home, End); and
// axe-core finds no serious or critical violation on any tab, before and after a model is loaded.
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
  return { name: el.id || `${el.tagName.toLowerCase()} “${(el.textContent || el.getAttribute('aria-label') || el.name || '').trim().slice(0, 30)}”`, id: el.id, visible: onScreen && ring };
});

test('keyboard: skip link to the main action, the file pickers and model loading are Tab stops, focus always visible', async () => {
  const { page, errors } = await openApp(app.browser, app.server.url, { width: 1280, height: 720 });
  // Every Tab stop of the page from its start, once round: focus is visible on each.
  const stops = [];
  for (let n = 0; n < 1500; ++n) {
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
