// Fig. 1's cells on a pool of workers: PCA for every n (one SVD), then n by n FastICA, anechoic and
// anechoic with positive weights, each cell (method, n) one baselineSweep call of its own in
// whichever worker is free. Every cell is computed independently by the same core function on the
// same X, so the rows do not depend on the pool size or on which worker ran what (tested: 1, 2 and
// 3 workers, and against one baselineSweep call under Node). Rows arrive cell by cell (onRows).

export const sweepLabel = { pca: 'PCA', fastica: 'FastICA', anechoic: 'anechoic', 'anechoic-positive': 'anechoic, positive' };
const methodOrder = Object.keys(sweepLabel);

/** The cells, in the order they are started: PCA for 1..maxSources at once, then n by n. */
export function sweepTasks(maxSources) {
  const tasks = [{ methods: ['pca'], minSources: 1, maxSources }];
  for (let n = 1; n <= maxSources; ++n) for (const method of methodOrder.slice(1)) tasks.push({ methods: [method], minSources: n, maxSources: n });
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
 * Runs the sweep of X ({rows, cols, data}) for n = 1..maxSources with `options` (separation options)
 * on `size` workers made by spawn() (each a WasmClient of sweep-worker.js, initialised). onRows(rows,
 * {done, total, running}) after every finished cell; onProgress({task, p}) relays a cell's progress.
 * Resolves all rows, method by method and n by n. The workers are the caller's to terminate.
 */
export async function runSweepPool({ X, options, maxSources, size, spawn, onRows = () => {}, onProgress = () => {} }) {
  const tasks = sweepTasks(maxSources);
  const workers = await Promise.all(Array.from({ length: Math.max(1, Math.min(size, tasks.length)) }, () => spawn()));
  const rows = [];
  const running = new Set();
  let next = 0;
  let done = 0;
  await Promise.all(workers.map(async (worker, w) => {
    let sent = false; // each worker gets X once (a copy), then only the cells
    while (next < tasks.length) {
      const task = tasks[next++];
      running.add(task);
      const { rows: cellRows } = await worker.call('sweep', { X: sent ? null : X, options: { ...options, ...task } }, {
        onProgress: (p) => onProgress({ task, worker: w, p }),
      });
      sent = true;
      running.delete(task);
      rows.push(...cellRows);
      onRows(ordered(rows), { done: ++done, total: tasks.length, running: [...running] });
    }
  }));
  return ordered(rows);
}
