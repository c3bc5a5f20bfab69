// The Stimuli tab: the parameter form, the live preview, frame-exact rendering of one stimulus.
// Its worker (stimulus-worker.js) owns the core's StimulusStudio; the model is the sliders' model
// (fetched from the session worker when it changed) unless a model file was opened here.
import { WasmClient } from '../wasm-client.js';
import { stimulusMethods } from '../worker-protocol.js';
import { part } from '../panels/dom.js';
import { download } from '../exports/download.js';
import { DisplayForm } from './display-form.js';
import { Preview } from './preview.js';
import { renderStimulus, stimulusStem } from './render.js';
import { videoFormats } from './video-formats.js';
import { ZipWriter } from './zip-writer.js';

const designFormat = { format: 'anechoic-lab-stimulus-design', version: 1 };

export class StudioPanel {
  #root;
  #wasmBase;
  #getSessionClient;
  #styleValues;
  #client = null;
  #ready = null;
  #workerReady = null;
  #modelText = null;     // the text the worker's StimulusStudio was made from
  #modelStale = true;    // the sliders' model changed since
  #formFilled = false;   // the form shows the core's defaults once a model exists
  #appVersion = '';
  #abort = null;

  constructor(root, { wasmBase, getSessionClient, styleValues }) {
    this.#root = root;
    this.#wasmBase = wasmBase;
    this.#getSessionClient = getSessionClient;
    this.#styleValues = styleValues;
    const $ = (id) => part(root, id);
    this.$ = $;
    this.form = new DisplayForm($('stim-form'));
    this.preview = new Preview($('stim-preview'), $('stim-timing'));
    $('stim-preview-button').addEventListener('click', () => this.#togglePreview());
    $('stim-render').addEventListener('click', () => this.#renderOne());
    $('stim-cancel').addEventListener('click', () => this.#abort?.abort());
    for (const id of ['stim-width', 'stim-height', 'stim-fps']) $(id).addEventListener('change', () => this.#showSupport());
  }

  /** The sliders' model changed (or went): the next stimulus is made from the new one. */
  modelChanged() {
    this.#modelStale = true;
    if (this.#ready) this.#ready = this.#ready.then(() => this.#refreshModel());
  }

  // The form, the model line and the encoder line for the sliders' model (or why there is none).
  async #refreshModel() {
    try {
      await this.#useSlidersModel();
    } catch (error) {
      this.$('stim-model').textContent = `No model for the stimuli yet (${error.message}).`;
    }
    await this.#showSupport();
  }

  /** Starts the worker and fills the form with the core's defaults (once, when the tab is first opened). */
  activate() {
    this.#ready ??= (async () => {
      await this.#startWorker();
      await this.#refreshModel();
      this.#root.dataset.studio = 'ready';
    })();
    return this.#ready;
  }

  #startWorker() {
    this.#workerReady ??= (async () => {
      this.#client = new WasmClient(new Worker(new URL('./stimulus-worker.js', import.meta.url), { type: 'module' }), stimulusMethods);
      ({ appVersion: this.#appVersion } = await this.#client.call('init', { wasmBase: this.#wasmBase }));
    })();
    return this.#workerReady;
  }

  async #useSlidersModel() {
    await this.#startWorker();
    if (!this.#modelStale && this.#modelText) return;
    const { text } = await this.#getSessionClient().call('modelJson');
    if (text !== this.#modelText) {
      await this.#client.call('setModel', { text });
      this.#modelText = text;
      const [first] = (await this.#client.call('expand', { design: JSON.stringify({ ...designFormat, base: {} }) })).stimuli;
      if (!this.#formFilled) this.form.fill(first.parameters);
      this.#formFilled = true;
    }
    this.#modelStale = false;
    this.$('stim-model').textContent = `Model: the sliders' model (${(text.length / 1024).toFixed(0)} KiB).`;
  }

  /** The design of the one stimulus the form describes (style: the sliders' values, if ticked). */
  singleDesign() {
    const base = this.form.read();
    base.style = this.$('stim-use-sliders').checked ? { ...this.#styleValues() } : {};
    return JSON.stringify({ ...designFormat, base });
  }

  // Makes stimulus `index` of `design` in the worker, with the parameters it was made with.
  async #make(design, index, bvh = false) {
    const [made, { stimuli }] = await Promise.all([
      this.#client.call('make', { design, index, bvh }), this.#client.call('expand', { design })]);
    return { ...made, parameters: stimuli[index].parameters };
  }

  #say(text, severity = 'info') {
    const status = this.$('stim-status');
    status.textContent = text;
    status.dataset.severity = severity;
  }

  async #togglePreview() {
    const button = this.$('stim-preview-button');
    if (this.preview.playing) {
      this.preview.stop();
      button.textContent = 'Preview';
      return;
    }
    try {
      await this.#useSlidersModel();
      const stimulus = await this.#make(this.singleDesign(), 0);
      button.textContent = 'Stop preview';
      this.#say(`Preview: ${stimulus.frames} frames at ${stimulus.fps} fps, ${stimulus.dots} dots, ${stimulus.parameters.width}×${stimulus.parameters.height} px shown smaller.`);
      await this.preview.play(stimulus);
    } catch (error) {
      this.#say(error.message, 'error');
    }
  }

  async #showSupport() {
    if (!this.#client) return;
    const p = this.form.read();
    const w = Number(p.width);
    const h = Number(p.height);
    const fps = Number(p.fps);
    if (![w, h, fps].every((v) => Number.isFinite(v) && v > 0)) return;
    const { encoderSupport } = await import('./video-encoder.js');
    const support = await encoderSupport(w, h, fps);
    this.support = support;
    const can = (key) => `${videoFormats[key].label} ${support[key] ? 'yes' : 'no'}`;
    this.$('stim-support').textContent = `This browser's video encoder (WebCodecs, at ${w}×${h}, ${fps} fps): ${can('webm')}, ${can('mp4')}; ` +
      'PNG frames always.';
    for (const option of this.$('stim-format').options) if (videoFormats[option.value]) option.disabled = !support[option.value];
    this.$('stim-support').dataset.webm = String(support.webm);
    this.$('stim-support').dataset.mp4 = String(support.mp4);
  }

  // Runs `job(signal, progress)` with the progress bar and the Cancel button; one job at a time.
  async #withProgress(job) {
    const bar = this.$('stim-progress');
    const buttons = [this.$('stim-render')];
    this.#abort = new AbortController();
    bar.hidden = false;
    bar.value = 0;
    this.$('stim-cancel').disabled = false;
    for (const b of buttons) b.disabled = true;
    try {
      return await job(this.#abort.signal, (fraction) => (bar.value = fraction));
    } finally {
      this.#abort = null;
      bar.hidden = true;
      this.$('stim-cancel').disabled = true;
      for (const b of buttons) b.disabled = false;
    }
  }

  async #renderOne() {
    const format = this.$('stim-format').value;
    try {
      await this.#useSlidersModel();
      await this.#showSupport();
      if (videoFormats[format] && !this.support?.[format]) throw new Error(`this browser cannot encode ${videoFormats[format].label} at this size`);
      const design = this.singleDesign();
      const stimulus = await this.#make(design, 0);
      stimulus.id = 'stimulus';
      const started = performance.now();
      const files = await this.#withProgress((signal, progress) => renderStimulus(stimulus, {
        format, appVersion: this.#appVersion, signal, onProgress: (k) => progress(k / stimulus.frames),
      }));
      const seconds = (performance.now() - started) / 1000;
      const timing = `${stimulus.frames} frames at ${stimulus.fps} fps rendered in ${seconds.toFixed(2)} s ` +
        `(${((stimulus.frames / stimulus.fps) / seconds).toFixed(2)}× real time)`;
      if (format === 'png') {
        const zip = new ZipWriter();
        for (const { name, bytes } of files) zip.add(name, bytes);
        download(await zip.finish(), `${stimulusStem(stimulus)}_png.zip`);
      } else {
        download(new Blob([files[0].bytes], { type: videoFormats[format].mime }), files[0].name);
      }
      this.#root.dataset.lastRender = JSON.stringify({ format, frames: stimulus.frames, fps: stimulus.fps, seconds });
      this.#say(`Saved: ${timing}.`);
    } catch (error) {
      this.#say(error.message === 'cancelled' ? 'Rendering cancelled: nothing saved.' : error.message, error.message === 'cancelled' ? 'info' : 'error');
    }
  }
}
