// Idle sweep-worker.js clients kept between the main fit's starts (fit-pool.js) and Fig. 1's cells
// (sweep-pool.js), so that each worker compiles the wasm once and keeps the X it was sent (matrixFor):
// the sweep that follows an analysis then sends its workers nothing but the tasks.
export class WorkerPool {
  #spawn;
  #idle = [];
  #starting = []; // promises of workers started by warm(), not yet idle

  /** spawn(): a new client, initialised (spawnSweepWorker). */
  constructor(spawn) {
    this.#spawn = spawn;
  }

  /** One worker: an idle one (the longest idle first), else one being started by warm(), else a new one. */
  take() {
    if (this.#idle.length) return Promise.resolve(this.#idle.shift());
    return this.#starting.shift() ?? this.#spawn();
  }

  /**
   * Starts workers until `count` are idle or starting (e.g. at a click that waits for the demo walks:
   * the wasm compiles meanwhile). A worker that fails to start is not kept.
   */
  warm(count) {
    while (this.#idle.length + this.#starting.length < count) {
      const starting = this.#spawn();
      this.#starting.push(starting);
      starting.catch(() => {}).finally(() => {
        const at = this.#starting.indexOf(starting);
        if (at < 0) return; // taken meanwhile: its taker has it
        this.#starting.splice(at, 1);
        starting.then((worker) => this.#idle.push(worker), () => {});
      });
    }
  }

  /** Workers done with their work (not terminated, nothing pending), kept for the next. */
  give(workers) {
    for (const worker of workers) if (worker && !this.#idle.includes(worker)) this.#idle.push(worker);
  }

  get idle() {
    return this.#idle.length;
  }

  /** Terminates the idle workers and those starting. */
  clear() {
    for (const worker of this.#idle.splice(0)) worker.terminate();
    for (const starting of this.#starting.splice(0)) starting.then((worker) => worker.terminate(), () => {});
  }
}

/**
 * Runs tasks 0..count-1 on up to `size` lanes, each lane with a worker of its own from spawn() (got
 * when the lane takes its first task, kept for its next ones, listed in `workers`), run(worker, task,
 * lane) resolving when the task is done. `allowed()` (default: all `size`) is how many lanes may work
 * now, read before each task is handed out, and `changes(notify)` (returns a function that
 * unsubscribes) calls notify() when it may have changed: a lane beyond allowed() takes no new task
 * (its task in progress runs to its end) until allowed() grows. Lane 0 always works.
 */
export async function runOnLanes({ count, size, spawn, run, allowed = () => size, changes = () => () => {}, workers = [] }) {
  const lanes = Math.max(1, Math.min(size, count));
  // Lanes beyond allowed() wait here; woken when it may have changed, a task is taken or one ends.
  let wake = () => {};
  let woken = null;
  const notify = () => wake();
  const unsubscribe = changes(notify);
  let next = 0;
  const lane = async (w) => {
    let worker = null;
    while (next < count) {
      if (w > 0 && w >= allowed()) {
        woken ??= new Promise((resolve) => (wake = () => { woken = null; resolve(); }));
        await woken;
        continue;
      }
      worker ??= await spawn();
      workers[w] = worker;
      if (next >= count) break; // the others took the last tasks while this worker started
      const task = next++;
      notify();
      await run(worker, task, w);
      notify();
    }
  };
  try {
    await Promise.all(Array.from({ length: lanes }, (_, w) => lane(w)));
  } finally {
    unsubscribe();
    notify();
  }
}
