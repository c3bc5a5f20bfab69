// Runs the analysis from the Analyse tab: settings -> worker, progress bar, cancel, results
// into the Analyse and Emotions tabs.
import { readSettings, writeSettings, applyLimits, settingsProblem, renderAnalysis, plotWidth } from './analysis-panel.js';
import { renderEmotions } from './emotion-panel.js';
import { showConfusion } from '../plots/confusion-plot.js';
import { parts } from './dom.js';
import { createAnalysisProgress } from './analysis-progress.js';
import { restartOptions, runRestartPool } from '../fit-pool.js';
import { runEmotionCvPool } from '../emotion-cv-pool.js';

// The worker fits with the separation's defaults (3 starts of at most 100 iterations).
const fitRestarts = 3;
const fitIterations = 100;

// root: the Analyse tab; emotionsRoot: the Emotions tab (its results follow each analysis).
// otherRunButtons: buttons elsewhere on the page that start the same analysis (disabled while it runs).
// origin: the AnalysisOrigin (analysis-origin.js): a run whose key is cached or shipped is shown from
// there at once, unless those very results are on screen (the run is then live), or "Re-run live" asked.
// onResult(result, settings, data) gets data.key and, for results not computed now, data.entry.
// fitPool: {size(), spawn(), keep(workers), warm(count)} (workers of sweep-worker.js): with size() > 1 the fit's
// starts run side by side on that many workers (fit-pool.js), then the session worker joins them (the
// same results); keep() takes the workers back when their starts are done (Fig. 1 reuses them and their X).
// onLiveRun(): a live fit starts (the page stops an earlier Fig. 1 then: the fit the sliders wait for first).
export function wireAnalysis(root, { emotionsRoot, getClient, store, restartWorker, onResult, otherRunButtons = [], origin = null, fitPool = null, onLiveRun = () => {} }) {
  const $ = parts(root, emotionsRoot);
  const form = $('analysis-form');
  const run = $('run-analysis');
  const cancel = $('cancel-analysis');
  const bar = $('analysis-progress');
  const status = $('analysis-status');
  let cancelFlag = null;
  let running = false;
  let live = null; // the live run in progress, {cancelled, flag, settled}
  let winding = null; // while a cancelled run's worker finishes its iteration or is replaced
  let shownKey = null; // the key of the results on screen
  let forceLive = false; // the next run is live even if its results are cached ("Re-run live")
  // Shown under the status line while the results on screen were not computed in this session's run.
  const rerunLive = Object.assign(document.createElement('button'), { type: 'button', id: 'rerun-live', hidden: true,
    textContent: 'Re-run live' });
  status.after(rerunLive);
  rerunLive.addEventListener('click', () => {
    forceLive = true;
    form.requestSubmit();
  });
  let limits = null; // the core's option ranges, from the worker's init (setLimits)

  const setRunEnabled = (on) => {
    for (const button of [run, ...otherRunButtons]) button.disabled = !on;
  };
  const finish = () => {
    running = false;
    setRunEnabled(true);
    cancel.disabled = true;
    bar.hidden = true;
    document.body.dataset.analysis = 'idle';
  };

  // The method only chooses what the results show: switching it redraws the last fit's results
  // (all three decompositions are in it) without refitting. The shown settings object is the one
  // the session stores (or is about to store), so the choice is changed in place and saved.
  let shown = null; // {result, settings} on screen
  $('set-method').addEventListener('change', () => {
    if (!shown) return;
    shown.settings.method = $('set-method').value;
    renderAnalysis($('analysis-results'), shown.result, shown.settings, { keepSweep: true });
    if (store.results?.settings === shown.settings) store.setResults(store.results);
  });

  function showResults(result, settings, key = null) {
    shown = { result, settings };
    shownKey = key;
    renderAnalysis($('analysis-results'), result, settings);
    $('validation-results').replaceChildren(); // the new results' validation follows Fig. 1 (showValidation)
    if (result.emotion) {
      $('emotions-empty').hidden = true;
      renderEmotions($('emotion-results'), result.emotion);
    } else {
      $('emotions-empty').hidden = false;
      $('emotions-empty').textContent = result.cancelled ? 'The analysis was cancelled before the emotion model.'
        : `No emotion model: ${result.emotionReason}`;
      $('emotion-results').replaceChildren();
    }
  }

  form.addEventListener('submit', async (event) => {
    event.preventDefault();
    if (running) return;
    const settings = readSettings(root);
    const problem = limits ? settingsProblem(settings, limits) : 'The WebAssembly core is still starting.';
    if (problem) {
      status.textContent = problem;
      return;
    }
    // A click while the demo walks are still being generated waits for all of them (not the few so far);
    // the fit's workers start meanwhile.
    if (store.loading) {
      const size = Math.min(fitRestarts, fitPool?.size() ?? 1);
      if (size > 1) fitPool.warm?.(size);
      running = true;
      setRunEnabled(false);
      document.body.dataset.analysis = 'waiting';
      status.textContent = 'Waiting for the demo walks to be generated; the analysis starts as soon as they are all there…';
      await store.loading.catch(() => {});
      running = false;
      setRunEnabled(true);
      document.body.dataset.analysis = 'idle';
    }
    const inUse = store.inUse;
    const data = { dataKey: store.dataKey(inUse), data: store.describeData(inUse) }; // what these results are of
    const files = inUse.map(({ id, name, actor, style, take, roleEdits }) => ({ id, name, actor, style, take, roleEdits }));
    if (!files.length) {
      status.textContent = 'No file is in use: tick some in the Files tab.';
      return;
    }
    running = true;
    setRunEnabled(false);
    // Busy from the click on: waiting for a cancelled run's worker or the cache is part of this run.
    document.body.dataset.analysis = 'running';
    document.body.dataset.analysisFiles = String(files.length);
    await winding; // a cancelled run's worker, stopping
    const key = await origin?.keyOf(inUse, settings).catch(() => null);
    const entry = !forceLive && key && key !== shownKey ? await origin.lookup(key) : null;
    forceLive = false;
    if (entry) {
      finish();
      showEntry(entry, settings, { ...data, key });
      return;
    }
    rerunLive.hidden = true;
    onLiveRun();
    cancel.disabled = false;
    bar.hidden = false;
    bar.max = 1;
    bar.value = 0;
    document.body.dataset.analysis = 'running';
    // Cross-origin isolated pages share memory with the worker: cancel lands at the next iteration.
    cancelFlag = globalThis.crossOriginIsolated ? new Int32Array(new SharedArrayBuffer(4)) : null;
    status.textContent = `Analysing ${files.length} files…`;
    const progress = createAnalysisProgress({ restarts: fitRestarts, maxIterations: fitIterations });
    const mine = (live = { cancelled: false, flag: cancelFlag, settled: null, pool: [], pooling: false });
    const onProgress = (p) => {
      if (mine.cancelled) return;
      const { fraction, text } = progress(p);
      bar.value = fraction;
      status.textContent = text;
    };
    const call = (async () => {
      const started = performance.now();
      const restartFits = await poolRestarts(mine, files, settings, onProgress);
      const emotionCvFolds = restartFits && await poolEmotionCv(mine, files, settings, restartFits, onProgress);
      const joined = restartFits ? { ...settings, restartFits, ...(emotionCvFolds ? { emotionCvFolds } : {}) } : settings;
      const result = await getClient().call('analyse', { files, settings: joined, cancel: cancelFlag?.buffer ?? null }, { onProgress });
      // The time the analysis took: with the pool, its starts too (the session worker timed only the join and what follows).
      if (restartFits) result.milliseconds = performance.now() - started;
      return result;
    })();
    mine.settled = call.then(() => {}, () => {});
    try {
      const result = await call;
      // A cancelled run's answer is shown only while no other run has started (running: one was
      // clicked and is waiting for this worker or the cache).
      if (live !== mine && !(mine.cancelled && live === null && !running)) return;
      showResults(result, settings, result.cancelled ? null : key);
      document.body.dataset.analysisOrigin = 'live';
      status.textContent = `${result.cancelled ? 'Cancelled: showing the best model so far. ' : ''}Done in ${(result.milliseconds / 1000).toFixed(1)} s.` +
        (result.model ? ' Next: move the style sliders on the right, then Save BVH under them.' : '') +
        (!result.cancelled && !result.emotion ? ` No emotion model: ${result.emotionReason}.` : '') +
        (result.emotion?.warnings?.length ? ` Emotion model warnings: ${result.emotion.warnings.join('; ')}.` : '');
      document.body.dataset.analysisDone = String(Number(document.body.dataset.analysisDone ?? 0) + 1);
      onResult?.(result, settings, { ...data, key: shownKey });
    } catch (error) {
      if (error.message !== 'cancelled' && live === mine) status.textContent = `Analysis failed: ${error.message}`;
      // Cancelled before the fit had anything to show (the pool's dataset stage).
      else if (error.message === 'cancelled' && mine.cancelled && !live && !running) status.textContent = 'Cancelled.';
    } finally {
      if (live === mine) {
        live = null;
        finish();
      }
    }
  });

  // The fit's starts on the pool (fitPool), or null when there is one core (the session worker fits
  // them, one after the other). The pool's workers go back to fitPool when done, terminated when
  // cancelled or failed.
  async function poolRestarts(mine, files, settings, onProgress) {
    const size = Math.min(fitRestarts, fitPool?.size() ?? 1);
    document.body.dataset.fitWorkers = String(size);
    if (size < 2) return null;
    onProgress({ stage: 'dataset' });
    mine.pooling = true;
    let fits = null;
    try {
      const [{ X, selection }, ...workers] = await Promise.all([
        getClient().call('datasetMatrix', { files, settings, fresh: true }),
        ...Array.from({ length: size }, () => fitPool.spawn().then((w) => (mine.pool.push(w), w))),
      ]);
      if (mine.cancelled) throw new Error('cancelled');
      onProgress({ stage: 'separation' });
      fits = await runRestartPool({
        X, options: restartOptions(settings, selection), restarts: fitRestarts, workers, cancel: mine.flag,
        onProgress: (p) => onProgress({ stage: 'separation', ...p, parallel: true, workers: size }),
        onDone: (restart) => onProgress({ stage: 'separation', restart, iteration: fitIterations, parallel: true, workers: size, done: true }),
      });
      return fits;
    } finally {
      mine.pooling = false;
      if (fits && !mine.cancelled) fitPool.keep(mine.pool);
      else for (const worker of mine.pool) worker.terminate();
    }
  }

  // The emotion model's cross-validation folds on the pool (emotion-cv-pool.js), once the starts are in:
  // the pieces for analyse's emotionCvFolds, or null (analyse then cross-validates in the session
  // worker) when γ is set, the model cannot be fitted or the run was cancelled. Same workers as the starts.
  async function poolEmotionCv(mine, files, settings, restartFits, onProgress) {
    const size = fitPool?.size() ?? 1;
    if (size < 2 || mine.cancelled) return null;
    const { trials, folds } = await getClient().call('emotionTrials', { files, settings: { ...settings, restartFits } });
    if (!trials || mine.cancelled) return null;
    onProgress({ stage: 'emotion model', done: 0, total: folds, workers: size });
    mine.pooling = true;
    mine.pool = [];
    let pieces = null;
    try {
      pieces = await runEmotionCvPool({
        trials, folds, size,
        spawn: () => fitPool.spawn().then((w) => (mine.pool.push(w), w)),
        onPieces: ({ folds: done }) => onProgress({ stage: 'emotion model', done, total: folds, workers: size }),
      });
      return mine.cancelled ? null : pieces;
    } finally {
      mine.pooling = false;
      if (pieces && !mine.cancelled) fitPool.keep(mine.pool);
      else for (const worker of mine.pool) worker.terminate();
    }
  }

  // Cancel: the page is idle at once (buttons back, no bar). With shared memory the fit stops at its
  // next iteration and its best model so far is shown, if the worker answers within a second (the
  // pool's starts: within 10 s, as the session worker then still joins them); a stage that does not
  // look at the flag (or a page without shared memory) gets a new worker instead.
  cancel.addEventListener('click', () => {
    const mine = live;
    if (!mine || mine.cancelled) return;
    mine.cancelled = true;
    live = null;
    finish();
    if (mine.pooling && !mine.flag) { // the starts on the pool, without shared memory: stopped at once
      for (const worker of mine.pool) worker.terminate();
      status.textContent = 'Cancelled.';
      return;
    }
    const replace = () => {
      status.textContent = 'Cancelled; restarting the worker and reloading the files…';
      return restartWorker().then(() => {
        if (!live) status.textContent = 'Cancelled.';
      });
    };
    if (mine.flag) {
      Atomics.store(mine.flag, 0, 1);
      status.textContent = 'Cancelled: stopping the fit at its next iteration…';
      let answered = false;
      const timeout = new Promise((resolve) => setTimeout(resolve, mine.pooling ? 10_000 : 1000));
      winding = Promise.race([mine.settled.then(() => (answered = true)), timeout])
        .then(() => (answered ? null : replace())).finally(() => (winding = null));
    } else {
      winding = replace().finally(() => (winding = null));
    }
  });

  // Results not computed by this run: from this browser's cache or shipped with the page (entry.origin).
  function showEntry(entry, settings, data) {
    showResults(entry.summary, settings, data.key);
    rerunLive.hidden = false;
    document.body.dataset.analysisOrigin = entry.origin;
    const took = `${(entry.summary.milliseconds / 1000).toFixed(1)} s`;
    status.textContent = entry.origin === 'shipped'
      ? `Shown: the demo corpus's analysis with these settings, precomputed when this page was built (the result a live run gives; it took ${took}).`
      : `From this browser's cache: the same files and settings were analysed on ${new Date(entry.savedAt).toLocaleString()} (in ${took}).`;
    status.textContent += ' “Re-run live” fits it again here.';
    document.body.dataset.analysisDone = String(Number(document.body.dataset.analysisDone ?? 0) + 1);
    return onResult?.(entry.summary, settings, { ...data, entry });
  }

  /** No results: the Analyse and Emotions tabs as before any analysis. */
  function clearResults() {
    shown = null;
    shownKey = null;
    rerunLive.hidden = true;
    $('analysis-results').replaceChildren();
    status.textContent = '';
    $('emotions-empty').hidden = false;
    $('emotions-empty').textContent = 'Run the analysis first (tab 2, or “Analyse the walks” on the right).';
    $('emotion-results').replaceChildren();
    $('validation-results').replaceChildren();
  }

  /** The style confusion on new actors (leave-one-actor-out) in the Emotions tab, or why there is none. */
  function showValidation(validation) {
    const holder = $('validation-results');
    if (!validation.done) {
      holder.replaceChildren(Object.assign(document.createElement('p'), { className: 'help', textContent: `No style classification on new actors: ${validation.reason}` }));
      return;
    }
    showConfusion(holder, validation.classification, { width: plotWidth(), groups: validation.groups.length });
  }

  return {
    showValidation,
    showResults,
    clearResults,
    writeSettings: (settings) => writeSettings(root, settings),
    /** The core's option ranges (limits() of the module): the inputs' min and max, and the checks before a run. */
    setLimits: (next) => {
      limits = next;
      applyLimits(root, next);
    },
    /** Starts the analysis with the form's settings, as the Analyse button does. */
    run: () => form.requestSubmit(),
    /**
     * Shows the shipped demo analysis if it is the one the form's settings would compute on `files`
     * (the store's files in use) and nothing else is on screen or running; true if it was shown.
     */
    async showShipped(files, data) {
      if (running || shown || !origin) return false;
      const settings = readSettings(root);
      const key = await origin.keyOf(files, settings);
      const entry = key && (await origin.shipped(key));
      if (!entry || running || shown) return false;
      await showEntry(entry, settings, { ...data, key });
      return true;
    },
    /** The results pane, where the background sweep puts Fig. 1. */
    results: $('analysis-results'),
  };
}
