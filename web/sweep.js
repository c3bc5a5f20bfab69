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

  /** Computes and draws Fig. 1 at the top of `container` for the session's last analysis (`settings`). */
  async run(container, sessionClient, settings) {
    this.cancel();
    const mine = new WasmClient(new Worker(new URL('./sweep-worker.js', import.meta.url), { type: 'module' }), sweepMethods);
    this.#client = mine;
    const holder = document.createElement('div');
    holder.id = 'sweep-figure';
    const note = Object.assign(document.createElement('p'), { className: 'help', textContent: 'Explained variance for 1–8 sources: computing in the background…' });
    holder.append(note);
    container.prepend(holder);
    try {
      const { X } = await sessionClient.call('datasetMatrix');
      await mine.call('init', { wasmBase: this.#wasmBase });
      const { rows } = await mine.call('sweep', { X, options }, {
        onProgress: (p) => { note.textContent = `Explained variance for 1–8 sources: ${p.method}, ${p.sources} source(s) (${p.cell} of ${p.cells})…`; },
        transfer: [X.data.buffer],
      });
      renderSweep(holder, rows, settings);
      document.body.dataset.sweep = 'done';
    } catch (error) {
      if (error.message !== 'cancelled') note.textContent = `The sweep failed: ${error.message}`;
    } finally {
      if (this.#client === mine) {
        mine.terminate();
        this.#client = null;
      }
    }
  }

  /** Stops a running sweep (its figure keeps the note it had). */
  cancel() {
    this.#client?.terminate();
    this.#client = null;
  }
}
