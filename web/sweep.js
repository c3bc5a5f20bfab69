// Fig. 1 in the background after each analysis: the explained variance of PCA, FastICA and the
// anechoic fit for 1..sweepSources sources (the core's limits()), on a pool of workers (one per core,
// one fewer while the walker plays: sweep-pool.js) so that the sliders stay live in the session worker
// meanwhile, drawn point by point as the cells finish. The workers come from the page's WorkerPool (the
// main fit's, holding X already) and go back to it when done; the held-out validation under it uses
// the same pool (validation-pool.js). A new run stops the previous one (its workers are terminated).
import { WasmClient } from './wasm-client.js';
import { sweepMethods } from './worker-protocol.js';
import { renderSweep } from './panels/analysis-panel.js';
import { runSweepPool, sweepLabel, sweepOptions as options } from './sweep-pool.js';
import { runValidationPool } from './validation-pool.js';

/**
 * Workers of the sweep at most: one per logical core (navigator.hardwareConcurrency, at most 16).
 * While the walker plays in a visible tab one core is left to the page (sweepWorkersAllowed), so that it
 * keeps its frame rate. Measured on the 2-core machine at load ~24 (bench/RESULTS.md): 2 workers took
 * Fig. 1 in 307 s with the walker at 5.3 fps, 1 worker in 274 s at 13.9 fps.
 */
export function sweepPoolSize() {
  return Math.max(1, Math.min(16, navigator.hardwareConcurrency || 1));
}

/** Workers the sweep may keep busy now: every core when the walker does not need one (paused, hidden), else one core fewer. */
export function sweepWorkersAllowed(walkerNeedsCore) {
  const cores = sweepPoolSize();
  return Math.max(1, walkerNeedsCore ? cores - 1 : cores);
}

/**
 * Workers of the main fit's starts (fit-pool.js). The sliders wait for this fit, so it takes every
 * core, the walker's too; the sweep comes after it. One per core, and one more when the starts do not
 * share out evenly over the cores: 3 starts on 2 cores then run side by side, time-shared, in about
 * 1.5 starts' time, where 2 workers take 2 starts' time (the second start of one worker runs alone).
 * The fit is the same for any pool size (fit-pool.js). With one core the session worker fits them.
 */
export function fitPoolSize(restarts = 3) {
  const cores = Math.max(1, Math.min(16, navigator.hardwareConcurrency || 1));
  if (cores === 1) return 1;
  return Math.max(1, Math.min(restarts, cores + (restarts % cores ? 1 : 0)));
}

/** A sweep-worker.js client, initialised (its module loaded from wasmBase). */
export async function spawnSweepWorker(wasmBase) {
  const client = new WasmClient(new Worker(new URL('./sweep-worker.js', import.meta.url), { type: 'module' }), sweepMethods);
  try {
    await client.call('init', { wasmBase });
  } catch (error) {
    client.terminate();
    throw error;
  }
  return client;
}

export class BackgroundSweep {
  #clients = [];
  #sources = null; // the core's limits().sweepSources, set once the module is there
  #pool;
  #walkerNeedsCore;

  /**
   * pool: the page's WorkerPool of sweep-worker.js clients; walkerNeedsCore(): true while the walker
   * plays in a visible tab (then the sweep leaves it a core).
   */
  constructor({ pool, walkerNeedsCore = () => true }) {
    this.#pool = pool;
    this.#walkerNeedsCore = walkerNeedsCore;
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
   * when the sweep failed or was cancelled. matrix: {files, settings} to build X from when the session
   * worker holds no fit of these results (they came from the cache).
   */
  async run(container, sessionClient, settings, { onValidation, matrix = null } = {}) {
    this.cancel();
    const mine = [];
    this.#clients = mine;
    const holder = this.#holder(container);
    const figure = document.createElement('div');
    // One line whatever the progress text says: a note that wrapped and unwrapped moved the plots below it.
    const what = `Explained variance for 1–${this.#sources} sources`;
    const note = Object.assign(document.createElement('p'), { className: 'help one-line', textContent: `${what}: computing in the background…` });
    holder.append(figure, note);
    document.body.dataset.sweep = 'running';
    try {
      const { X } = await sessionClient.call('datasetMatrix', matrix ?? {});
      const started = performance.now();
      const workers = [];
      const rows = await runSweepPool({
        X, options, maxSources: this.#sources, workers, ...this.#lanes(mine),
        onRows: (partial, { done, total, running }) => {
          renderSweep(figure, partial, settings);
          const now = running.map((t) => `${sweepLabel[t.methods[0]]} n = ${t.current}`).join(', ');
          note.textContent = `${what}: ${done} of ${total} cells on ${running.length || 1} worker${running.length > 1 ? 's' : ''}${now ? ` (running: ${now})` : ''}…`;
          document.body.dataset.sweepCells = String(done);
        },
      });
      document.body.dataset.sweepSeconds = ((performance.now() - started) / 1000).toFixed(1);
      document.body.dataset.sweepWorkers = String(workers.filter(Boolean).length); // the workers that took a task
      if (this.#clients === mine) {
        this.#pool.give(mine); // idle now, holding X: the next analysis's starts or sweep take them
        mine.length = 0;
      }
      renderSweep(holder, rows, settings);
      document.body.dataset.sweep = 'done';
      this.#offerValidation(holder, sessionClient, settings, rows, onValidation, matrix);
      return rows;
    } catch (error) {
      note.textContent = error.message === 'cancelled' ? `${what}: stopped.` : `The sweep failed: ${error.message}`;
      return null;
    } finally {
      if (this.#clients === mine) this.cancel();
    }
  }

  /** Fig. 1 not computed for results shown from the cache: a button at the top of `container` starts it (start()). */
  offer(container, start) {
    const holder = this.#holder(container);
    const note = Object.assign(document.createElement('p'), { className: 'help',
      textContent: `Fig. 1 (explained variance for 1–${this.#sources} sources) was not kept with these results: it refits every n in the background.` });
    const button = Object.assign(document.createElement('button'), { type: 'button', id: 'compute-sweep', textContent: 'Compute Fig. 1' });
    button.addEventListener('click', start, { once: true });
    holder.append(note, button);
  }

  /**
   * The pool's lanes for a run whose clients are `mine` (runOnLanes's size, spawn, allowed, changes):
   * one worker per core from the page's pool, one core left to the walker while it plays in a visible
   * tab; a worker that starts after the run was cancelled is terminated.
   */
  #lanes(mine) {
    const size = sweepPoolSize();
    return {
      size,
      spawn: async () => {
        if (this.#clients !== mine) throw new Error('cancelled');
        const client = await this.#pool.take();
        if (this.#clients !== mine) { // cancelled while it started: not one of the terminated
          client.terminate();
          throw new Error('cancelled');
        }
        mine.push(client);
        return client;
      },
      allowed: () => Math.min(size, sweepWorkersAllowed(!document.hidden && this.#walkerNeedsCore())),
      // The walker's state is read every half second (and at once when the tab is hidden or shown).
      changes: (notify) => {
        const timer = setInterval(notify, 500);
        document.addEventListener('visibilitychange', notify);
        return () => {
          clearInterval(timer);
          document.removeEventListener('visibilitychange', notify);
        };
      },
    };
  }

  #offerValidation(holder, sessionClient, settings, rows, onValidation, matrix) {
    const button = Object.assign(document.createElement('button'), { type: 'button', id: 'validate-actors', textContent: 'Held-out VAF on new actors' });
    const note = Object.assign(document.createElement('p'), { className: 'help', id: 'validation-note',
      textContent: 'Each actor left out in turn: the sources learned without them, only their weights and delays fitted — for n = 1–8 and each method, ' +
        'and the styles classified on new actors (Emotions tab). It refits everything once per actor: minutes on the demo corpus.' });
    holder.append(button, note);
    button.addEventListener('click', async () => {
      button.disabled = true;
      this.cancel();
      const mine = [];
      this.#clients = mine;
      document.body.dataset.validation = 'running';
      const what = 'Held-out VAF (each actor left out in turn)';
      try {
        const { X, dofs, actors, styles, neutral } = await sessionClient.call('datasetMatrix', matrix ?? {});
        note.textContent = `${what}: starting…`;
        const started = performance.now();
        const workers = [];
        const validation = await runValidationPool({
          X, dofs, groups: actors, styles, neutral, workers, ...this.#lanes(mine),
          options: { ...options, minSources: 1, classifySources: settings.sources, positive: settings.positive },
          onCells: ({ done, total, running }) => {
            note.textContent = `${what}: ${done} of ${total} fits on ${Math.max(1, running + 1)} worker${running ? 's' : ''}…`;
          },
        });
        document.body.dataset.validationSeconds = ((performance.now() - started) / 1000).toFixed(1);
        document.body.dataset.validationWorkers = String(workers.filter(Boolean).length);
        if (this.#clients === mine) {
          this.#pool.give(mine);
          mine.length = 0;
        }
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
        if (this.#clients === mine) this.cancel();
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

  /** Stops a running sweep or validation: its workers are terminated (its figure keeps the note it had). */
  cancel() {
    for (const client of this.#clients) client.terminate();
    this.#clients = [];
  }
}
