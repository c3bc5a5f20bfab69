// A second worker for the background sweep of the paper's Fig. 1 (PCA, FastICA, anechoic with
// and without positivity, n = 1..sweepSources of the core's limits()), so the sliders stay live in the main worker meanwhile.
import { serve, loadModule, sweepMethods } from './worker-protocol.js';

let moduleReady = null;

serve(sweepMethods, {
  async init({ wasmBase }) {
    moduleReady = loadModule(wasmBase);
    await moduleReady;
    return {};
  },

  async sweep({ X, options }, progress) {
    const module = await moduleReady;
    let last = 0;
    const result = module.baselineSweep(X, options, (p) => {
      if (p.cell !== last) progress(p);
      last = p.cell;
    });
    const label = { pca: 'PCA', fastica: 'FastICA', anechoic: 'anechoic', 'anechoic-positive': 'anechoic, positive' };
    const rows = [];
    result.methods.forEach((method, m) => result.sources.forEach((n, c) => {
      if (Number.isFinite(result.vaf[m][c])) rows.push({ method: label[method] ?? method, sources: n, vaf: result.vaf[m][c] });
    }));
    return { rows };
  },

  // Leave-one-actor-out (validateAcrossActors): held-out VAF per n and method, the n it supports,
  // and the styles classified on new actors. {done: false, reason} when the data cannot answer.
  async validate({ X, dofs, actors, styles, neutral, options }, progress) {
    const module = await moduleReady;
    let last = 0;
    const validation = module.validateAcrossActors(X, dofs, actors, styles, neutral, options, (p) => {
      if (p.cell !== last) progress(p);
      last = p.cell;
    });
    return { validation };
  },
});
