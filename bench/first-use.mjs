// Issue #18's first-use timings in headless Chromium (tests/support/browser.mjs, SwiftShader WebGL)
// at 1280x720 on the built app (dist/), in one run so that ratios compare like with like:
//   - a first visit as a visitor has it (the demo's analysis shipped with the page): navigation
//     start -> first walker frame, -> the style sliders working;
//   - the live path (a page opened without the shipped analysis): "Analyse the walks" clicked ->
//     sliders, -> Fig. 1 complete, with the page told of 2 cores and of 1 (navigator.hardwareConcurrency):
//     the main fit's starts on 2 workers and on 1 (web/sweep.js fitPoolSize: one per core), the sweep
//     on the cores but one while the walker plays (sweepWorkersAllowed); the walker's frames per second
//     before the click and while the sweep runs; and on 2 cores with the walker paused (Fig. 1 on both).
// Also Chromium's CPU time over each live run (from /proc), which hardly depends on the machine's
// other load, and the load average. Then the native side of the browser's sweep: the same cells
// with the page's fit options (web/sweep-pool.js sweepOptions) on the same demo X, one thread
// (`build/native/bench_sweep 13 w R I`), for the browser (pool of 1) / native ratio. One JSON line
// per measurement.
//   node bench/first-use.mjs
import { spawnSync } from 'node:child_process';
import { existsSync, readFileSync } from 'node:fs';
import { fileURLToPath } from 'node:url';
import { launchBrowser, precomputedContext, startServer } from '../tests/support/browser.mjs';
import { chromiumCpuMs } from '../tests/support/chromium-cpu.mjs';
import { sweepOptions } from '../web/sweep-pool.js';

// CPU seconds used so far by this benchmark's Chromium (its own processes only, not other browsers on the machine).
const chromiumCpu = () => Object.values(chromiumCpuMs()).reduce((sum, ms) => sum + ms, 0) / 1000;
// The renderer processes alone (the page, its workers' wasm): without the GPU process's software rasteriser.
const rendererCpu = () => (chromiumCpuMs().renderer ?? 0) / 1000;

const root = fileURLToPath(new URL('../', import.meta.url));
const chromium = process.env.CHROMIUM_PATH ?? '/usr/bin/chromium';
if (!existsSync(`${root}dist/index.html`) || !existsSync(chromium)) {
  process.stderr.write(`first-use.mjs: skip, ${existsSync(chromium) ? 'dist/ missing (vite build)' : `no Chromium at ${chromium}`}\n`);
  process.exit(0);
}
const loadAverage = () => (existsSync('/proc/loadavg') ? +readFileSync('/proc/loadavg', 'utf8').split(' ')[0] : null);
// In the page from its first script: when the first walker frame is drawn, when the sliders exist.
function instrument() {
  window.__marks = {};
  new MutationObserver(() => {
    const d = document.body?.dataset ?? {};
    if (d.loaded && !window.__marks.loaded) {
      window.__marks.loaded = performance.now();
      requestAnimationFrame(() => requestAnimationFrame(() => { window.__marks.firstFrame = performance.now(); }));
    }
    if (!window.__marks.sliders && document.querySelector('#style-sliders input')) window.__marks.sliders = performance.now();
  }).observe(document, { attributes: true, childList: true, subtree: true });
  window.__frames = 0;
  const count = () => { window.__frames++; requestAnimationFrame(count); };
  requestAnimationFrame(count);
}

const server = await startServer();
const browser = await launchBrowser({ motion: true });
try {
  // 1. The visitor's first visit: the precomputed analysis.
  {
    const context = await precomputedContext(browser, { viewport: { width: 1280, height: 720 } });
    await context.addInitScript(instrument);
    const page = await context.newPage();
    const load = loadAverage();
    const cpu0 = chromiumCpu();
    await page.goto(server.url);
    await page.waitForFunction(() => window.__marks.sliders && window.__marks.firstFrame, null, { timeout: 120_000 });
    const cpu = chromiumCpu() - cpu0;
    const marks = await page.evaluate(() => window.__marks);
    const origin = await page.evaluate(() => document.body.dataset.analysisOrigin);
    console.log(JSON.stringify({ bench: 'first_use', path: 'first visit (shipped analysis)', viewport: '1280x720', open_to_first_frame_ms: Math.round(marks.firstFrame),
      open_to_sliders_ms: Math.round(marks.sliders), chromium_cpu_s: +cpu.toFixed(1), analysis: origin, load_average: load, note: 'targets: first walker <= 2 s, sliders <= 3 s' }));
    await context.close();
  }
  // 2. The live path on 2 cores and on 1 (what the page is told: its pools follow), the walker playing;
  // then on 2 cores with the walker paused (Fig. 1 then takes every core: web/sweep.js sweepWorkersAllowed).
  for (const { cores, paused } of [{ cores: 2, paused: false }, { cores: 1, paused: false }, { cores: 2, paused: true }]) {
    const context = await browser.newContext({ viewport: { width: 1280, height: 720 } });
    await context.addInitScript(instrument);
    await context.addInitScript((n) => Object.defineProperty(Navigator.prototype, 'hardwareConcurrency', { get: () => n }), cores);
    const page = await context.newPage();
    await page.goto(server.url);
    await page.waitForFunction(() => document.body.dataset.session && window.__marks.firstFrame, null, { timeout: 120_000 });
    if (paused) await page.click('#play');
    const load = loadAverage();
    const cpu0 = chromiumCpu();
    const renderer0 = rendererCpu();
    const clicked = await page.evaluate(() => performance.now());
    await page.click('#styles-analyse');
    await page.waitForFunction(() => document.querySelectorAll('#style-sliders input').length > 0, null, { timeout: 900_000, polling: 50 });
    const [sliders, fitWorkers] = await page.evaluate(() => [performance.now(), Number(document.body.dataset.fitWorkers)]);
    const cpu1 = chromiumCpu();
    const renderer1 = rendererCpu();
    // Frames of the walker over 5 s while the sweep runs.
    const frames0 = await page.evaluate(() => [window.__frames, performance.now()]);
    await page.waitForTimeout(5000);
    const frames1 = await page.evaluate(() => [window.__frames, performance.now(), document.body.dataset.sweep]);
    await page.waitForFunction(() => document.body.dataset.sweep === 'done', null, { timeout: 1_800_000, polling: 200 });
    const done = await page.evaluate(() => ({ at: performance.now(), workers: Number(document.body.dataset.sweepWorkers), seconds: Number(document.body.dataset.sweepSeconds) }));
    const cpu2 = chromiumCpu();
    // The walker's frames per second once nothing runs, beside those during the sweep.
    let idleFps = null;
    if (!paused) {
      const before = await page.evaluate(() => [window.__frames, performance.now()]);
      await page.waitForTimeout(3000);
      const after = await page.evaluate(() => [window.__frames, performance.now()]);
      idleFps = +(((after[0] - before[0]) * 1000) / (after[1] - before[1])).toFixed(1);
    }
    console.log(JSON.stringify({ bench: 'first_use', path: paused ? 'live analysis, walker paused' : 'live analysis', viewport: '1280x720', cores, fit_workers: fitWorkers, sweep_workers: done.workers,
      click_to_sliders_ms: Math.round(sliders - clicked), sliders_to_fig1_ms: Math.round(done.at - sliders), fig1_sweep_s: done.seconds,
      fps_idle: idleFps, fps_during_sweep: paused ? null : +(((frames1[0] - frames0[0]) * 1000) / (frames1[1] - frames0[1])).toFixed(1), sweep_running_then: frames1[2] === 'running',
      chromium_cpu_analysis_s: +(cpu1 - cpu0).toFixed(1), renderer_cpu_analysis_s: +(renderer1 - renderer0).toFixed(1), chromium_cpu_fig1_s: +(cpu2 - cpu1).toFixed(1), load_average: load,
      note: 'targets: click -> sliders <= 8 s, Fig. 1 <= 30 s after' }));
    await context.close();
  }
} finally {
  await browser.close();
  server.stop();
}
// The native side: bench_sweep's warm variant with the page's options (its record says rows, CPU and wall seconds).
const native = `${root}build/native/bench_sweep`;
if (existsSync(native)) {
  const load = loadAverage();
  const run = spawnSync(native, ['13', 'w', String(sweepOptions.restarts), String(sweepOptions.maxIterations)], { encoding: 'utf8' });
  const refits = (run.stdout ?? '').split('\n').filter((l) => l.includes('"sweep_refits"')).map((l) => JSON.parse(l))[0];
  if (refits) {
    console.log(JSON.stringify({ bench: 'first_use', path: 'native sweep, the page\'s options', build: 'native', files: refits.files, rows: refits.rows, threads: 1,
      restarts: refits.restarts, iterations: refits.iterations, fig1_sweep_s: refits.seconds, cpu_seconds: refits.cpu_seconds, load_average: load,
      note: 'bench_sweep 13 w: the browser Fig. 1 target is <= 1.5x native' }));
  } else process.stderr.write(`first-use.mjs: note, bench_sweep gave no result (exit ${run.status})\n`);
} else process.stderr.write('first-use.mjs: note, build/native/bench_sweep missing: no native side of the sweep\n');
