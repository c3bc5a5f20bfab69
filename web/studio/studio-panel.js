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
import { DesignTable } from './design-table.js';
import { makeSet } from './set-export.js';
import { readManifestFiles } from './manifest-files.js';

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
  #modelFile = 'model.json'; // the name the manifest records for the model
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
    $('stim-glb').addEventListener('click', () => this.#saveGlb());
    $('stim-cancel').addEventListener('click', () => this.#abort?.abort());
    for (const id of ['stim-width', 'stim-height', 'stim-fps']) $(id).addEventListener('change', () => this.#showSupport());
    this.table = new DesignTable($('stim-factors'), { onChange: () => this.#showCount() });
    $('stim-add-factor').addEventListener('click', () => this.table.addFactor());
    $('stim-repetitions').addEventListener('change', () => this.#showCount());
    $('stim-form').addEventListener('change', () => this.#showCount());
    $('stim-estimate').addEventListener('click', () => this.#estimate());
    $('stim-make-set').addEventListener('click', () => this.#makeSet());
    $('stim-manifest-input').addEventListener('change', (event) => this.#openManifest(event));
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
    await this.#showCount();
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
    this.#modelFile = 'model.json';
    this.$('stim-model').textContent = `Model: the sliders' model (${(text.length / 1024).toFixed(0)} KiB).`;
    this.table.setStyles(Object.keys(this.#styleValues()));
  }

  /** The design of the whole set: the form's parameters as base, the table's factors, the repetitions. */
  setDesign() {
    const base = JSON.parse(this.singleDesign()).base;
    const repetitions = this.$('stim-repetitions').value;
    return JSON.stringify({ ...designFormat, base, factors: this.table.factors(),
      repetitions: Number.isFinite(Number(repetitions)) && repetitions !== '' ? Number(repetitions) : repetitions });
  }

  #media() {
    return { video: this.$('stim-set-video').value, png: this.$('stim-set-png').checked };
  }

  async #showCount() {
    const line = this.$('stim-set-count');
    try {
      if (!this.#client || !this.#modelText) return;
      const { count } = await this.#client.call('count', { design: this.setDesign() });
      line.textContent = `${count} stimul${count === 1 ? 'us' : 'i'} in this design.`;
      line.dataset.count = String(count);
      delete line.dataset.severity;
    } catch (error) {
      line.textContent = error.message;
      line.dataset.severity = 'error';
      delete line.dataset.count;
    }
  }

  // The set's size, estimated from its first stimulus made now (with its video and/or frames).
  async #estimate() {
    try {
      await this.#ensureModel();
      const design = this.setDesign();
      const { count } = await this.#client.call('count', { design });
      const first = await this.#make(design, 0, true);
      let bytes = first.csv.length + first.bvh.length;
      const media = this.#media();
      for (const format of [media.video, media.png ? 'png' : ''].filter(Boolean)) {
        for (const file of await renderStimulus(first, { format, appVersion: this.#appVersion })) bytes += file.bytes.length;
      }
      const mb = (n) => `${(n / 1e6).toFixed(n < 1e7 ? 2 : 0)} MB`;
      this.$('stim-set-count').textContent = `${count} stimul${count === 1 ? 'us' : 'i'}, about ${mb(count * bytes)} ` +
        `(estimated from ${first.id}, made now: ${first.frames} frames, ${mb(bytes)} with its files).`;
    } catch (error) {
      this.$('stim-set-count').textContent = error.message;
    }
  }

  async #ensureModel() {
    if (this.#modelStale || !this.#modelText) await this.#useSlidersModel();
  }

  async #makeSet(design = null, check = null) {
    try {
      await this.#ensureModel();
      design ??= this.setDesign();
      const media = this.#media();
      if (media.video) {
        await this.#showSupport();
        if (!this.support?.[media.video]) throw new Error(`this browser cannot encode ${videoFormats[media.video].label} at this size`);
      }
      const started = performance.now();
      const set = await this.#withProgress((signal, progress) => makeSet({
        client: this.#client, design, media, appVersion: this.#appVersion, modelText: this.#modelText, modelFile: this.#modelFile,
        signal, onProgress: (fraction, id) => {
          progress(fraction);
          this.#say(`Making ${id}…`);
        },
      }));
      const seconds = (performance.now() - started) / 1000;
      download(set.blob, `stimuli_${set.count}.zip`);
      let line = `Saved stimuli_${set.count}.zip: ${set.count} stimuli made in ${seconds.toFixed(1)} s.`;
      if (check) {
        const expected = new Map(check.ids.map((id, i) => [id, check.csvSha256[i]]));
        const equal = set.stimuli.filter((st) => expected.get(st.id) === st.csvSha256);
        const differ = set.stimuli.filter((st) => expected.get(st.id) !== st.csvSha256).map((st) => st.id);
        line += ` ${equal.length} of ${set.count} CSV SHA-256 equal to the manifest's${differ.length ? `; different: ${differ.join(', ')}` : ''}.`;
        this.$('stim-manifest-status').textContent = line;
        this.$('stim-manifest-status').dataset.equal = String(equal.length);
      }
      this.#root.dataset.lastSet = JSON.stringify({ count: set.count, seconds });
      this.#say(line);
    } catch (error) {
      const cancelled = error.message === 'cancelled';
      this.#say(cancelled ? 'Making the set cancelled: nothing saved.' : error.message, cancelled ? 'info' : 'error');
    }
  }

  // A manifest and its model (two files, or the set's zip): checked by the core, then every stimulus
  // made again and its CSV's hash compared. A refused file leaves the model and the form as they were.
  async #openManifest(event) {
    const status = this.$('stim-manifest-status');
    const files = [...event.target.files];
    event.target.value = '';
    delete status.dataset.severity;
    delete status.dataset.equal;
    status.textContent = `Reading ${files.map((f) => f.name).join(', ')}…`;
    try {
      await this.#startWorker();
      const { manifestText, modelText, modelFile } = await readManifestFiles(files);
      const check = await this.#client.call('openManifest', { manifestText, modelText });
      this.#modelText = modelText;
      this.#modelFile = modelFile;
      this.#modelStale = false;
      this.$('stim-model').textContent = `Model: ${modelFile} from the manifest (SHA-256 ${check.modelSha256.slice(0, 12)}…, ` +
        `made by Anechoic Lab ${check.appVersion}); the sliders' model is used again when it changes.`;
      const { design } = JSON.parse(manifestText);
      const full = JSON.stringify({ ...designFormat, ...design });
      const [first] = (await this.#client.call('expand', { design: JSON.stringify({ ...designFormat, base: design.base }) })).stimuli;
      this.form.fill(first.parameters);
      this.table.fill(design.factors ?? []);
      this.$('stim-repetitions').value = String(design.repetitions ?? 1);
      status.textContent = `Manifest of ${check.ids.length} stimuli accepted; making them again…`;
      await this.#makeSet(full, check);
    } catch (error) {
      status.textContent = `Refused: ${error.message}`;
      status.dataset.severity = 'error';
    }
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
    const buttons = ['stim-render', 'stim-make-set', 'stim-estimate', 'stim-glb'].map((id) => this.$(id));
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

  // The stimulus's BVH (the core's, at the stimulus's frame times) as an animated mannequin.
  async #saveGlb() {
    try {
      await this.#ensureModel();
      const stimulus = await this.#make(this.singleDesign(), 0, true);
      const { mannequinGlb } = await import('./gltf-export.js');
      const stem = `mannequin_${stimulus.frames}frames_${stimulus.fps}fps`;
      const bytes = await mannequinGlb(stimulus.bvh, stem);
      download(new Blob([bytes], { type: 'model/gltf-binary' }), `${stem}.glb`);
      this.#say(`Saved ${stem}.glb: ${stimulus.frames} frames at ${stimulus.fps} fps, in the model's units.`);
    } catch (error) {
      this.#say(error.message, 'error');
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
