// Runs the analysis from the Analyse tab: settings -> worker, progress bar, cancel, results
// into the Analyse and Emotions tabs.
import { readSettings, writeSettings, applyLimits, settingsProblem, renderAnalysis, plotWidth } from './analysis-panel.js';
import { renderEmotions } from './emotion-panel.js';
import { showConfusion } from '../plots/confusion-plot.js';
import { parts } from './dom.js';
import { createAnalysisProgress } from './analysis-progress.js';

// root: the Analyse tab; emotionsRoot: the Emotions tab (its results follow each analysis).
// otherRunButtons: buttons elsewhere on the page that start the same analysis (disabled while it runs).
export function wireAnalysis(root, { emotionsRoot, getClient, store, restartWorker, onResult, otherRunButtons = [] }) {
  const $ = parts(root, emotionsRoot);
  const form = $('analysis-form');
  const run = $('run-analysis');
  const cancel = $('cancel-analysis');
  const bar = $('analysis-progress');
  const status = $('analysis-status');
  let cancelFlag = null;
  let running = false;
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

  function showResults(result, settings) {
    shown = { result, settings };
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
    // A click while the demo walks are still being generated waits for all of them (not the few so far).
    if (store.loading) {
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
    cancel.disabled = false;
    bar.hidden = false;
    bar.max = 1;
    bar.value = 0;
    document.body.dataset.analysis = 'running';
    document.body.dataset.analysisFiles = String(files.length);
    // Cross-origin isolated pages share memory with the worker: cancel lands at the next iteration.
    cancelFlag = globalThis.crossOriginIsolated ? new Int32Array(new SharedArrayBuffer(4)) : null;
    status.textContent = `Analysing ${files.length} files…`;
    // The worker fits with the separation's defaults (3 starts of at most 100 iterations).
    const progress = createAnalysisProgress({ restarts: 3, maxIterations: 100 });
    try {
      const result = await getClient().call('analyse', { files, settings, cancel: cancelFlag?.buffer ?? null }, {
        onProgress: (p) => {
          const { fraction, text } = progress(p);
          bar.value = fraction;
          status.textContent = text;
        },
      });
      showResults(result, settings);
      status.textContent = `${result.cancelled ? 'Cancelled: showing the best model so far. ' : ''}Done in ${(result.milliseconds / 1000).toFixed(1)} s.` +
        (result.model ? ' Next: move the style sliders on the right, then Save BVH under them.' : '') +
        (!result.cancelled && !result.emotion ? ` No emotion model: ${result.emotionReason}.` : '') +
        (result.emotion?.warnings?.length ? ` Emotion model warnings: ${result.emotion.warnings.join('; ')}.` : '');
      document.body.dataset.analysisDone = String(Number(document.body.dataset.analysisDone ?? 0) + 1);
      onResult?.(result, settings, data);
    } catch (error) {
      if (error.message !== 'cancelled') status.textContent = `Analysis failed: ${error.message}`;
    } finally {
      finish();
    }
  });

  cancel.addEventListener('click', async () => {
    if (!running) return;
    if (cancelFlag) {
      Atomics.store(cancelFlag, 0, 1);
      status.textContent = 'Cancelling at the next iteration…';
      return;
    }
    // Without shared memory the only way to stop a running wasm call is a new worker.
    status.textContent = 'Cancelled; restarting the worker and reloading the files…';
    await restartWorker();
    status.textContent = 'Cancelled.';
    finish();
  });

  /** No results: the Analyse and Emotions tabs as before any analysis. */
  function clearResults() {
    shown = null;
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
    /** The results pane, where the background sweep puts Fig. 1. */
    results: $('analysis-results'),
  };
}
