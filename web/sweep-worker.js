// A worker of the background sweep of the paper's Fig. 1 (PCA, FastICA, anechoic with and without
// positivity, n = 1..sweepSources of the core's limits()), one of a pool (sweep-pool.js), so the
// sliders stay live in the session worker meanwhile; the main fit's restarts (fit-pool.js), the
// emotion model's cross-validation folds (emotion-cv-pool.js) and the held-out validation's cells.
import { serve, loadModule, sweepMethods } from './worker-protocol.js';
import { sweepRows } from './sweep-pool.js';

let moduleReady = null;
let matrix = null; // X of the sweep, the restarts or the validation, kept between calls

// X is sent with a worker's first call and kept for the next ones (X: null).
function held(X, method) {
  if (X) matrix = X;
  if (!matrix) throw new Error(`${method}: no data matrix sent to this worker yet`);
  return matrix;
}

serve(sweepMethods, {
  async init({ wasmBase }) {
    moduleReady = loadModule(wasmBase);
    await moduleReady;
    return {};
  },

  // One or more cells of Fig. 1 (options: baselineSweep's, e.g. one method and one n: sweep-pool.js).
  async sweep({ X = null, options }, progress) {
    const module = await moduleReady;
    let last = 0;
    const result = module.baselineSweep(held(X, 'sweep'), options, (p) => {
      if (p.cell !== last) progress(p);
      last = p.cell;
    });
    return { rows: sweepRows(result) };
  },

  // One restart of the main fit (fit-pool.js): X sent with the worker's first restart, as for the sweep.
  // cancel: the page's shared flag (cross-origin isolated pages); once set, the restart stops at its
  // next iteration and answers with its fit so far (stop 'cancelled').
  async restart({ X = null, options, restart, cancel = null }, progress) {
    const module = await moduleReady;
    const flag = cancel ? new Int32Array(cancel) : null;
    const fit = module.separateRestart(held(X, 'restart'), options, restart, (p) => {
      progress(p);
      return !(flag && Atomics.load(flag, 0));
    });
    return { fit };
  },

  // Folds first..first + count - 1 of the emotion model's cross-validation (emotion-cv-pool.js), of the
  // trials the session worker built for the analysis that joins them.
  async emotionCvFolds({ trials, first, count }) {
    return { folds: (await moduleReady).emotionCvFolds(trials, first, count) };
  },

  // Leave-one-actor-out (validateAcrossActors): held-out VAF per n and method, the n it supports,
  // and the styles classified on new actors. {done: false, reason} when the data cannot answer.
  // With options.cells (validation-pool.js) the cells computed apart are joined. X as for the sweep.
  async validate({ X = null, dofs, actors, styles, neutral, options }, progress) {
    const module = await moduleReady;
    const validation = module.validateAcrossActors(held(X, 'validate'), dofs, actors, styles, neutral, options, progress);
    return { validation };
  },

  // The validation's cells for the pool (validation-pool.js): how many, and one of them.
  async validationCells({ X = null, dofs, groups, styles, options }) {
    return (await moduleReady).validationCells(held(X, 'validationCells'), dofs, groups, styles, options);
  },
  async validationCell({ X = null, dofs, groups, styles, options, index }) {
    return { cell: (await moduleReady).validationCell(held(X, 'validationCell'), dofs, groups, styles, options, index) };
  },
});
