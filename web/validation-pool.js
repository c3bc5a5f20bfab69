// The held-out validation (leave-one-actor-out, validateAcrossActors) on a pool of workers: each
// (method, n, fold) cell computed alone (validationCell) in whichever worker is free, the cells then
// joined by one worker (validate with options.cells). Every cell is computed by the same core
// function on the same X with the same options, so the validation does not depend on the pool size
// or on which worker ran what (tested: 1, 2 and 3 workers against validateAcrossActors alone, under
// Node with the real wasm).
import { runOnLanes } from './worker-pool.js';
import { matrixFor } from './sweep-pool.js';

/**
 * Runs the validation of X ({rows, cols, data}; `dofs` rows per sample, one group and style per
 * sample) with `options` (validateAcrossActors's) on up to `size` workers from spawn() (sweep-worker.js
 * clients, initialised, perhaps holding X already: matrixFor), `allowed`/`changes` as runOnLanes takes
 * them. onCells({done, total, running}) after every cell. Resolves the validation (validateAcrossActors's
 * answer, joined in the first worker; {done: false, reason} when the data cannot be validated).
 */
export async function runValidationPool({ X, dofs, groups, styles, neutral, options, size, spawn, allowed, changes,
  workers = [], onCells = () => {} }) {
  const first = await spawn();
  const { count } = await first.call('validationCells', { X: matrixFor(first, X), dofs, groups, styles, options });
  // Data that cannot be validated: the core's own answer (done: false, the reason), no cell computed.
  const join = async (cells) => (await first.call('validate', { X: null, dofs, actors: groups, styles, neutral, options: { ...options, cells } })).validation;
  if (!count) return join([]);
  const cells = new Array(count);
  let done = 0;
  let running = 0;
  let firstLaneStarted = false; // the first lane works on the worker that counted the cells
  await runOnLanes({
    count, size, allowed, changes, workers,
    spawn: () => {
      if (firstLaneStarted) return spawn();
      firstLaneStarted = true;
      return Promise.resolve(first);
    },
    run: async (worker, index) => {
      ++running;
      const { cell } = await worker.call('validationCell', { X: matrixFor(worker, X), dofs, groups, styles, options, index });
      --running;
      cells[index] = cell;
      onCells({ done: ++done, total: count, running });
    },
  });
  return join(cells);
}
