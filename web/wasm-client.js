// Promise-based client for the worker that owns the wasm module.
// Each request carries an id; the worker answers with a result or an error, and may
// send progress messages for the same id before that. `methods` is the worker's method list
// (worker-protocol.js): a call to any other name throws at once.

export class WasmClient {
  #worker;
  #methods;
  #nextId = 1;
  #pending = new Map();

  constructor(worker, methods) {
    if (!Array.isArray(methods)) throw new Error('WasmClient needs the worker\'s method list (worker-protocol.js)');
    this.#worker = worker;
    this.#methods = methods;
    worker.addEventListener('message', (event) => this.#receive(event.data));
    worker.addEventListener('error', (event) => this.#failAll(new Error(`worker failed: ${event.message ?? 'unknown error'}`)));
  }

  /** Calls `method` in the worker. `onProgress` receives progress payloads; `transfer` lists transferables. */
  call(method, args = {}, { onProgress, transfer = [] } = {}) {
    if (!this.#methods.includes(method)) throw new Error(`unknown worker method '${method}'`);
    const id = this.#nextId++;
    return new Promise((resolve, reject) => {
      this.#pending.set(id, { resolve, reject, onProgress });
      this.#worker.postMessage({ id, method, args }, transfer);
    });
  }

  /** Stops the worker; every pending request fails with Error('cancelled'). */
  terminate() {
    this.#worker.terminate();
    this.#failAll(new Error('cancelled'));
  }

  #receive({ id, kind, payload }) {
    const request = this.#pending.get(id);
    if (!request) return;
    if (kind === 'progress') {
      request.onProgress?.(payload);
      return;
    }
    this.#pending.delete(id);
    if (kind === 'result') request.resolve(payload);
    else request.reject(new Error(payload));
  }

  #failAll(error) {
    for (const request of this.#pending.values()) request.reject(error);
    this.#pending.clear();
  }
}
