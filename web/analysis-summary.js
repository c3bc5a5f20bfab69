// The whole analysis of loaded motions as the page shows it: run in the session worker (worker.js)
// and, for the demo corpus's default analysis shipped with the page, at build time under Node
// (scripts/demo-analysis.mjs). One function for both, so the shipped result is the one a live run
// in the page gives (same wasm, same inputs, same summary).

/**
 * Runs module.analyse on `motions` (Motion handles, one per file) and returns {result, reply}:
 * result is the core's full answer (kept by the worker for the compare view and the sweep), reply
 * what the page is sent. files: [{name, actor, style, take, roleEdits}]; progress(p) -> false cancels.
 */
export function analyseMotions(module, motions, files, settings, progress = () => true) {
  const started = performance.now();
  const result = module.analyse(motions, files.map((f) => f.name), { ...settings, ...trialOptions(module, files), synthesis: true }, progress);
  const milliseconds = performance.now() - started;
  // A cancelled fit is answered at once: the method switch then says why PCA and FastICA are missing.
  const skipped = { error: 'not computed: the analysis was cancelled' };
  const decompositions = result.cancelled ? { pca: skipped, fastica: skipped }
    : synchronousDecompositions(module, result.dataset.X, result.separation.weights.cols);
  return {
    result,
    reply: { ...summariseAnalysis(module, result), decompositions, milliseconds, synthesisReason: result.synthesisReason ?? '' },
  };
}

/** The files' labels and edited roles as analyse() and buildDataset() take them (options.labels, options.roles). */
export function trialOptions(module, files) {
  // Results saved before actor and take were kept: the default guess, as then.
  const labels = files.map((f) => {
    const guess = module.labelFromFileName(f.name, '');
    return { actor: f.actor || guess.actor, style: f.style, take: f.take || guess.take };
  });
  return { labels, roles: files.map((f) => f.roleEdits ?? null) };
}

export function summariseAnalysis(module, result) {
  const { dataset, separation } = result;
  const out = {
    cancelled: result.cancelled,
    vafDefinition: result.vafDefinition,
    dofs: dataset.dofs,
    sampleCount: dataset.sampleTrial.length,
    rowDof: dataset.rows.dof,
    rowTrial: dataset.rows.trial,
    trials: dataset.trials.map((t) => ({ name: t.name, usable: t.usable, reason: t.reason, style: t.label.style,
      keptCycles: t.gait.keptCycles, cycleDuration: t.gait.cycleDuration, speed: t.gait.speed })),
    separation: { vaf: separation.vaf, stopReason: separation.stopReason, history: separation.history,
      sources: { period: separation.sources.period, samples: separation.sources.samples },
      weights: separation.weights, delays: separation.delays, vafDefinition: result.vafDefinition },
    pcaVaf: result.pca?.vaf ?? NaN,
    emotion: null,
    emotionReason: result.emotionReason ?? '',
  };
  const e = result.emotion;
  if (result.emotionFitted && e) {
    const featuresByGamma = Array.from(e.path.gammas, (gamma, i) => module.emotionFeatures(
      { ...e.model, gamma, neutralWeights: e.path.neutralWeights[i], styleEffects: e.path.styleEffects[i] },
      { dofNames: dataset.dofs, gram: e.gram }));
    // The change measured on the data's rows does not depend on γ: analyse() gives it once.
    const measured = new Map(e.features.flatMap((s) => s.dofs.map((d) => [`${s.style}\n${d.dof}`, d.measuredChangePercent])));
    for (const f of featuresByGamma)
      for (const s of f.styles) for (const d of s.dofs) d.measuredChangePercent = measured.get(`${s.style}\n${d.dof}`) ?? NaN;
    out.emotion = {
      gammas: Array.from(e.path.gammas),
      selectedIndex: e.path.selectedIndex,
      nonZeroCounts: Array.from(e.path.nonZeroCounts),
      crossValidated: e.crossValidated,
      featuresByGamma,
      delaySummary: e.delays.summary,
      warnings: Array.from(e.warnings),
      styles: e.model.styles,
      neutral: e.model.neutral,
    };
  }
  return out;
}

// The synchronous decompositions (PCA, FastICA) of the same X with the same n as the anechoic fit,
// for the Analyse tab's method choice; a method that cannot run says why instead.
export function synchronousDecompositions(module, X, n) {
  const attempt = (fit) => {
    try {
      return fit();
    } catch (error) {
      return { error: error.message };
    }
  };
  return {
    // Unit-RMS sources (the scale in the weights, X^ unchanged), like the other two methods' sources.
    pca: attempt(() => module.pcaUnitRms(X, n)),
    fastica: attempt(() => {
      const { vaf, sources, weights, iterations, converged } = module.fastIca(X, { components: n, seed: 1 });
      return { vaf, sources, weights, iterations, converged };
    }),
  };
}

