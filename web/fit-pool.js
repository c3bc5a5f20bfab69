// The main fit's restarts on a pool of workers (issue #18): restart r of the anechoic fit
// (separateRestart) in whichever worker is free, the restarts then joined by the session worker's
// analyse (options.restartFits), which keeps the best and polishes it exactly as one fit of all the
// restarts does. Each restart is computed by the same core function on the same X with the same
// options, so the analysis does not depend on the pool size or on which worker ran what (tested:
// 1 and 2 workers against analyse alone, under Node with the real wasm).
import { matrixFor } from './sweep-pool.js';

/**
 * The separation options of analyse's fit of X as the dataset left it (`selection`, the dataset's
 * cycle selection): a whole clip does not wrap around, so its fit is not periodic (analysis.cpp).
 */
export function restartOptions(settings, selection) {
  return selection === 'whole clip' ? { ...settings, periodic: false } : { ...settings };
}

/**
 * Runs restarts 0..restarts-1 of the fit of X ({rows, cols, data}) with `options` on `workers`
 * (clients of sweep-worker.js, initialised, perhaps holding X already: matrixFor; the caller's to terminate or keep). onProgress({restart,
 * iteration, vaf, worker}) relays each restart's iterations, onDone(restart) follows each restart's
 * fit. Resolves the restart fits in restart order. Cancelling: terminate the workers (nothing is
 * answered), or set `cancel` (an Int32Array on shared memory): every restart then stops at its
 * next iteration, so the fits answered end at a cancelled one, and separateRestarts (analyse's
 * restartFits) gives the best model so far, as a cancelled fit in one worker does.
 */
export async function runRestartPool({ X, options, restarts, workers, cancel = null, onProgress = () => {}, onDone = () => {} }) {
  const fits = new Array(restarts);
  let next = 0;
  await Promise.all(workers.slice(0, Math.max(1, Math.min(workers.length, restarts))).map(async (worker, w) => {
    while (next < restarts) {
      const restart = next++;
      // Each worker gets X once (a copy; none if it holds it already), then only restart numbers.
      const { fit } = await worker.call('restart', { X: matrixFor(worker, X), options, restart, cancel: cancel?.buffer ?? null }, {
        onProgress: (p) => onProgress({ ...p, worker: w }),
      });
      fits[restart] = fit;
      onDone(restart);
    }
  }));
  return fits;
}
