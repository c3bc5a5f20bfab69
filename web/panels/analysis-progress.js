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
 * progress({stage} | {stage: 'separation', restart, iteration, vaf}) -> {fraction, text}; fraction never
 * decreases. The VAF of the fit so far is shown only once an iteration has run and it is above 0
 * (the initialisation's VAF can be negative: it says nothing about the model).
 */
export function createAnalysisProgress({ restarts = 3, maxIterations = 100 } = {}) {
  let shown = 0;
  return (p) => {
    let fraction = weightBefore(p.stage);
    let text = stageText[p.stage] ?? `Stage: ${p.stage}…`;
    if (p.stage === 'separation' && p.iteration !== undefined) {
      const withinStart = Math.min(1, p.iteration / maxIterations);
      fraction += stageWeights.separation * Math.min(1, (p.restart + withinStart) / restarts);
      const start = restarts > 1 ? `start ${Math.min(p.restart + 1, restarts)} of ${restarts}, ` : '';
      const vaf = p.iteration > 0 && p.vaf > 0 ? `, VAF so far ${(100 * p.vaf).toFixed(1)}%` : '';
      text = `Fitting the sources: ${start}iteration ${p.iteration}${vaf}`;
    }
    shown = Math.max(shown, Math.min(1, fraction));
    return { fraction: shown, text };
  };
}
