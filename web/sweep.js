// Fig. 1 in the background after each analysis: the explained variance of PCA, FastICA and the
// anechoic fit for 1-8 sources, in its own worker so that the sliders stay live in the session
// worker meanwhile. A new run stops the previous one (its worker is terminated).
import { WasmClient } from './wasm-client.js';
import { sweepMethods } from './worker-protocol.js';
import { renderSweep } from './panels/analysis-panel.js';

const options = { maxSources: 8, restarts: 1, maxIterations: 30, seed: 1 };

export class BackgroundSweep {
  #wasmBase;
  #client = null;

  constructor({ wasmBase }) {
    this.#wasmBase = wasmBase;
  }

  /** Draws Fig. 1 from `rows` (a finished run's, e.g. from the saved session) at the top of `container`. */
  show(container, rows, settings) {
    const holder = this.#holder(container);
    renderSweep(holder, rows, settings);
    document.body.dataset.sweep = 'done';
  }

  /**
   * Computes and draws Fig. 1 at the top of `container` for the session's last analysis (`settings`).
   * Resolves the rows drawn, or null when it failed or was cancelled.
   */
  async run(container, sessionClient, settings) {
    this.cancel();
    const mine = new WasmClient(new Worker(new URL('./sweep-worker.js', import.meta.url), { type: 'module' }), sweepMethods);
    this.#client = mine;
    const holder = this.#holder(container);
    // One line whatever the progress text says: a note that wrapped and unwrapped moved the plots below it.
    const note = Object.assign(document.createElement('p'), { className: 'help one-line', textContent: 'Explained variance for 1–8 sources: computing in the background…' });
    holder.append(note);
    try {
      const { X } = await sessionClient.call('datasetMatrix');
      await mine.call('init', { wasmBase: this.#wasmBase });
      const { rows } = await mine.call('sweep', { X, options }, {
        onProgress: (p) => { note.textContent = `Explained variance for 1–8 sources: ${p.method}, ${p.sources} source(s) (${p.cell} of ${p.cells})…`; },
        transfer: [X.data.buffer],
      });
      renderSweep(holder, rows, settings);
      document.body.dataset.sweep = 'done';
      return rows;
    } catch (error) {
      if (error.message !== 'cancelled') note.textContent = `The sweep failed: ${error.message}`;
      return null;
    } finally {
      if (this.#client === mine) {
        mine.terminate();
        this.#client = null;
      }
    }
  }

  #holder(container) {
    container.querySelector('#sweep-figure')?.remove();
    const holder = document.createElement('div');
    holder.id = 'sweep-figure';
    container.prepend(holder);
    return holder;
  }

  /** Stops a running sweep (its figure keeps the note it had). */
  cancel() {
    this.#client?.terminate();
    this.#client = null;
  }
}
