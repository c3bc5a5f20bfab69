// Fig. 1 in the background after each analysis: the explained variance of PCA, FastICA and the
// anechoic fit for 1..sweepSources sources (the core's limits()), in its own worker so that the sliders stay live in the session
// worker meanwhile. A new run stops the previous one (its worker is terminated).
import { WasmClient } from './wasm-client.js';
import { sweepMethods } from './worker-protocol.js';
import { renderSweep } from './panels/analysis-panel.js';

const options = { restarts: 1, maxIterations: 30, seed: 1 };

export class BackgroundSweep {
  #wasmBase;
  #client = null;
  #sources = null; // the core's limits().sweepSources, set once the module is there

  constructor({ wasmBase }) {
    this.#wasmBase = wasmBase;
  }

  /** The core's option ranges (the module's limits()): the sweep refits n = 1..sweepSources. */
  setLimits({ sweepSources }) {
    this.#sources = sweepSources;
  }

  /** Draws Fig. 1 from `rows` and `validation` (a finished run's, e.g. from the saved session) at the top of `container`. */
  show(container, rows, settings, validation = null) {
    const holder = this.#holder(container);
    renderSweep(holder, rows, settings, validation);
    document.body.dataset.sweep = 'done';
  }

  /**
   * Computes and draws Fig. 1 at the top of `container` for the session's last analysis (`settings`),
   * and offers the leave-one-actor-out validation under it (a button: it refits per actor and n, minutes
   * on the demo corpus); onValidation(validation) when that is done. Resolves the rows drawn, or null
   * when the sweep failed or was cancelled.
   */
  async run(container, sessionClient, settings, { onValidation } = {}) {
    this.cancel();
    const mine = new WasmClient(new Worker(new URL('./sweep-worker.js', import.meta.url), { type: 'module' }), sweepMethods);
    this.#client = mine;
    const holder = this.#holder(container);
    // One line whatever the progress text says: a note that wrapped and unwrapped moved the plots below it.
    const what = `Explained variance for 1–${this.#sources} sources`;
    const note = Object.assign(document.createElement('p'), { className: 'help one-line', textContent: `${what}: computing in the background…` });
    holder.append(note);
    try {
      const { X } = await sessionClient.call('datasetMatrix');
      await mine.call('init', { wasmBase: this.#wasmBase });
      const { rows } = await mine.call('sweep', { X, options: { ...options, maxSources: this.#sources } }, {
        onProgress: (p) => { note.textContent = `${what}: ${p.method}, ${p.sources} source(s) (${p.cell} of ${p.cells})…`; },
        transfer: [X.data.buffer],
      });
      renderSweep(holder, rows, settings);
      document.body.dataset.sweep = 'done';
      this.#offerValidation(holder, sessionClient, settings, rows, onValidation);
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

  #offerValidation(holder, sessionClient, settings, rows, onValidation) {
    const button = Object.assign(document.createElement('button'), { type: 'button', id: 'validate-actors', textContent: 'Held-out VAF on new actors' });
    const note = Object.assign(document.createElement('p'), { className: 'help', id: 'validation-note',
      textContent: 'Each actor left out in turn: the sources learned without them, only their weights and delays fitted — for n = 1–8 and each method, ' +
        'and the styles classified on new actors (Emotions tab). It refits everything once per actor: minutes on the demo corpus.' });
    holder.append(button, note);
    button.addEventListener('click', async () => {
      button.disabled = true;
      const mine = new WasmClient(new Worker(new URL('./sweep-worker.js', import.meta.url), { type: 'module' }), sweepMethods);
      this.#client = mine;
      document.body.dataset.validation = 'running';
      try {
        await mine.call('init', { wasmBase: this.#wasmBase });
        const { X, dofs, actors, styles, neutral } = await sessionClient.call('datasetMatrix');
        note.textContent = 'Held-out VAF (each actor left out in turn): starting…';
        const { validation } = await mine.call('validate', {
          X, dofs, actors, styles, neutral, options: { ...options, minSources: 1, classifySources: settings.sources, positive: settings.positive },
        }, {
          onProgress: (p) => { note.textContent = `Held-out VAF (each actor left out in turn): ${p.cell} of ${p.cells} fits…`; },
          transfer: [X.data.buffer],
        });
        renderSweep(holder, rows, settings, validation);
        document.body.dataset.validation = validation.done ? 'done' : 'not possible';
        onValidation?.(validation);
      } catch (error) {
        if (error.message !== 'cancelled') {
          note.textContent = `The held-out validation failed: ${error.message}`;
          button.disabled = false;
        }
        document.body.dataset.validation = 'failed';
      } finally {
        if (this.#client === mine) {
          mine.terminate();
          this.#client = null;
        }
      }
    });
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
