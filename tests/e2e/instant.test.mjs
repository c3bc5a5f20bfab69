// Seconds, not minutes (#18 item 5): a first visit shows the demo corpus's default analysis that
// was computed when the page was built (dist/demo-analysis.json), saying so, with the sliders
// working at once and a live re-run one click away; an analysis run once is shown from this
// browser's cache when the same files and settings are analysed again, identical to the live run.
// Cheap: no live analysis of the demo corpus here (the shipped one is read; the cache is tested on
// 10 small demo walks).
import { test, before, after } from 'node:test';
import assert from 'node:assert/strict';
import { readFileSync } from 'node:fs';
import { fileURLToPath } from 'node:url';
import { startApp, stopApp, openApp, clearApp, dropFiles, screenshot, changedFraction, precomputedContext } from '../support/browser.mjs';
import { loadWasm } from '../support/wasm.mjs';
import { fromTypedJson } from '../../web/typed-json.js';
import { sweepRows } from '../../web/sweep-pool.js';

let app;
before(async () => (app = await startApp()));
after(() => stopApp(app));

const shipped = fromTypedJson(readFileSync(fileURLToPath(new URL('../../dist/demo-analysis.json', import.meta.url)), 'utf8'));

test('a first visit shows the precomputed demo analysis: sliders at once, said so, a live re-run one click away', async (t) => {
  const context = await precomputedContext(app.browser, { viewport: { width: 1280, height: 720 } });
  const page = await context.newPage();
  const errors = [];
  page.on('pageerror', (error) => errors.push(error.message));
  await page.goto(app.server.url);
  const angry = page.getByRole('slider', { name: 'angry', exact: true });
  await angry.waitFor({ timeout: 60_000 });
  const seconds = await page.evaluate(() => performance.now() / 1000);
  t.diagnostic(`open -> style sliders (precomputed analysis): ${seconds.toFixed(2)} s`);
  assert.equal(await page.evaluate(() => document.body.dataset.analysisOrigin), 'shipped');
  await page.getByText(/^Demo corpus \(195 walks\) with its precomputed analysis/).waitFor({ timeout: 60_000 });
  // The Analyse tab shows it and says what it is; the same numbers as the shipped file.
  await page.click('#tab-analysis');
  assert.match(await page.textContent('#analysis-status'), /precomputed when this page was built/);
  assert.match(await page.textContent('#analysis-provenance .provenance-text'), /^Computed from 195 demo walks with .*Precomputed when this page was built/);
  const summary = await page.textContent('#analysis-results .summary');
  assert.ok(summary.includes(`${(100 * shipped.summary.separation.vaf).toFixed(2)}%`), summary);
  assert.equal(await page.locator('#analysis-results figure.plot').count(), 3);
  assert.equal(await page.isVisible('#rerun-live'), true);
  assert.equal(await page.isVisible('#compute-sweep'), true, 'Fig. 1 is not offered');
  // The emotion features and the sliders work on it.
  await page.click('#tab-emotions');
  const words = await page.locator('.feature-words li').allTextContents();
  assert.ok(words.some((w) => /^angry: /.test(w)), words.join('\n'));
  await page.click('#play');
  const neutral = await screenshot(page, '#viewport', 'instant-1-precomputed-neutral');
  await angry.fill('1');
  await page.waitForFunction(() => document.body.dataset.synthStyles === 'angry-1.00');
  await page.waitForTimeout(100);
  assert.ok(changedFraction(neutral, await screenshot(page, '#viewport', 'instant-2-precomputed-angry')) > 0.002, 'the angry slider did not change the walker');
  // "Re-run live" starts a live fit (left when the page closes: a whole demo analysis is the workflow test's).
  await page.click('#tab-analysis');
  await page.click('#rerun-live');
  await page.waitForFunction(() => document.body.dataset.analysis === 'running', null, { timeout: 10_000 });
  assert.equal(await page.isVisible('#rerun-live'), false);
  await screenshot(page, 'body', 'instant-3-rerun-live');
  assert.deepEqual(errors, []);
  await context.close();
});

test('the same files and settings again: shown from the cache at once, equal to the live run; "Re-run live" fits again', async () => {
  const wasm = await loadWasm();
  const demo = { actors: 2, takes: 1 };
  const files = wasm.demoCorpusLayout(demo).map((_, i) => wasm.generateDemoFile(demo, i));
  // 3 cores reported: a pool of 2 sweep workers (one core is left to the page).
  const context = await app.browser.newContext({ viewport: { width: 1280, height: 720 } });
  await context.addInitScript(() => Object.defineProperty(Navigator.prototype, 'hardwareConcurrency', { get: () => 3 }));
  // Every worker the page makes, by script (the main fit's pool and Fig. 1 share theirs).
  await context.addInitScript(() => {
    const Original = Worker;
    window.__workersMade = [];
    window.Worker = class extends Original {
      constructor(url, options) {
        super(url, options);
        window.__workersMade.push(String(url).split('/').pop().split('?')[0]);
      }
    };
  });
  const { page, errors } = await openApp(context, app.server.url);
  await clearApp(page);
  await dropFiles(page, 'body', files);
  await page.waitForFunction(() => document.getElementById('file-summary').textContent.startsWith('10 files: 10 loaded'));
  const analyse = async () => {
    const done = Number(await page.evaluate(() => document.body.dataset.analysisDone ?? 0));
    await page.click('#run-analysis');
    await page.waitForFunction((n) => Number(document.body.dataset.analysisDone ?? 0) > n && document.body.dataset.analysis === 'idle', done, { timeout: 300_000 });
    return { origin: await page.evaluate(() => document.body.dataset.analysisOrigin), summary: await page.textContent('#analysis-results .summary') };
  };
  await page.click('#tab-analysis');
  const live = await analyse();
  assert.equal(live.origin, 'live');
  assert.equal(await page.isVisible('#rerun-live'), false);

  // Fig. 1 on a pool of workers (one per core, one fewer while the walker plays), drawn cell by cell: the
  // same numbers, to the bit, as one baselineSweep call over every cell under Node on the same X (item 1).
  await page.waitForFunction(() => document.body.dataset.sweep === 'done', null, { timeout: 300_000 });
  const workers = Number(await page.evaluate(() => document.body.dataset.sweepWorkers));
  assert.ok(workers === 2 || workers === 3, `Fig. 1 on ${workers} workers`);
  // The fit's 3 starts ran on 3 workers, and Fig. 1 reused them: no worker was made for it.
  assert.equal(await page.evaluate(() => document.body.dataset.fitWorkers), '3');
  const made = await page.evaluate(() => window.__workersMade.filter((name) => name.startsWith('sweep-worker')).length);
  assert.equal(made, 3, `sweep workers made: ${made}`);
  console.log(`Fig. 1 of 10 walks on ${workers} workers in ${await page.evaluate(() => document.body.dataset.sweepSeconds)} s`);
  const pageRows = await page.evaluate(() => new Promise((resolve, reject) => {
    const open = indexedDB.open('keyval-store');
    open.onerror = () => reject(open.error);
    open.onsuccess = () => {
      const get = open.result.transaction('keyval').objectStore('keyval').get('anechoic-lab-session');
      get.onsuccess = () => resolve(get.result.results.sweep);
      get.onerror = () => reject(get.error);
    };
  }));
  const motions = files.map((f) => wasm.parseBvh(f.text, f.name).motion);
  try {
    const { X } = wasm.buildDataset(motions, files.map((f) => f.name), {});
    const direct = sweepRows(wasm.baselineSweep(X, { restarts: 1, maxIterations: 30, seed: 1, minSources: 1, maxSources: 8 }, null));
    assert.deepEqual(pageRows, direct);
  } finally {
    for (const m of motions) m.delete();
  }
  // The same results on screen: Analyse fits again, live.
  assert.equal((await analyse()).origin, 'live');
  await page.fill('#set-sources', '2');
  const two = await analyse();
  assert.equal(two.origin, 'live');
  assert.notEqual(two.summary, live.summary);
  await page.fill('#set-sources', '3');
  const started = Date.now();
  const cached = await analyse();
  const ms = Date.now() - started;
  assert.equal(cached.origin, 'cache');
  assert.equal(cached.summary, live.summary);
  assert.match(await page.textContent('#analysis-status'), /^From this browser's cache/);
  // The provenance lines follow once the cached model is in the worker.
  await page.waitForFunction(() => /Shown from this browser's cache/.test(document.querySelector('#analysis-provenance .provenance-text').textContent), null, { timeout: 30_000 });
  assert.equal(await page.locator('#style-sliders input[type=range]').count(), 4);
  await screenshot(page, 'body', 'instant-4-from-cache');
  console.log(`cached analysis shown in ${ms} ms after the click`);
  // A label change is another analysis: not from the cache.
  await page.click('#rerun-live');
  await page.waitForFunction(() => document.body.dataset.analysis === 'idle' && document.body.dataset.analysisOrigin === 'live', null, { timeout: 300_000 });
  assert.equal(await page.textContent('#analysis-results .summary'), live.summary, 'the live re-run differs from the cached run');
  assert.equal(await page.isVisible('#rerun-live'), false);
  assert.deepEqual(errors, []);
  await context.close();
});

test('Cancel at every stage of the analysis: the page is idle within 0.2 s, and the next run works', async (t) => {
  const wasm = await loadWasm();
  const demo = { actors: 2, takes: 1 };
  const files = wasm.demoCorpusLayout(demo).map((_, i) => wasm.generateDemoFile(demo, i));
  const { page, errors } = await openApp(app.browser, app.server.url);
  await clearApp(page);
  await dropFiles(page, 'body', files);
  await page.waitForFunction(() => document.getElementById('file-summary').textContent.startsWith('10 files: 10 loaded'));
  await page.click('#tab-analysis');
  const stages = [['dataset', /^Cutting gait cycles/], ['separation', /^Fitting the sources: .*iteration/],
    ['emotion model', /^Fitting the emotion model/], ['synthesis model', /^Building the synthesis model/]];
  for (const [i, [stage, pattern]] of stages.entries()) {
    // Another sample count each time: never the cached results of an earlier run.
    await page.fill('#set-samples', String(100 - i));
    // In the page, at the moment the status names the stage: click Cancel, then time until idle.
    const armed = page.evaluate((source) => new Promise((resolve) => {
      const status = document.getElementById('analysis-status');
      const watch = new MutationObserver(() => {
        if (!new RegExp(source).test(status.textContent)) return;
        watch.disconnect();
        const shown = status.textContent;
        const clicked = performance.now();
        document.getElementById('cancel-analysis').click();
        const idle = () => (document.body.dataset.analysis === 'idle' && !document.getElementById('run-analysis').disabled
          ? resolve({ shown, ms: performance.now() - clicked }) : requestAnimationFrame(idle));
        idle();
      });
      watch.observe(status, { childList: true, characterData: true, subtree: true });
    }), pattern.source);
    await page.click('#run-analysis');
    const { shown, ms } = await armed;
    t.diagnostic(`cancel during "${stage}" (status: ${shown.slice(0, 60)}): idle after ${ms.toFixed(1)} ms`);
    assert.ok(ms < 200, `cancel during ${stage}: idle after ${ms} ms`);
    // The worker is back (the fit's best model so far shown, or a new worker) before the next stage's
    // run: not "Cancelled: stopping the fit…" or "Cancelled; restarting the worker…", which are on the way.
    await page.waitForFunction(() => /^(Cancelled\.$|Cancelled: showing|Done)/.test(document.getElementById('analysis-status').textContent), null, { timeout: 60_000 });
  }
  // And the next run is a normal, complete one.
  await page.fill('#set-samples', '100');
  const done = Number(await page.evaluate(() => document.body.dataset.analysisDone ?? 0));
  await page.click('#run-analysis');
  await page.waitForFunction((n) => Number(document.body.dataset.analysisDone ?? 0) > n && document.body.dataset.analysis === 'idle', done, { timeout: 300_000 });
  assert.match(await page.textContent('#analysis-status'), /^Done in [\d.]+ s\. Next: move the style sliders/);
  assert.equal(await page.locator('#style-sliders input[type=range]').count(), 4);
  assert.deepEqual(errors, []);
  await page.close();
});
