// The Compare tab like a person uses it: ten demo walks dropped, analysed, one trial picked; the
// view then plays three labelled walkers (recorded, anechoic, PCA) side by side, each third of
// the view shows a figure, and the captions state each method's VAF for that trial. When the
// analysis used every cycle of a trial, a cycle picker chooses which of them is played.
import { test, before, after } from 'node:test';
import assert from 'node:assert/strict';
import { startApp, stopApp, openApp, clearApp, dropFiles, screenshot } from '../support/browser.mjs';
import { loadWasm } from '../support/wasm.mjs';

let server;
let browser;
before(async () => ({ server, browser } = await startApp()));
after(() => stopApp({ server, browser }));

// Fraction of the pixels in columns [from, to) of an image brighter than the background, grid and floor lines.
function figureFraction(image, from, to) {
  let bright = 0;
  for (let y = 0; y < image.height; ++y)
    for (let x = from; x < to; ++x) {
      const i = (y * image.width + x) * 4;
      if (Math.max(image.data[i], image.data[i + 1], image.data[i + 2]) > 120) bright++;
    }
  return bright / ((to - from) * image.height);
}

test('compare view: recorded, anechoic and PCA walkers of one trial side by side with their VAF', async () => {
  const wasm = await loadWasm();
  const demo = { actors: 2, takes: 1 };
  const files = wasm.demoCorpusLayout(demo).map((_, i) => wasm.generateDemoFile(demo, i));
  // A valid file too short for a gait cycle: listed, with the reason it gives no cycles.
  const [header, motion] = files[0].text.split(/MOTION\r?\n/);
  const [, frameTime, ...frames] = motion.trim().split(/\r?\n/);
  const short = { name: 'too_short.bvh', text: `${header}MOTION\nFrames: 12\n${frameTime}\n${frames.slice(0, 12).join('\n')}\n` };
  const { page, errors } = await openApp(browser, server.url, { motion: true }); // the walkers play side by side
  await clearApp(page);
  await dropFiles(page, 'body', [...files, short]);
  await page.waitForFunction(() => document.getElementById('file-summary').textContent.startsWith('11 files: 11 loaded'), null, { timeout: 60_000 });
  // The Cycles column fills in the background: a count per walk, "none" and the reason for the short file.
  await page.waitForFunction(() => [...document.querySelectorAll('#file-table td.cycles')].every((c) => c.textContent !== '…'), null, { timeout: 60_000 });
  const cycles = await page.locator('#file-table td.cycles').allTextContents();
  assert.equal(cycles.length, 11);
  for (const c of cycles.slice(0, 10)) assert.ok(Number(c) >= 2, cycles.join(', '));
  assert.equal(cycles[10], 'none');
  assert.match(await page.textContent('#file-table .diagnostic.warning'), /^too_short\.bvh: no usable gait cycle: ./);
  await screenshot(page, 'body', 'compare-0-files-with-cycles');

  await page.click('#tab-compare');
  assert.equal(await page.isDisabled('#compare-show'), true);
  assert.match(await page.textContent('#compare-empty'), /Run the analysis first/);

  await page.click('#tab-analysis');
  await page.click('#run-analysis');
  await page.waitForFunction(() => document.body.dataset.analysisDone === '1', null, { timeout: 300_000 });
  await page.waitForFunction(() => document.body.dataset.analysis === 'idle');

  await page.click('#tab-compare');
  const choices = await page.locator('#compare-trial option').allTextContents();
  assert.equal(choices.length, 10, choices.join('\n'));
  const angry = choices.findIndex((c) => /angry/.test(c));
  await page.selectOption('#compare-trial', { index: angry });
  // The analysis used each trial's middle cycle: that one cycle is the only choice.
  assert.deepEqual(await page.locator('#compare-cycle option').allTextContents(), ['Middle cycle']);
  assert.equal(await page.isDisabled('#compare-cycle'), true);
  await page.click('#compare-show');
  await page.waitForFunction(() => document.body.dataset.loaded === 'compare', null, { timeout: 30_000 });
  assert.match(await page.evaluate(() => document.body.dataset.compare), /angry/);

  const labels = await page.locator('.actor-label').allTextContents();
  assert.equal(labels.length, 3, labels.join(' | '));
  assert.equal(labels[0], 'Recorded');
  const [, anechoic] = labels[1].match(/^Anechoic, 3 sources\nVAF ([\d.]+)%$/).map(Number);
  const [, pca] = labels[2].match(/^PCA, 3 components\nVAF ([\d.]+)%$/).map(Number);
  assert.ok(anechoic > pca, labels.join(' | '));
  const rows = await page.locator('#compare-details tbody tr').allTextContents();
  assert.equal(rows.length, 3);
  assert.match(rows[1], new RegExp(`${anechoic.toFixed(2)}%`));

  // Captions stand over three different places, left to right.
  const boxes = await page.locator('.actor-label').evaluateAll((list) => list.map((l) => l.getBoundingClientRect().x + l.getBoundingClientRect().width / 2));
  assert.ok(boxes[0] < boxes[1] && boxes[1] < boxes[2], boxes.join(', '));

  await page.waitForTimeout(300);
  const view = await screenshot(page, '#viewport', 'compare-1-three-walkers');
  const third = Math.floor(view.width / 3);
  for (let k = 0; k < 3; ++k) {
    const fraction = figureFraction(view, k * third, (k + 1) * third);
    assert.ok(fraction > 0.004, `third ${k + 1} of the view is blank (${fraction})`);
  }
  // The walkers move in sync: a later frame differs.
  await page.waitForTimeout(400);
  const later = await screenshot(page, '#viewport', 'compare-2-three-walkers-later');
  assert.notDeepEqual(Buffer.from(later.data), Buffer.from(view.data));
  await page.click('button[data-view=front]');
  await page.waitForTimeout(200);
  await screenshot(page, 'body', 'compare-3-front-view-page');

  // Point lights at joints the user picks with the keyboard; the choice survives a reload and travels in the share link.
  await page.click('#play'); // pause: only the joint choice changes the picture
  await page.check('input[name=display][value=points]');
  await page.click('.point-joints summary');
  const jointBoxes = page.locator('#point-joint-list input[type=checkbox]');
  const total = await jointBoxes.count();
  assert.ok(total >= 20, `${total} joints listed`);
  const defaultChecked = await page.locator('#point-joint-list input:checked').count();
  assert.match(await page.textContent('#point-joint-count'), new RegExp(`\\(${defaultChecked} of ${total}\\)`));
  const allDots = await screenshot(page, '#viewport', 'compare-4-point-lights-default-joints');
  const checkedNames = await page.locator('#point-joint-list input:checked').evaluateAll((list) => list.map((b) => b.dataset.joint));
  const keep = checkedNames.filter((name) => /head|hand|foot|ankle|knee|elbow|wrist|leg|arm/i.test(name)).slice(0, 6);
  assert.ok(keep.length >= 4, checkedNames.join(', '));
  for (const name of checkedNames.filter((n) => !keep.includes(n))) {
    await page.focus(`#point-joint-list input[data-joint="${name}"]`);
    await page.keyboard.press('Space');
  }
  assert.equal(await page.locator('#point-joint-list input:checked').count(), keep.length);
  await page.waitForTimeout(150);
  const fewDots = await screenshot(page, '#viewport', 'compare-5-point-lights-chosen-joints');
  const brightAll = figureFraction(allDots, 0, allDots.width), brightFew = figureFraction(fewDots, 0, fewDots.width);
  assert.ok(brightFew > 0 && brightFew < 0.8 * brightAll, `dots: ${brightAll} -> ${brightFew}`);

  await page.click('#share-link');
  await page.waitForFunction(() => document.getElementById('share-output').dataset.link);
  const link = await page.locator('#share-output').getAttribute('data-link');
  // The model travels packed: a 5-style model of this size was 224 kB as deflated JSON.
  assert.ok(link.length < 20_000, `share link of ${link.length} characters`);
  await page.reload();
  await page.waitForFunction(() => document.body.dataset.session === 'restored', null, { timeout: 90_000 });
  await page.click('.point-joints summary');
  const restored = await page.locator('#point-joint-list input:checked').evaluateAll((list) => list.map((b) => b.dataset.joint));
  assert.deepEqual(restored, keep);

  const shared = await browser.newPage({ viewport: { width: 1280, height: 720 } });
  await shared.goto(link);
  await shared.waitForFunction(() => document.body.dataset.session === 'shared', null, { timeout: 60_000 });
  await shared.click('.point-joints summary');
  const sharedJoints = await shared.locator('#point-joint-list input:checked').evaluateAll((list) => list.map((b) => b.dataset.joint));
  assert.deepEqual(sharedJoints, keep);
  assert.equal(await shared.isChecked('input[name=display][value=points]'), true);
  await screenshot(shared, 'body', 'compare-6-shared-link-point-lights');
  await shared.close();
  assert.deepEqual(errors, []);
  await page.close();
});

test('compare view after an analysis of every cycle: the cycle picker lists the trial\'s cycles and plays the one chosen', async () => {
  const wasm = await loadWasm();
  const demo = { actors: 2, takes: 1 };
  const files = wasm.demoCorpusLayout(demo).map((_, i) => wasm.generateDemoFile(demo, i));
  const { page, errors } = await openApp(browser, server.url);
  await clearApp(page);
  await dropFiles(page, 'body', files);
  await page.waitForFunction(() => document.getElementById('file-summary').textContent.startsWith('10 files: 10 loaded'), null, { timeout: 60_000 });
  await page.waitForFunction(() => [...document.querySelectorAll('#file-table td.cycles')].every((c) => c.textContent !== '…'), null, { timeout: 60_000 });
  const keptCycles = (await page.locator('#file-table td.cycles').allTextContents()).map(Number);

  await page.getByRole('tab', { name: /Analyse/ }).click();
  await page.getByLabel('Cycles per trial').selectOption('every');
  await page.getByRole('button', { name: 'Analyse', exact: true }).click();
  await page.waitForFunction(() => document.body.dataset.analysisDone === '1', null, { timeout: 300_000 });
  await page.waitForFunction(() => document.body.dataset.analysis === 'idle');

  await page.getByRole('tab', { name: /Compare/ }).click();
  const trialPicker = page.getByLabel('Trial', { exact: true });
  const cyclePicker = page.getByLabel('Cycle', { exact: true });
  const choices = await trialPicker.locator('option').allTextContents();
  const angry = choices.findIndex((c) => /angry/.test(c));
  await trialPicker.selectOption({ index: angry });
  // One entry per cycle the file list counted for that walk (each became a row of the analysis).
  const count = keptCycles[angry];
  assert.ok(count >= 2, `${count} cycles`);
  assert.deepEqual(await cyclePicker.locator('option').allTextContents(), Array.from({ length: count }, (_, k) => `Cycle ${k + 1} of ${count}`));
  assert.equal(await cyclePicker.isEnabled(), true);
  // Another trial lists its own cycles.
  const other = choices.findIndex((c) => /sad/.test(c));
  await trialPicker.selectOption({ index: other });
  assert.equal(await cyclePicker.locator('option').count(), keptCycles[other]);
  await trialPicker.selectOption({ index: angry });

  const shown = [];
  for (let k = 0; k < count; ++k) {
    await cyclePicker.selectOption({ index: k });
    await page.getByRole('button', { name: 'Compare', exact: true }).click();
    await page.waitForFunction((n) => document.querySelector('#compare-details p.help')?.textContent.includes(`analysed cycle ${n} of`), k + 1, { timeout: 30_000 });
    const info = await page.locator('#compare-details p.help').first().textContent();
    const [, sample, total, cycle, start, end] = info.match(/analysed cycle (\d+) of (\d+) = gait cycle (\d+), frames (\d+)–(\d+)/).map(Number);
    assert.deepEqual([sample, total], [k + 1, count], info);
    assert.equal(String(cycle - 1), await page.evaluate(() => document.body.dataset.compareCycle));
    const labels = await page.locator('.actor-label').allTextContents();
    const [, anechoic] = labels[1].match(/^Anechoic, 3 sources\nVAF ([\d.]+)% \(this cycle\)$/).map(Number);
    assert.match(labels[2], /^PCA, 3 components\nVAF [\d.]+% \(this cycle\)$/);
    const heads = await page.locator('#compare-details thead th').allTextContents();
    assert.deepEqual(heads, ['Left to right', 'Trial VAF', 'Cycle VAF']);
    const anechoicCells = await page.locator('#compare-details tbody tr[data-method=anechoic] td').allTextContents();
    assert.equal(anechoicCells[2], `${anechoic.toFixed(2)}%`);
    shown.push({ cycle: String(cycle - 1), start, end, cycleVaf: anechoic, trialVaf: Number(anechoicCells[1].replace('%', '')) });
    if (k === 0) await screenshot(page, 'body', 'compare-7-every-cycle-first');
  }
  await screenshot(page, 'body', 'compare-8-every-cycle-last');
  // Each choice played another stretch of the recording, in order.
  for (let k = 1; k < count; ++k) assert.ok(shown[k].start > shown[k - 1].end - 1 && shown[k].cycle !== shown[k - 1].cycle, JSON.stringify(shown));
  // The trial's VAF pools its cycles' residuals and variances: it lies between the cycles' VAFs (to rounding).
  const cycleVafs = shown.map((s) => s.cycleVaf);
  assert.ok(new Set(shown.map((s) => s.trialVaf)).size === 1, JSON.stringify(shown));
  assert.ok(shown[0].trialVaf >= Math.min(...cycleVafs) - 0.005 && shown[0].trialVaf <= Math.max(...cycleVafs) + 0.005, JSON.stringify(shown));
  assert.deepEqual(errors, []);
  await page.close();
});
