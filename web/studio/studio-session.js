// The studio's worker and the model it makes stimuli from: the sliders' model (fetched from the
// session worker whenever it changed), or the model file of a manifest someone sent (until the
// sliders' model changes again). Every stimulus is made by the core in that worker.
import { WasmClient } from '../wasm-client.js';
import { stimulusMethods } from '../worker-protocol.js';

export const designFormat = { format: 'anechoic-lab-stimulus-design', version: 2 };

export class StudioSession {
  #wasmBase;
  #getSessionClient;
  #started = null;
  #stale = true;          // the sliders' model changed since it was fetched
  client = null;
  appVersion = '';
  modelText = null;       // the text the worker's StimulusStudio was made from
  modelFile = 'model.json'; // the name the manifest records for it
  modelLine = '';         // what the page says about it

  constructor({ wasmBase, getSessionClient }) {
    this.#wasmBase = wasmBase;
    this.#getSessionClient = getSessionClient;
  }

  start() {
    this.#started ??= (async () => {
      this.client = new WasmClient(new Worker(new URL('./stimulus-worker.js', import.meta.url), { type: 'module' }), stimulusMethods);
      ({ appVersion: this.appVersion } = await this.client.call('init', { wasmBase: this.#wasmBase }));
    })();
    return this.#started;
  }

  /** The sliders' model changed or went. */
  markStale() {
    this.#stale = true;
  }

  /** Makes sure the worker has a current model; returns true when it is a new one. Throws when there is none. */
  async ensureModel() {
    await this.start();
    if (!this.#stale && this.modelText) return false;
    const { text } = await this.#getSessionClient().call('modelJson');
    const changed = text !== this.modelText;
    if (changed) await this.client.call('setModel', { text });
    this.modelText = text;
    this.modelFile = 'model.json';
    this.modelLine = `Model: the sliders' model (${(text.length / 1024).toFixed(0)} KiB).`;
    this.#stale = false;
    return changed;
  }

  /** A manifest and its model from someone else: checked in the worker; only then the model in use. */
  async openManifest({ manifestText, modelText, modelFile }) {
    await this.start();
    const check = await this.client.call('openManifest', { manifestText, modelText });
    this.modelText = modelText;
    this.modelFile = modelFile;
    this.#stale = false;
    this.modelLine = `Model: ${modelFile} from the manifest (SHA-256 ${check.modelSha256.slice(0, 12)}…, ` +
      `made by Anechoic Lab ${check.appVersion}); the sliders' model is used again when it changes.`;
    return check;
  }

  /** The parameters of every stimulus of `design` (the core's values). */
  async expand(design) {
    return (await this.client.call('expand', { design: typeof design === 'string' ? design : JSON.stringify(design) })).stimuli;
  }

  /** Stimulus `index` of `design`, made by the core, with the parameters it was made with. */
  async make(design, index, bvh = false) {
    const [made, stimuli] = await Promise.all([this.client.call('make', { design, index, bvh }), this.expand(design)]);
    return { ...made, parameters: stimuli[index].parameters };
  }
}
