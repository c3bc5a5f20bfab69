// The held-out validation (leave-one-actor-out, "Held-out VAF on new actors" under Fig. 1) in headless
// Chromium on 65 demo walks (13 actors x 5 styles x 1 take, dropped into the page: 13 folds as on
// the whole demo corpus, a third of its rows, so that the four runs take minutes, not half an hour),
// its (method, n, fold) cells on the worker pool (web/validation-pool.js) with the page told of 2
// cores and of 1 (navigator.hardwareConcurrency), the walker paused so that every core may take
// cells; then the same validation natively (`anechoic analyze DIR --validate` with the page's fit
// options) on 1 and 2 threads, for the browser / native ratio and each side's pool gain. One JSON
// line per measurement.
//   node bench/validation.mjs
import { spawnSync } from 'node:child_process';
import { existsSync, mkdtempSync, readFileSync, rmSync, writeFileSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { fileURLToPath } from 'node:url';
import { clearApp, dropFiles, launchBrowser, openApp, startServer } from '../tests/support/browser.mjs';
import { loadWasm } from '../tests/support/wasm.mjs';
import { sweepOptions } from '../web/sweep-pool.js';

const root = fileURLToPath(new URL('../', import.meta.url));
const chromium = process.env.CHROMIUM_PATH ?? '/usr/bin/chromium';
if (!existsSync(`${root}dist/index.html`) || !existsSync(chromium)) {
  process.stderr.write(`validation.mjs: skip, ${existsSync(chromium) ? 'dist/ missing (vite build)' : `no Chromium at ${chromium}`}\n`);
  process.exit(0);
}
const wasm = await loadWasm();
const corpus = { actors: 13, takes: 1 };
const files = wasm.demoCorpusLayout(corpus).map((_, i) => wasm.generateDemoFile(corpus, i));
const loadAverage = () => (existsSync('/proc/loadavg') ? +readFileSync('/proc/loadavg', 'utf8').split(' ')[0] : null);

const server = await startServer();
const browser = await launchBrowser({ motion: true });
try {
  for (const cores of [2, 1]) {
    const context = await browser.newContext({ viewport: { width: 1280, height: 720 } });
    await context.addInitScript((n) => Object.defineProperty(Navigator.prototype, 'hardwareConcurrency', { get: () => n }), cores);
    const { page } = await openApp(context, server.url);
    await clearApp(page);
    await dropFiles(page, 'body', files);
    await page.waitForFunction((n) => new RegExp(`^${n} files: ${n} loaded`).test(document.getElementById('file-summary').textContent), files.length, { timeout: 120_000 });
    if ((await page.textContent('#play')) === 'Pause') await page.click('#play');
    await page.click('#tab-analysis');
    await page.click('#run-analysis');
    await page.waitForFunction(() => document.body.dataset.sweep === 'done', null, { timeout: 1_800_000, polling: 200 });
    const load = loadAverage();
    await page.getByRole('button', { name: 'Held-out VAF on new actors' }).click();
    await page.waitForFunction(() => !['running', undefined].includes(document.body.dataset.validation), null, { timeout: 3_600_000, polling: 500 });
    const { state, seconds, workers } = await page.evaluate(() => ({ state: document.body.dataset.validation,
      seconds: Number(document.body.dataset.validationSeconds), workers: Number(document.body.dataset.validationWorkers) }));
    console.log(JSON.stringify({ bench: 'validation', build: 'wasm', path: 'page, walker paused', files: files.length, cores, workers, state,
      restarts: sweepOptions.restarts, iterations: sweepOptions.maxIterations, seconds, load_average: load }));
    await context.close();
  }
} finally {
  await browser.close();
  server.stop();
}

const cli = `${root}build/native/anechoic`;
if (existsSync(cli)) {
  const folder = mkdtempSync(join(tmpdir(), 'bench-validation-'));
  try {
    for (const { name, text } of files) writeFileSync(join(folder, name), text);
    for (const threads of [1, 2]) {
      const load = loadAverage();
      const started = process.hrtime.bigint();
      const run = spawnSync(cli, ['analyze', folder, '--validate', '--sources', '3', '--positive', '--no-sweep', '--no-emotion', '--restarts', String(sweepOptions.restarts),
        '--iterations', String(sweepOptions.maxIterations), '--seed', String(sweepOptions.seed), '--threads', String(threads), '--json', '--quiet'], { encoding: 'utf8', maxBuffer: 1 << 28 });
      const seconds = Number(process.hrtime.bigint() - started) / 1e9;
      const done = run.status === 0 && JSON.parse(run.stdout).validation?.done;
      console.log(JSON.stringify({ bench: 'validation', build: 'native', path: 'anechoic analyze --validate (with the analysis it needs)', files: files.length, threads, state: done ? 'done' : `exit ${run.status}`,
        restarts: sweepOptions.restarts, iterations: sweepOptions.maxIterations, seconds: +seconds.toFixed(1), load_average: load }));
    }
  } finally {
    rmSync(folder, { recursive: true, force: true });
  }
} else process.stderr.write('validation.mjs: note, build/native/anechoic missing: no native side\n');
