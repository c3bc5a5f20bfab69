// The paper's figures drawn right, on 20 demo walks: the Emotions tab's heat map (Fig. 3) in its two
// views, switched by a labelled control (mouse and keyboard), saying the same numbers as the words
// and the data; Fig. 1 with PCA and FastICA both visible (they coincide by construction); Fig. 2 per
// source on a wrapped axis; and the figure exports: PNG and SVG of the whole figure at its full
// size (they used to save a 15 x 15 px legend swatch).
import { test, before, after } from 'node:test';
import assert from 'node:assert/strict';
import { readFile } from 'node:fs/promises';
import { PNG } from 'pngjs';
import { writeFileSync } from 'node:fs';
import { join } from 'node:path';
import { startApp, stopApp, openApp, clearApp, dropFiles, screenshot, changedFraction, artifactsDir, smallPlotText } from '../support/browser.mjs';
import { loadWasm } from '../support/wasm.mjs';

let server;
let browser;
let context;
let page;
let errors;
before(async () => {
  ({ server, browser } = await startApp());
  const wasm = await loadWasm();
  const demo = { actors: 2, takes: 2 };
  const files = wasm.demoCorpusLayout(demo).map((_, i) => wasm.generateDemoFile(demo, i));
  context = await browser.newContext({ acceptDownloads: true });
  ({ page, errors } = await openApp(context, server.url));
  await clearApp(page);
  await dropFiles(page, 'body', files);
  await page.waitForFunction(() => /^20 files: 20 loaded/.test(document.getElementById('file-summary').textContent), null, { timeout: 60_000 });
  await page.click('#tab-analysis');
  await page.click('#run-analysis');
  await page.waitForFunction(() => Number(document.body.dataset.analysisDone ?? 0) >= 1 && document.body.dataset.analysis === 'idle', null, { timeout: 300_000 });
});
after(async () => {
  await context?.close();
  await stopApp({ server, browser });
});

/** A screenshot of the window (what a person sees), into test-artifacts/. */
const saveShot = (buffer, name) => writeFileSync(join(artifactsDir, `${name}.png`), buffer);

/** Clicks a figure's export button; the download's file name and bytes. */
async function exportOf(title, kind) {
  const [download] = await Promise.all([page.waitForEvent('download'), page.getByRole('button', { name: `${kind} of ${title}`, exact: true }).click()]);
  return { name: download.suggestedFilename(), bytes: await readFile(await download.path()) };
}

/** The exported PNG decoded: its size and how much of it is not the background. */
function pngFacts(bytes) {
  const png = PNG.sync.read(bytes);
  const [r0, g0, b0] = png.data;
  let drawn = 0;
  const colours = new Set();
  for (let i = 0; i < png.data.length; i += 4) {
    const [r, g, b] = [png.data[i], png.data[i + 1], png.data[i + 2]];
    if (Math.max(Math.abs(r - r0), Math.abs(g - g0), Math.abs(b - b0)) > 24) drawn++;
    colours.add((r >> 3) * 1024 + (g >> 3) * 32 + (b >> 3));
  }
  return { width: png.width, height: png.height, drawn: drawn / (png.width * png.height), colours: colours.size };
}

/** The exported SVG parsed by the browser: its size and what it holds. */
function svgFacts(text) {
  return page.evaluate((source) => {
    const doc = new DOMParser().parseFromString(source, 'image/svg+xml');
    const root = doc.documentElement;
    return {
      error: doc.querySelector('parsererror')?.textContent ?? null,
      tag: root.tagName,
      width: Number(root.getAttribute('width')),
      height: Number(root.getAttribute('height')),
      rects: root.querySelectorAll('rect').length,
      paths: root.querySelectorAll('path').length,
      texts: [...root.querySelectorAll('text')].map((t) => t.textContent),
    };
  }, text);
}

/** The on-screen plot (the largest svg of the figure) at its own size. */
function plotSize(figureSelector) {
  return page.locator(`${figureSelector} svg`).evaluateAll((svgs) => svgs.map((s) => ({ width: Number(s.getAttribute('width')), height: Number(s.getAttribute('height')) }))
    .sort((a, b) => b.width * b.height - a.width * a.height)[0]);
}

/** Checks both exports of a figure: the full figure in PNG (2 px per CSS px) and a parseable SVG of the same size. */
async function checkExports(title, figureSelector, stem) {
  const plot = await plotSize(figureSelector);
  const svg = await exportOf(title, 'SVG');
  assert.match(svg.name, new RegExp(`^${stem}.*\\.svg$`));
  const s = await svgFacts(svg.bytes.toString('utf8'));
  assert.equal(s.error, null, 'the SVG does not parse');
  assert.equal(s.tag, 'svg');
  assert.ok(s.width >= plot.width && s.height > plot.height, `SVG ${s.width}x${s.height} is smaller than the plot ${plot.width}x${plot.height}`);
  assert.ok(s.texts.includes(title), 'the SVG lacks the title');
  const png = await exportOf(title, 'PNG');
  saveShot(png.bytes, `figures-export-${png.name.replace(/\.png$/, '')}`);
  assert.match(png.name, new RegExp(`^${stem}.*\\.png$`));
  const p = pngFacts(png.bytes);
  assert.equal(p.width, 2 * s.width, 'PNG width is not twice the figure width');
  assert.equal(p.height, 2 * s.height, 'PNG height is not twice the figure height');
  assert.ok(p.drawn > 0.03 && p.colours > 30, `the PNG is nearly empty: ${(100 * p.drawn).toFixed(1)}% drawn, ${p.colours} colours`);
  return { svg: s, png: p };
}

test('Fig. 3: amplitude view by default, the numbers of the words, the measurement beside them; both exports full size', async () => {
  await page.click('#tab-emotions');
  const figure = '#emotion-results figure.plot';
  assert.equal(await page.isChecked('#emotion-view-amplitude'), true);
  assert.equal(await page.textContent(`${figure} figcaption`), 'Amplitude change relative to neutral (Fig. 3)');
  const words = await page.locator('.feature-words li').allTextContents();
  const csv = (await exportOf('Amplitude change relative to neutral (Fig. 3)', 'CSV')).bytes.toString('utf8').trim().split('\n');
  const header = csv[0].split(',');
  const rows = csv.slice(1).map((line) => Object.fromEntries(line.split(',').map((v, i) => [header[i], v])));
  assert.equal(rows.length, 4 * 10, 'one row per style and DoF');
  // Every change quoted in words is the heat map's number for that style and joint.
  let quoted = 0;
  for (const line of words) {
    const [style, rest] = line.split(': ');
    for (const [, dof, pct] of rest.matchAll(/([\w.]+) amplitude ([+-][\d.]+)%/g)) {
      const row = rows.find((r) => r.style === style && r.joint === dof);
      assert.ok(row && row.zero === 'false', `${style} ${dof} is quoted but not in the heat map`);
      assert.ok(Math.abs(Number(row.changePercent) - Number(pct)) <= 0.5, `${style} ${dof}: words ${pct}%, heat map ${row.changePercent}`);
      quoted++;
    }
  }
  assert.ok(quoted >= 4, words.join('\n'));
  // The measurement on the data is there for every cell and drawn in brackets.
  assert.ok(rows.every((r) => Number.isFinite(Number(r.measuredChangePercent))), 'a cell lacks the measured change');
  const cellTexts = await page.locator(`${figure} svg text`).allTextContents();
  assert.ok(cellTexts.filter((t) => /^\([+-]?[\d.]+\)$/.test(t)).length === 40, 'not every cell shows the measured change');
  const shot = await screenshot(page, figure, 'figures-1-fig3-amplitude');
  const { svg } = await checkExports('Amplitude change relative to neutral (Fig. 3)', figure, 'emotion-amplitude_gamma-');
  assert.ok(svg.texts.includes('knee_l.flexion') && svg.texts.some((t) => /^\([+-]?[\d.]+\)$/.test(t)), 'the SVG lacks the axis or cell labels');
  assert.ok(svg.texts.includes('amplitude change (%)'), 'the SVG lacks the colour legend');

  // The other view, by a click on its label: C per joint and source, one row per source within each style.
  await page.getByLabel('Entries of C per joint and source (as the paper draws it)').check();
  assert.equal(await page.textContent(`${figure} figcaption`), 'Emotion matrix C per joint and source (Fig. 3)');
  const entries = await screenshot(page, figure, 'figures-2-fig3-entries');
  assert.ok(entries.height > shot.height, 'the C view is not taller (a row per source)');
  const entryCsv = (await exportOf('Emotion matrix C per joint and source (Fig. 3)', 'CSV')).bytes.toString('utf8').trim().split('\n');
  assert.equal(entryCsv.length - 1, 4 * 10 * 3, 'one row per style, DoF and source');
  const c = await checkExports('Emotion matrix C per joint and source (Fig. 3)', figure, 'emotion-matrix-C_gamma-');
  for (const label of ['s1', 's2', 's3', 'angry', 'sad']) assert.ok(c.svg.texts.includes(label), `the C export lacks "${label}"`);

  // γ keeps the chosen view; the keyboard switches back (arrow keys in the radio group).
  await page.locator('#gamma').fill('0');
  assert.equal(await page.textContent(`${figure} figcaption`), 'Emotion matrix C per joint and source (Fig. 3)');
  await page.focus('#emotion-view-entries');
  await page.keyboard.press('ArrowUp');
  assert.equal(await page.isChecked('#emotion-view-amplitude'), true);
  assert.equal(await page.textContent(`${figure} figcaption`), 'Amplitude change relative to neutral (Fig. 3)');
  const sparse = await screenshot(page, figure, 'figures-3-fig3-amplitude-gamma-max');
  assert.ok(changedFraction(shot, sparse) > 0.01 || shot.height !== sparse.height, 'γ = γmax did not change the heat map');
  assert.deepEqual(errors, []);
});

test('every figure exports whole: the sources plot (a swatch legend) and the weights (a ramp legend)', async () => {
  await page.click('#tab-analysis');
  const sources = '#analysis-results figure.plot:has(figcaption:text-matches("^Source signals"))';
  const s = await checkExports('Source signals (anechoic)', sources, 'sources_anechoic_paper_n3');
  // The swatches are in the file, each with its label, beside the plot's lines.
  for (const label of ['s1', 's2', 's3']) assert.ok(s.svg.texts.includes(label), `the legend entry ${label} is missing`);
  assert.ok(s.svg.paths >= 3, 'the source lines are missing');
  const weights = '#analysis-results figure.plot:has(figcaption:text-matches("^Mean weights"))';
  const w = await checkExports('Mean weights (anechoic)', weights, 'weights_anechoic_paper_n3');
  assert.ok(w.svg.texts.includes('weight'), 'the colour legend is missing');
  assert.deepEqual(errors, []);
});

/** Pixels of `image` within `tolerance` of the colour `hex` (max over channels). */
function pixelsOf(image, hex, tolerance = 40) {
  const [r, g, b] = [1, 3, 5].map((k) => parseInt(hex.slice(k, k + 2), 16));
  let count = 0;
  for (let i = 0; i < image.data.length; i += 4) {
    if (Math.max(Math.abs(image.data[i] - r), Math.abs(image.data[i + 1] - g), Math.abs(image.data[i + 2] - b)) <= tolerance) count++;
  }
  return count;
}

test('Fig. 1: PCA and FastICA both visible (dashed line and squares over solid line and circles), and why they coincide', async () => {
  await page.click('#tab-analysis');
  await page.waitForFunction(() => document.body.dataset.sweep === 'done', null, { timeout: 420_000 });
  const figure = '#sweep-figure figure.plot';
  assert.match(await page.textContent(`${figure} .help`), /PCA and FastICA give the same VAF by construction: FastICA only rotates the subspace/);
  const csv = (await exportOf('Explained variance vs number of sources (Fig. 1)', 'CSV')).bytes.toString('utf8').trim().split('\n').slice(1).map((l) => l.split(','));
  const vaf = (method, n) => Number(csv.find(([m, k]) => m === method && Number(k) === n)?.[2]);
  for (let n = 1; n <= 8; ++n) assert.ok(Math.abs(vaf('PCA', n) - vaf('FastICA', n)) < 1e-6, `n = ${n}: PCA ${vaf('PCA', n)}, FastICA ${vaf('FastICA', n)}`);
  // In the DOM: four lines, FastICA's dashed; hollow markers of four shapes.
  const lines = await page.locator(`${figure} svg g[aria-label=line] path`).evaluateAll((paths) => paths.map((p) => ({
    stroke: p.getAttribute('stroke') ?? p.parentElement.getAttribute('stroke'), dash: p.getAttribute('stroke-dasharray') ?? p.parentElement.getAttribute('stroke-dasharray') })));
  assert.equal(lines.length, 4, JSON.stringify(lines));
  assert.equal(lines.filter((l) => l.dash).length, 1, 'exactly one (FastICA) line is dashed');
  assert.equal(lines.find((l) => l.dash).stroke, '#e69f00');
  // In the pixels: PCA's blue and FastICA's orange both show, where the two curves lie on each other.
  const plot = await screenshot(page, `${figure} svg >> nth=-1`, 'figures-6-fig1-vaf');
  const blue = pixelsOf(plot, '#56b4e9');
  const orange = pixelsOf(plot, '#e69f00');
  assert.ok(blue > 150 && orange > 150, `PCA ${blue} px, FastICA ${orange} px`);
  const legend = await page.locator(`${figure} [class$="-swatch"]`).allTextContents();
  assert.deepEqual(legend, ['PCA', 'FastICA', 'anechoic', 'anechoic, positive']);
  await checkExports('Explained variance vs number of sources (Fig. 1)', figure, 'vaf-vs-sources_paper');
  assert.deepEqual(errors, []);
});

test('Fig. 2: delays of every source per joint, drawn around each joint\'s circular mean', async () => {
  await page.click('#tab-analysis');
  const figure = '#analysis-results figure.plot:has(figcaption:text-matches("^Delays"))';
  assert.equal(await page.textContent(`${figure} figcaption`), 'Delays per joint and source (Fig. 2)');
  await screenshot(page, figure, 'figures-7-fig2-delays');
  const csv = (await exportOf('Delays per joint and source (Fig. 2)', 'CSV')).bytes.toString('utf8').trim().split('\n');
  const header = csv[0].split(',');
  const rows = csv.slice(1).map((line) => Object.fromEntries(line.split(',').map((v, i) => [header[i], v])));
  assert.deepEqual([...new Set(rows.map((r) => r.source))].sort(), ['s1', 's2', 's3']);
  // Drawn at the same circular delay (an integer number of cycles away), within half a cycle of the joint's other trials.
  const groups = new Map();
  for (const r of rows) {
    const shift = Number(r.drawnAt) - Number(r.delayCycles);
    assert.ok(Math.abs(shift - Math.round(shift)) < 1e-9, `${r.dof} ${r.source}: drawn at ${r.drawnAt}, delay ${r.delayCycles}`);
    const key = `${r.dof} ${r.source}`;
    groups.set(key, [...(groups.get(key) ?? []), Number(r.drawnAt)]);
  }
  for (const [key, list] of groups) assert.ok(Math.max(...list) - Math.min(...list) < 1, `${key} spans a cycle or more`);
  // Source 1's timing is reproducible: on these 20 walks every joint's s1 delays lie within
  // 0.2 cycles (measured 0.08-0.17); those of s2 and s3 vary more (up to 0.98), with the style.
  for (const [key, list] of groups) if (key.endsWith(' s1')) assert.ok(Math.max(...list) - Math.min(...list) < 0.2, `${key} spans ${Math.max(...list) - Math.min(...list)} cycles`);
  // One facet per source, each with its dots and one mean bar per joint.
  assert.equal(await page.locator(`${figure} svg g[aria-label=dot] circle`).count(), rows.length);
  assert.equal(await page.locator(`${figure} svg g[aria-label=tick] line`).count(), groups.size);
  await checkExports('Delays per joint and source (Fig. 2)', figure, 'delays_anechoic_paper_n3');
  assert.deepEqual(errors, []);
});

test('text in every plot at least 14 px on screen (the plots are not scaled down to fit), at 1280x720 and 390x740', async () => {
  for (const [width, height] of [[1280, 720], [390, 740]]) {
    await page.setViewportSize({ width, height });
    for (const tab of ['tab-analysis', 'tab-emotions']) {
      await page.click(`#${tab}`);
      const shown = await page.locator('figure.plot').evaluateAll((figures) => figures.filter((f) => f.getClientRects().length).length);
      assert.ok(shown >= (tab === 'tab-analysis' ? 4 : 1), `${width}x${height} ${tab}: ${shown} plots shown`);
      assert.deepEqual(await smallPlotText(page), [], `${width}x${height} ${tab}: plot text under 14 px`);
    }
  }
  // A heat map wider than its column scrolls in its own box, a Tab stop with a name while it does.
  await page.click('#tab-emotions');
  const box = await page.$eval('#emotion-results .plot-picture', (s) => ({ wide: s.scrollWidth > s.clientWidth + 1, tab: s.tabIndex, label: s.getAttribute('aria-label') }));
  assert.deepEqual(box, { wide: true, tab: 0, label: 'Amplitude change relative to neutral (Fig. 3) (scrolls sideways)' });
  await page.setViewportSize({ width: 1280, height: 720 });
  assert.deepEqual(errors, []);
});

test('the Emotions tab at a small window: the switch and the heat map are there', async () => {
  await page.setViewportSize({ width: 390, height: 740 });
  await page.click('#tab-emotions');
  await page.getByLabel('Amplitude change per joint (as the words say it)').waitFor();
  await page.locator('#emotion-results fieldset').scrollIntoViewIfNeeded();
  await saveShot(await page.screenshot(), 'figures-8-emotions-390x740');
  await page.setViewportSize({ width: 1280, height: 720 });
  await page.locator('#emotion-results fieldset').scrollIntoViewIfNeeded();
  await saveShot(await page.screenshot(), 'figures-9-emotions-1280x720');
  assert.deepEqual(errors, []);
});
