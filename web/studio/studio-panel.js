// The Stimuli tab: the parameter form, the live preview, frame-exact rendering of one stimulus (video,
// PNG frames, the mannequin as glTF) and, in set-controls.js, stimulus sets. Stimuli are made by the
// core in the studio's worker (studio-session.js); this module only shows and saves them.
import { part } from '../panels/dom.js';
import { download } from '../exports/download.js';
import { DisplayForm } from './display-form.js';
import { Preview } from './preview.js';
import { renderStimulus, stimulusStem } from './render.js';
import { videoFormats } from './video-formats.js';
import { ZipWriter } from './zip-writer.js';
import { StudioSession, designFormat } from './studio-session.js';
import { SetControls } from './set-controls.js';

export class StudioPanel {
  #root;
  #styleValues;
  #session;
  #ready = null;
  #formFilled = false;   // the form shows the core's defaults once a model exists
  #abort = null;
  #support = {};

  constructor(root, { wasmBase, getSessionClient, styleValues }) {
    this.#root = root;
    this.#styleValues = styleValues;
    this.#session = new StudioSession({ wasmBase, getSessionClient });
    const $ = (id) => part(root, id);
    this.$ = $;
    this.form = new DisplayForm($('stim-form'));
    this.preview = new Preview($('stim-preview'), $('stim-timing'));
    this.sets = new SetControls(root, this.#session, {
      form: this.form,
      singleDesign: () => this.singleDesign(),
      withProgress: (job) => this.#withProgress(job),
      say: (text, severity) => this.#say(text, severity),
      requireEncoder: (format) => this.#requireEncoder(format),
      showModel: () => ($('stim-model').textContent = this.#session.modelLine),
    });
    $('stim-preview-button').addEventListener('click', () => this.#togglePreview());
    $('stim-render').addEventListener('click', () => this.#renderOne());
    $('stim-glb').addEventListener('click', () => this.#saveGlb());
    $('stim-cancel').addEventListener('click', () => this.#abort?.abort());
    for (const id of ['stim-width', 'stim-height', 'stim-fps']) $(id).addEventListener('change', () => this.#showSupport());
    $('stim-form').addEventListener('change', () => this.sets.showCount());
  }

  /** Starts the worker and fills the form with the core's defaults (once, when the tab is first opened). */
  activate() {
    this.#ready ??= (async () => {
      await this.#session.start();
      await this.#refreshModel();
      this.#root.dataset.studio = 'ready';
    })();
    return this.#ready;
  }

  /** The sliders' model changed (or went): the next stimulus is made from the new one. */
  modelChanged() {
    this.#session.markStale();
    if (this.#ready) this.#ready = this.#ready.then(() => this.#refreshModel());
  }

  // The model line, the form (the core's defaults, the first time), the styles of the table, the encoder line, the count.
  async #refreshModel() {
    try {
      await this.#ensureModel();
    } catch (error) {
      this.$('stim-model').textContent = `No model for the stimuli yet (${error.message}).`;
    }
    await this.#showSupport();
    await this.sets.showCount();
  }

  async #ensureModel() {
    await this.#session.ensureModel();
    if (!this.#formFilled) {
      const [defaults] = await this.#session.expand({ ...designFormat, base: {} });
      this.form.fill(defaults.parameters);
      this.#formFilled = true;
    }
    this.$('stim-model').textContent = this.#session.modelLine;
    this.sets.table.setStyles(Object.keys(this.#styleValues()));
  }

  /** The design of the one stimulus the form describes (style: the sliders' values, if ticked). */
  singleDesign() {
    const base = this.form.read();
    base.style = this.$('stim-use-sliders').checked ? { ...this.#styleValues() } : {};
    return JSON.stringify({ ...designFormat, base });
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
      await this.#ensureModel();
      const stimulus = await this.#session.make(this.singleDesign(), 0);
      button.textContent = 'Stop preview';
      const { width, height } = stimulus.parameters;
      const shown = stimulus.body ? `a mannequin (${stimulus.body.jointNames.length} joints)` : `${stimulus.dots} dots`;
      const line = `Preview: ${stimulus.frames} frames at ${stimulus.fps} fps, ${shown}, ${width}×${height} px shown smaller.`;
      this.#say(line);
      const registration = await this.preview.play(stimulus);
      if (registration !== null) {
        this.#say(`${line} The mannequin's joints, through its three.js camera, land within ${registration.toFixed(4)} px ` +
          `of the core's dots (frame 0).`, registration <= 1 ? 'info' : 'error');
      }
    } catch (error) {
      this.#say(error.message, 'error');
    }
  }

  // What this browser's encoder can do at the form's size and rate (VideoEncoder.isConfigSupported).
  async #showSupport() {
    if (!this.#session.client) return;
    const p = this.form.read();
    const [w, h, fps] = [p.width, p.height, p.fps].map(Number);
    if (![w, h, fps].every((v) => Number.isFinite(v) && v > 0)) return;
    const { encoderSupport } = await import('./video-encoder.js');
    const support = await encoderSupport(w, h, fps);
    this.#support = support;
    const can = (key) => `${videoFormats[key].label} ${support[key] ? 'yes' : 'no'}`;
    const line = this.$('stim-support');
    line.textContent = `This browser's video encoder (WebCodecs, at ${w}×${h}, ${fps} fps): ${can('webm')}, ${can('mp4')}; PNG frames always.`;
    for (const option of this.$('stim-format').options) if (videoFormats[option.value]) option.disabled = !support[option.value];
    line.dataset.webm = String(support.webm);
    line.dataset.mp4 = String(support.mp4);
  }

  async #requireEncoder(format) {
    await this.#showSupport();
    if (!this.#support[format]) throw new Error(`this browser cannot encode ${videoFormats[format].label} at this size`);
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
      const stimulus = await this.#session.make(this.singleDesign(), 0, true);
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
      await this.#ensureModel();
      if (videoFormats[format]) await this.#requireEncoder(format);
      const stimulus = { ...(await this.#session.make(this.singleDesign(), 0)), id: 'stimulus' };
      const started = performance.now();
      const files = await this.#withProgress((signal, progress) => renderStimulus(stimulus, {
        format, appVersion: this.#session.appVersion, signal, onProgress: (k) => progress(k / stimulus.frames),
      }));
      const seconds = (performance.now() - started) / 1000;
      if (format === 'png') {
        const zip = new ZipWriter();
        for (const { name, bytes } of files) zip.add(name, bytes);
        download(await zip.finish(), `${stimulusStem(stimulus)}_png.zip`);
      } else {
        download(new Blob([files[0].bytes], { type: videoFormats[format].mime }), files[0].name);
      }
      this.#root.dataset.lastRender = JSON.stringify({ format, frames: stimulus.frames, fps: stimulus.fps, seconds });
      this.#say(`Saved: ${stimulus.frames} frames at ${stimulus.fps} fps rendered in ${seconds.toFixed(2)} s ` +
        `(${(stimulus.frames / stimulus.fps / seconds).toFixed(2)}× real time).`);
    } catch (error) {
      const cancelled = error.message === 'cancelled';
      this.#say(cancelled ? 'Rendering cancelled: nothing saved.' : error.message, cancelled ? 'info' : 'error');
    }
  }
}
