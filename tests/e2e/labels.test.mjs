// Labels (actor, style, take) under the user's control in the Files panel: the rule chosen from the
// common layouts (style_actor_take, actor_style_take, a template or regular expression, a folder per
// style, a CSV label file) is applied by the C++ rules the CLI uses; the parsed labels show in the
// table and can be edited there; the analysis uses them. The file names are made by the test.
import { test, before, after } from 'node:test';
import assert from 'node:assert/strict';
import { mkdtempSync, mkdirSync, writeFileSync, rmSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { startApp, stopApp, openApp, clearApp, dropFiles, screenshot } from '../support/browser.mjs';
import { loadWasm } from '../support/wasm.mjs';

let server;
let browser;
let walks; // ten demo walks: 2 actors x 5 styles x 1 take, {actor, style, take, text}
let folder;
before(async () => {
  ({ server, browser } = await startApp());
  const wasm = await loadWasm();
  const demo = { actors: 2, takes: 1 };
  walks = wasm.demoCorpusLayout(demo).map((t, i) => ({ ...t, text: wasm.generateDemoFile(demo, i).text }));
  folder = mkdtempSync(join(tmpdir(), 'anechoic-labels-'));
});
after(async () => {
  await stopApp({ server, browser });
  rmSync(folder, { recursive: true, force: true });
});

const pad = (n, width) => String(n).padStart(width, '0');

/** The labels shown in the table, per file name: "actor/style/take". */
async function shownLabels(page) {
  return page.locator('#file-table tbody tr[data-id]').evaluateAll((rows) => Object.fromEntries(rows.map((row) => [
    row.querySelector('td.name button').textContent,
    ['actor', 'style', 'take'].map((f) => row.querySelector(`input.label-${f}`).value).join('/'),
  ])));
}

async function applyRule(page, kind, pattern) {
  await page.selectOption('#label-kind', kind);
  if (pattern !== undefined) await page.fill('#label-pattern', pattern);
  await page.click('#label-apply');
  await page.waitForFunction(() => document.getElementById('label-status').textContent !== '');
  return page.textContent('#label-status');
}

test('style_actor_take names (neutral_01_000.bvh): the default guess is wrong, the chosen rule right, the analysis uses it', async () => {
  const { page, errors } = await openApp(browser, server.url);
  await clearApp(page);
  const files = walks.map((w) => ({ name: `${w.style}_${pad(w.actor, 2)}_${pad(w.take - 1, 3)}.bvh`, text: w.text }));
  await dropFiles(page, 'body', files);
  await page.waitForFunction(() => /^10 files: 10 loaded/.test(document.getElementById('file-summary').textContent), null, { timeout: 60_000 });
  // The default guess reads <actor>_<style>_<take>: style "01", the bug of issue 17 item 4.
  assert.equal((await shownLabels(page))['neutral_01_000.bvh'], 'neutral/01/000');
  assert.match(await applyRule(page, 'style_actor_take'), /^10 of 10 files labelled\.$/);
  const labels = await shownLabels(page);
  for (const w of walks) assert.equal(labels[`${w.style}_${pad(w.actor, 2)}_${pad(w.take - 1, 3)}.bvh`], `${pad(w.actor, 2)}/${w.style}/${pad(w.take - 1, 3)}`);
  await screenshot(page, '#files-panel', 'labels-1-style-actor-take');

  // Edited in place: one file's take.
  const take = page.getByLabel('take label of sad_02_000.bvh');
  await take.fill('007');
  await take.press('Enter');
  await take.blur();
  await page.waitForFunction(() => [...document.querySelectorAll('#file-table input.label-take')].some((i) => i.value === '007'));
  assert.equal((await shownLabels(page))['sad_02_000.bvh'], '02/sad/007');

  // The analysis sees these styles: an emotion model over happy, angry, sad, fearful against neutral.
  await page.click('#tab-analysis');
  await page.click('#run-analysis');
  await page.waitForFunction(() => Number(document.body.dataset.analysisDone ?? 0) >= 1 && document.body.dataset.analysis === 'idle', null, { timeout: 300_000 });
  await page.click('#tab-emotions');
  const words = await page.locator('.feature-words li').allTextContents();
  assert.deepEqual(words.map((w) => w.split(':')[0]).sort(), ['angry', 'fearful', 'happy', 'sad'], words.join('\n'));

  // A reload keeps the labels, the edit and the rule.
  const before = await shownLabels(page);
  await page.reload();
  await page.waitForFunction(() => document.body.dataset.session === 'restored', null, { timeout: 90_000 });
  await page.click('#tab-files');
  assert.deepEqual(await shownLabels(page), before);
  assert.equal(await page.inputValue('#label-kind'), 'style_actor_take');
  assert.deepEqual(errors, []);
  await page.close();
});

test('actor_style_take, a template, a regular expression; a bad rule changes nothing and says why', async () => {
  const { page, errors } = await openApp(browser, server.url);
  await clearApp(page);
  const some = walks.slice(0, 5);
  await dropFiles(page, 'body', [
    ...some.map((w) => ({ name: `a${pad(w.actor, 2)}_${w.style}_${w.take}.bvh`, text: w.text })),
    ...some.map((w) => ({ name: `p${w.actor}-${w.style}-T${w.take}.bvh`, text: w.text })),
  ]);
  await page.waitForFunction(() => /^10 files: 10 loaded/.test(document.getElementById('file-summary').textContent), null, { timeout: 60_000 });

  // actor_style_take labels the first five; the other five do not match (no '_'): no label, left out, as in the CLI.
  const status = await applyRule(page, 'actor_style_take');
  assert.match(status, /^5 of 10 files labelled\. 5 did not match: they have no label and are left out of the analysis/);
  let labels = await shownLabels(page);
  for (const w of some) {
    assert.equal(labels[`a${pad(w.actor, 2)}_${w.style}_${w.take}.bvh`], `a${pad(w.actor, 2)}/${w.style}/${w.take}`);
    assert.equal(labels[`p${w.actor}-${w.style}-T${w.take}.bvh`], '//');
  }
  assert.equal(await page.locator('#file-table .diagnostic.warning', { hasText: 'no label, not used in the analysis' }).count(), 5);
  assert.match(await page.textContent('#file-summary'), /^10 files: 10 loaded \(5 in use\), 5 without a label$/);
  await screenshot(page, '#files-panel', 'labels-2-unmatched');

  // A template: now the others match and the first five do not.
  assert.match(await applyRule(page, 'pattern', 'p{actor}-{style}-T{take}'), /^5 of 10 files labelled\./);
  labels = await shownLabels(page);
  for (const w of some) {
    assert.equal(labels[`p${w.actor}-${w.style}-T${w.take}.bvh`], `${w.actor}/${w.style}/${w.take}`);
    assert.equal(labels[`a${pad(w.actor, 2)}_${w.style}_${w.take}.bvh`], '//');
  }
  // A style typed in labels an unmatched file: it is used again.
  const style = page.getByLabel(`style label of a01_${some[0].style}_1.bvh`);
  await style.fill(some[0].style);
  await style.press('Enter');
  await page.waitForFunction(() => /\(6 in use\), 4 without a label$/.test(document.getElementById('file-summary').textContent));
  // A regular expression with named groups, matching both layouts.
  assert.match(await applyRule(page, 'pattern', String.raw`[ap](?<actor>\d+)[_-](?<style>[a-z]+)[_-]T?(?<take>\d+)`), /^10 of 10 files labelled\.$/);
  labels = await shownLabels(page);
  for (const w of some) assert.equal(labels[`p${w.actor}-${w.style}-T${w.take}.bvh`], `${w.actor}/${w.style}/${w.take}`);
  for (const w of some) assert.equal(labels[`a${pad(w.actor, 2)}_${w.style}_${w.take}.bvh`], `${pad(w.actor, 2)}/${w.style}/${w.take}`);

  // A regular expression without a style group: refused, with the reason; the labels stay.
  assert.match(await applyRule(page, 'pattern', String.raw`(?<actor>\d+)_.*`), /^Not applied: .*style/);
  assert.equal(await page.getAttribute('#label-pattern', 'aria-invalid'), 'true');
  assert.deepEqual(await shownLabels(page), labels);
  await screenshot(page, '#files-panel', 'labels-3-bad-pattern');
  assert.deepEqual(errors, []);
  await page.close();
});

test('a folder per style (opened with the folder picker) and a CSV label file', async () => {
  const some = walks.slice(0, 5);
  for (const w of some) {
    mkdirSync(join(folder, 'walks', w.style), { recursive: true });
    writeFileSync(join(folder, 'walks', w.style, `actor${w.actor}_${w.take}.bvh`), w.text);
  }
  const { page, errors } = await openApp(browser, server.url);
  await clearApp(page);
  await page.setInputFiles('#folder-input', join(folder, 'walks'));
  await page.waitForFunction(() => /^5 files: 5 loaded/.test(document.getElementById('file-summary').textContent), null, { timeout: 60_000 });
  assert.match(await applyRule(page, 'folder'), /^5 of 5 files labelled\.$/);
  let labels = await shownLabels(page);
  for (const w of some) assert.equal(labels[`walks/${w.style}/actor${w.actor}_${w.take}.bvh`], `actor${w.actor}/${w.style}/${w.take}`);

  // A label file names each file by the end of its path (the five share one base name); a file it does not name says so.
  const csv = ['file,actor,style,take', ...some.slice(0, 4).map((w, i) => `${w.style}/actor${w.actor}_${w.take}.bvh,person${i},mood${i},${i + 10}`)].join('\n');
  await page.selectOption('#label-kind', 'file');
  await page.setInputFiles('#label-file', { name: 'labels.csv', mimeType: 'text/csv', buffer: Buffer.from(csv) });
  await page.click('#label-apply');
  await page.waitForFunction(() => /labelled|Not applied/.test(document.getElementById('label-status').textContent));
  const status = await page.textContent('#label-status');
  labels = await shownLabels(page);
  if (/^Not applied/.test(status)) assert.fail(status);
  assert.match(status, /^4 of 5 files labelled\. 1 did not match: .*walks\/\w+\/actor1_1\.bvh: /);
  some.slice(0, 4).forEach((w, i) => assert.equal(labels[`walks/${w.style}/actor${w.actor}_${w.take}.bvh`], `person${i}/mood${i}/${i + 10}`));
  // A label file with a row naming no loaded file is refused with the row's line.
  await page.setInputFiles('#label-file', { name: 'wrong.csv', mimeType: 'text/csv', buffer: Buffer.from('file,style\nnobody.bvh,sad\n') });
  await page.click('#label-apply');
  await page.waitForFunction(() => /^Not applied/.test(document.getElementById('label-status').textContent));
  assert.match(await page.textContent('#label-status'), /wrong\.csv.*(line|row) 2/);
  assert.deepEqual(await shownLabels(page), labels);
  await screenshot(page, '#files-panel', 'labels-4-label-file');
  assert.deepEqual(errors, []);
  await page.close();
});
