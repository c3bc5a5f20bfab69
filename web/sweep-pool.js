// Fig. 1's cells on a pool of workers: PCA for every n (one SVD), FastICA n by n, and each anechoic
// method (with and without positive weights) as its n = 1 cell and one chain n = 2..maxSources (the
// core's warm start: n + 1 sources fitted from the n-source fit from n = 3 on, SweepOptions::warmStart,
// the default, so a chain must run in one call), each task one
// baselineSweep call of its own in whichever worker is free. Every task is computed by the same core
// function on the same X, so the rows do not depend on the pool size or on which worker ran what
// (tested: 1, 2 and 3 workers, and against one baselineSweep call under Node). Rows arrive cell by
// cell (onRows): a chain's cells as its worker reports them done.
import { runOnLanes } from './worker-pool.js';

/**
 * The page's fit options of every Fig. 1 cell (baselineSweep's): one start of at most 30 iterations
 * (the warm-started chains use one start anyway), where the CLI's table takes the main fit's 3 x 100.
 * bench/first-use.mjs times the same work natively (bench_sweep) for the browser / native ratio.
 */
export const sweepOptions = Object.freeze({ restarts: 1, maxIterations: 30, seed: 1 });

export const sweepLabel = { pca: 'PCA', fastica: 'FastICA', anechoic: 'anechoic', 'anechoic-positive': 'anechoic, positive' };
const methodOrder = Object.keys(sweepLabel);

/**
 * The tasks, in the order they are started: PCA for 1..maxSources at once, FastICA n by n (each a
 * fraction of a second), the anechoic n = 1 cells, then the two anechoic chains n = 2..maxSources
 * (the long ones, side by side on two workers).
 * With warmStart false (cold refits) every anechoic cell is a task of its own, n by n.
 */
export function sweepTasks(maxSources, { warmStart = true } = {}) {
  const tasks = [{ methods: ['pca'], minSources: 1, maxSources }];
  const cell = (method, n) => ({ methods: [method], minSources: n, maxSources: n });
  if (!warmStart) {
    for (let n = 1; n <= maxSources; ++n) for (const method of methodOrder.slice(1)) tasks.push(cell(method, n));
    return tasks;
  }
  for (let n = 1; n <= maxSources; ++n) tasks.push(cell('fastica', n));
  for (const method of methodOrder.slice(2)) tasks.push(cell(method, 1));
  if (maxSources >= 2) for (const method of methodOrder.slice(2)) tasks.push({ methods: [method], minSources: 2, maxSources });
  return tasks;
}

/** Rows {method (label), sources, vaf} of a baselineSweep answer, finite cells only. */
export function sweepRows(result) {
  const rows = [];
  result.methods.forEach((method, m) => result.sources.forEach((n, c) => {
    if (Number.isFinite(result.vaf[m][c])) rows.push({ method: sweepLabel[method] ?? method, sources: n, vaf: result.vaf[m][c] });
  }));
  return rows;
}

const rank = (row) => Object.values(sweepLabel).indexOf(row.method);
const ordered = (rows) => [...rows].sort((a, b) => rank(a) - rank(b) || a.sources - b.sources);

/**
 * Runs the sweep of X ({rows, cols, data}) for n = 1..maxSources with `options` (baselineSweep's
 * options, warmStart included) on up to `size` workers got from spawn() (each a WasmClient of
 * sweep-worker.js, initialised; it may be one that already holds X: matrixFor); `allowed` and
 * `changes` as runOnLanes (worker-pool.js) takes them: how many may work now. The rows do not depend
 * on it. onRows(rows, {done, total, running}) after every finished cell (done and total
 * count cells; running: the tasks in progress, each {methods, minSources, maxSources, current: the n
 * being fitted}); onProgress({task, worker, p}) relays a task's progress. Resolves all rows, method by
 * method and n by n. The workers are the caller's to terminate (or to keep: `workers` lists them).
 */
export async function runSweepPool({ X, options, maxSources, size, spawn, allowed, changes, workers = [], onRows = () => {}, onProgress = () => {} }) {
  const tasks = sweepTasks(maxSources, { warmStart: options.warmStart !== false });
  const cells = new Map(); // `${label}:${n}` -> row
  const total = methodOrder.length * maxSources;
  const running = new Set();
  const report = () => onRows(ordered([...cells.values()]), { done: cells.size, total, running: [...running] });
  const keep = (row) => cells.set(`${row.method}:${row.sources}`, row);
  await runOnLanes({
    count: tasks.length, size, spawn, allowed, changes, workers,
    run: async (worker, index, w) => {
      const cell = tasks[index];
      const task = { ...cell, current: cell.minSources };
      running.add(task);
      const { rows: taskRows } = await worker.call('sweep', { X: matrixFor(worker, X), options: { ...options, ...cell } }, {
        onProgress: (p) => {
          onProgress({ task, worker: w, p });
          // A chain's cell done (iteration -1): drawn now, not when the whole chain is.
          if (p.iteration === -1 && task.maxSources > task.minSources && Number.isFinite(p.vaf)) {
            keep({ method: sweepLabel[p.method] ?? p.method, sources: p.sources, vaf: p.vaf });
            task.current = Math.min(task.maxSources, p.sources + 1);
            report();
          }
        },
      });
      running.delete(task);
      taskRows.forEach(keep);
      report();
    },
  });
  return ordered([...cells.values()]);
}

/**
 * X as a worker is to be sent it: null when the worker already holds the same matrix (the X it was
 * last sent, e.g. by the main fit's pool: sweep-worker.js keeps it between calls), else X, noted as
 * the worker's. Compared by value, so X built again from the same files by the session worker counts
 * as the same.
 */
export function matrixFor(worker, X) {
  const held = worker.heldMatrix;
  if (held && (held === X || (held.rows === X.rows && held.cols === X.cols && held.data.length === X.data.length
    && held.data.every((v, i) => Object.is(v, X.data[i]))))) return null;
  worker.heldMatrix = X;
  return X;
}
