// The synthesis panel: the style sliders drive a walker made by the model (one cycle re-synthesised
// in the worker per move), the synthesised walk is saved as BVH or joint CSV, and the model is
// saved, loaded or packed into a share link. root: the sliders' section; sharing: the
// "Model and sharing" controls. Events: 'analyse' when "Analyse the walks" is pressed, 'model'
// when the model changes or goes (this.source says where it came from), 'values' when a person
// moved a slider.
import { StyleSliders, coalesce } from './style-sliders.js';
import { makeShareLink } from '../exports/share-link.js';
import { download } from '../exports/download.js';
import { describeStyles } from '../exports/file-names.js';
import { parts } from './dom.js';
import { PlausibilityReadout } from './plausibility-readout.js';

const framesPerCycle = 90;
const clampInt = (value, { min, max, default: fallback }) => Math.max(min, Math.min(max, Math.round(Number(value) || fallback)));

export class SynthesisPanel extends EventTarget {
  #$;
  #getClient;
  #presentation;
  #setStatus;
  #showErrors;
  #figureOf = null; // the model whose walker the stage shows
  #limits = null; // the core's ranges of a saved walk: {cycles, fps: {min, max, default}}
  #readout;

  /** getClient() -> the session worker's client; presentation: presentation.js; setStatus(text); showErrors([{severity, text}]). */
  constructor(root, sharing, { getClient, presentation, setStatus, showErrors }) {
    super();
    const $ = (this.#$ = parts(root, sharing));
    this.#getClient = getClient;
    this.#presentation = presentation;
    this.#setStatus = setStatus;
    this.#showErrors = showErrors;
    this.model = null; // {styles, skeleton, ...} of the current model
    this.source = null; // {kind: 'analysis'} | {kind: 'file', name, text} | {kind: 'link', text, styles, lock} (text: the model file)
    this.analyseButton = $('styles-analyse');
    this.#readout = new PlausibilityReadout($('plausibility'));
    this.sliders = new StyleSliders({
      container: $('style-sliders'), resetButton: $('styles-neutral'), empty: $('styles-start'),
      onValues: (values) => {
        this.#resynthesise(values);
        this.dispatchEvent(new Event('values'));
      },
    });
    this.analyseButton.addEventListener('click', () => this.dispatchEvent(new Event('analyse')));
    $('export-bvh').addEventListener('click', () => this.#saveWalk('synthBvh', 'bvh'));
    $('export-synth-csv').addEventListener('click', () => this.#saveWalk('synthCsv', 'csv'));
    $('export-model').addEventListener('click', () => this.#saveModel());
    $('model-input').addEventListener('change', (event) => this.#loadModelFile(event));
    $('share-link').addEventListener('click', () => this.#copyShareLink());
  }

  /** The core's ranges of a saved walk (limits().synthesis): the inputs' min, max and first value. */
  setLimits(limits) {
    this.#limits = limits;
    for (const [id, range] of [['synth-cycles', limits.cycles], ['synth-fps', limits.fps]]) {
      Object.assign(this.#$(id), { min: String(range.min), max: String(range.max) });
      if (this.#$(id).value === '') this.#$(id).value = String(range.default);
    }
  }

  /** Makes `model` (the worker's answer) the sliders' model; values: one per style (default 0); source as this.source. */
  useModel(model, values = null, source = { kind: 'analysis' }) {
    if (!this.model) this.#setStatus('Model ready: the sliders on the right shape the walk');
    this.model = model;
    this.source = source;
    this.sliders.build(model.styles, values);
    this.#enable(true);
    this.dispatchEvent(new Event('model'));
    return this.#resynthesise(this.sliders.values);
  }

  /** No model: the sliders go, with `reason` in their place (the worker forgets its model separately). */
  clear(reason = 'The sliders appear once the walks are analysed (or a model is loaded).') {
    this.model = null;
    this.source = null;
    this.sliders.build([]);
    this.#readout.show(null);
    this.#enable(false);
    this.setEmptyReason(reason);
    delete document.body.dataset.synthStyles;
    this.dispatchEvent(new Event('model'));
  }

  #enable(on) {
    for (const id of ['export-bvh', 'export-synth-csv', 'export-model', 'share-link']) this.#$(id).disabled = !on;
  }

  /** The "No synthesis model: …" line under the sliders. */
  setEmptyReason(text) {
    this.#$('styles-empty').textContent = text;
  }

  /** Opens a share link's state ({model, styles, view}): the model, its slider values and the view. */
  async openShared(state) {
    const { model } = await this.#getClient().call('loadModel', { text: state.model, styles: state.styles, lock: state.lock });
    await this.useModel(model, model.styles.map((s) => state.styles?.[s] ?? 0),
      { kind: 'link', text: state.model, styles: state.styles, lock: state.lock });
    this.#presentation.applyViewState(state.view ?? {});
  }

  #resynthesise = coalesce(async (styleValues) => {
    const { motion, report } = await this.#getClient().call('synthCycle', { styleValues, framesPerCycle });
    this.#readout.show(report);
    // Only the same model's walker is re-posed: a new model (another skeleton, other units) gets
    // a new figure sized for it (re-posing the old one drew a crumpled blob at the old scale).
    const showing = this.#presentation.kind === 'synthesis' && this.#figureOf === this.model;
    this.#figureOf = this.model;
    if (showing) this.#presentation.stage.updateMotion(0, motion);
    const named = describeStyles(this.sliders.named);
    this.#presentation.show({
      kind: 'synthesis',
      actors: showing ? null : [{ skeleton: this.model.skeleton, motion }],
      name: `synth_${named}`,
      loaded: 'synthesis',
      info: `Synthesised walk (${named.replace(/_/g, ', ')}): ${(motion.frameCount * motion.frameTime).toFixed(2)} s per cycle`,
    });
    document.body.dataset.synthStyles = named;
  });

  #walkOptions() {
    return {
      styleValues: this.sliders.values,
      cycles: clampInt(this.#$('synth-cycles').value, this.#limits.cycles),
      fps: clampInt(this.#$('synth-fps').value, this.#limits.fps),
    };
  }

  /** The synthesised walk with the cycles and frames per second set for saving: {motion, tag} ("4cycles_60fps"). */
  async exportMotion() {
    const o = this.#walkOptions();
    const { motion } = await this.#getClient().call('synthMotion', o);
    return { motion, tag: `${o.cycles}cycles_${o.fps}fps` };
  }

  async #saveWalk(method, kind) {
    const o = this.#walkOptions();
    const { text, report } = await this.#getClient().call(method, o);
    // BVH and CSV have no place for comments: the file name carries the walk's plausibility grade
    // (of the saved walk, measured by the core), the status line its reason.
    const stem = `synth_${describeStyles(this.sliders.named)}_${o.cycles}cycles_${o.fps}fps_plausibility-${report.grade}`;
    const name = kind === 'bvh' ? `${stem}.bvh` : `${stem}_joint-positions.csv`;
    download(text, name, kind === 'bvh' ? undefined : 'text/csv');
    this.#setStatus(`Saved ${name} (${(text.length / 1024).toFixed(0)} kB); plausibility ${report.grade}: ${report.summary}`);
  }

  async #saveModel() {
    const { text } = await this.#getClient().call('modelJson');
    download(text, `anechoic-model_${this.model.styles.length + 1}-styles.json`, 'application/json');
  }

  async #loadModelFile(event) {
    const file = event.target.files?.[0];
    event.target.value = '';
    if (!file) return;
    try {
      const text = await file.text();
      const { model } = await this.#getClient().call('loadModel', { text });
      await this.useModel(model, null, { kind: 'file', name: file.name, text });
      this.#setStatus(`Loaded the model ${file.name}`);
    } catch (error) {
      this.#showErrors([{ severity: 'error', text: `${file.name}: ${error.message}` }]);
    }
  }

  async #copyShareLink() {
    const { text } = await this.#getClient().call('modelJson');
    // The walk's foot lock travels with it: the receiver's model (packed, lossy) would plant feet differently.
    const lock = await this.#getClient().call('lockEffect', { styleValues: this.sliders.values });
    const link = makeShareLink({ model: text, styles: this.sliders.named, view: this.#presentation.viewState(), lock });
    await navigator.clipboard?.writeText(link).catch(() => {});
    const output = this.#$('share-output');
    output.textContent = `Link of ${(link.length / 1024).toFixed(1)} kB copied: ${link.slice(0, 80)}…`;
    output.dataset.link = link;
  }
}
