// One monotone progress fraction over the whole analysis, and a line saying what is being done.
// The stages are weighted by their cost, measured on the demo corpus (195 walks, n = 3, positive,
// 3 starts of at most 100 iterations) in headless Chromium: the fit is nearly all of it. Within the
// fit, a start counts as done after maxIterations iterations (a start may run longer while it
// tries source replacements; the bar then waits for the next start instead of going back).

// The order in which the worker announces them (wasm/bindings/analysis_bindings.cpp).
export const stageWeights = { dataset: 0.05, separation: 0.85, comparison: 0.01, 'emotion model': 0.05, 'synthesis model': 0.04 };

const stageText = {
  dataset: 'Cutting gait cycles and building the data matrix…',
  separation: 'Fitting the sources…',
  comparison: 'Comparing with PCA…',
  'emotion model': 'Fitting the emotion model (cross-validated sparse regression)…',
  'synthesis model': 'Building the synthesis model for the sliders…',
};

const stages = Object.keys(stageWeights);
const weightBefore = (stage) => stages.slice(0, Math.max(0, stages.indexOf(stage))).reduce((a, s) => a + stageWeights[s], 0);

/**
 * progress({stage} | {stage: 'separation', restart, iteration, vaf, parallel?, done?} |
 * {stage: 'emotion model', done, total, workers}: folds of the pool's cross-validation) -> {fraction, text};
 * fraction never decreases. The VAF of the fit so far is shown only once an iteration has run and it
 * is above 0 (the initialisation's VAF can be negative: it says nothing about the model). Starts run
 * one after the other in the session worker, or side by side on a pool (parallel: true, fit-pool.js):
 * each start's share is its iterations so far (all of it once done, or once a later start began
 * in the sequential case).
 */
export function createAnalysisProgress({ restarts = 3, maxIterations = 100 } = {}) {
  let shown = 0;
  const startDone = new Map(); // restart -> its share done, 0..1
  let bestVaf = -Infinity; // of the starts side by side: the best so far, not whichever reported last
  return (p) => {
    let fraction = weightBefore(p.stage);
    let text = stageText[p.stage] ?? `Stage: ${p.stage}…`;
    if (p.stage === 'separation' && p.iteration !== undefined) {
      const withinStart = p.done ? 1 : Math.min(1, p.iteration / maxIterations);
      startDone.set(p.restart, Math.max(startDone.get(p.restart) ?? 0, withinStart));
      if (!p.parallel) for (let r = 0; r < p.restart; ++r) startDone.set(r, 1);
      const sum = [...startDone.values()].reduce((a, b) => a + b, 0);
      fraction += stageWeights.separation * Math.min(1, sum / restarts);
      if (p.parallel && p.iteration > 0) bestVaf = Math.max(bestVaf, p.vaf);
      const shownVaf = p.parallel ? bestVaf : p.vaf;
      const vaf = p.iteration > 0 && shownVaf > 0 ? `, VAF so far ${(100 * shownVaf).toFixed(1)}%` : '';
      if (p.parallel) {
        const finished = [...startDone.values()].filter((d) => d === 1).length;
        text = `Fitting the sources: ${restarts} starts side by side on ${p.workers} workers, ${finished} done; ` +
          `start ${p.restart + 1} at iteration ${p.iteration}${vaf}`;
      } else {
        const start = restarts > 1 ? `start ${Math.min(p.restart + 1, restarts)} of ${restarts}, ` : '';
        text = `Fitting the sources: ${start}iteration ${p.iteration}${vaf}`;
      }
    }
    if (p.stage === 'emotion model' && p.total) { // its cross-validation folds on the pool (emotion-cv-pool.js)
      fraction += stageWeights['emotion model'] * (p.done / p.total);
      text = `Fitting the emotion model: cross-validation, ${p.done} of ${p.total} folds on ${p.workers} workers…`;
    }
    shown = Math.max(shown, Math.min(1, fraction));
    return { fraction: shown, text };
  };
}
