// Idle sweep-worker.js clients kept between the main fit's starts (fit-pool.js) and Fig. 1's cells
// (sweep-pool.js), so that each worker compiles the wasm once and keeps the X it was sent (matrixFor):
// the sweep that follows an analysis then sends its workers nothing but the tasks.
export class WorkerPool {
  #spawn;
  #idle = [];

  /** spawn(): a new client, initialised (spawnSweepWorker). */
  constructor(spawn) {
    this.#spawn = spawn;
  }

  /** One worker: an idle one (the longest idle first), else a new one. */
  take() {
    return this.#idle.length ? Promise.resolve(this.#idle.shift()) : this.#spawn();
  }

  /** Workers done with their work (not terminated, nothing pending), kept for the next. */
  give(workers) {
    for (const worker of workers) if (worker && !this.#idle.includes(worker)) this.#idle.push(worker);
  }

  get idle() {
    return this.#idle.length;
  }

  /** Terminates the idle workers (e.g. when the data they hold are gone). */
  clear() {
    for (const worker of this.#idle.splice(0)) worker.terminate();
  }
}
