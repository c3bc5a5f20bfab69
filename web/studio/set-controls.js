// The stimulus-set half of the Stimuli tab: the design table and repetitions (with the core's count
// as they are edited), the size estimate, "Make the set and save zip", and regenerating a set from
// someone's manifest and model (or the set's zip).
import { part } from '../panels/dom.js';
import { download } from '../exports/download.js';
import { DesignTable } from './design-table.js';
import { makeSet } from './set-export.js';
import { readManifestFiles } from './manifest-files.js';
import { renderStimulus } from './render.js';
import { designFormat } from './studio-session.js';

const stimuli = (n) => `${n} stimul${n === 1 ? 'us' : 'i'}`;
const mb = (n) => `${(n / 1e6).toFixed(n < 1e7 ? 2 : 0)} MB`;

export class SetControls {
  #root;
  #session;
  #panel;

  /** panel: {form, singleDesign(), withProgress(job), say(text, severity), requireEncoder(format), showModel(), setDone(record)}. */
  constructor(root, session, panel) {
    this.#root = root;
    this.#session = session;
    this.#panel = panel;
    const $ = (id) => part(root, id);
    this.$ = $;
    this.table = new DesignTable($('stim-factors'), { onChange: () => this.showCount() });
    $('stim-add-factor').addEventListener('click', () => this.table.addFactor());
    $('stim-repetitions').addEventListener('change', () => this.showCount());
    $('stim-estimate').addEventListener('click', () => this.#estimate());
    $('stim-make-set').addEventListener('click', () => this.#makeSet());
    $('stim-manifest-input').addEventListener('change', (event) => this.#openManifest(event));
  }

  /** The design of the whole set: the form's parameters as base, the table's factors, the repetitions. */
  setDesign() {
    const { base } = JSON.parse(this.#panel.singleDesign());
    const repetitions = this.$('stim-repetitions').value;
    return JSON.stringify({ ...designFormat, base, factors: this.table.factors(),
      repetitions: Number.isFinite(Number(repetitions)) && repetitions !== '' ? Number(repetitions) : repetitions });
  }

  #media() {
    return { video: this.$('stim-set-video').value, png: this.$('stim-set-png').checked };
  }

  async showCount() {
    const line = this.$('stim-set-count');
    try {
      if (!this.#session.modelText) return;
      const { count } = await this.#session.client.call('count', { design: this.setDesign() });
      line.textContent = `${stimuli(count)} in this design.`;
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
    const line = this.$('stim-set-count');
    try {
      await this.#session.ensureModel();
      const design = this.setDesign();
      const { count } = await this.#session.client.call('count', { design });
      const first = await this.#session.make(design, 0, true);
      let bytes = first.csv.length + first.bvh.length;
      const media = this.#media();
      for (const format of [media.video, media.png ? 'png' : ''].filter(Boolean)) {
        for (const file of await renderStimulus(first, { format, appVersion: this.#session.appVersion })) bytes += file.bytes.length;
      }
      line.textContent = `${stimuli(count)}, about ${mb(count * bytes)} (estimated from ${first.id}, made now: ` +
        `${first.frames} frames, ${mb(bytes)} with its files).`;
    } catch (error) {
      line.textContent = error.message;
      line.dataset.severity = 'error';
    }
  }

  // Makes every stimulus of `design` into one zip; with `check` (a manifest's promise), compares the CSV hashes.
  async #makeSet(design = null, check = null) {
    const session = this.#session;
    try {
      await session.ensureModel();
      design ??= this.setDesign();
      const media = this.#media();
      if (media.video) await this.#panel.requireEncoder(media.video);
      const started = performance.now();
      const set = await this.#panel.withProgress((signal, progress) => makeSet({
        client: session.client, design, media, appVersion: session.appVersion, modelText: session.modelText, modelFile: session.modelFile,
        signal, onProgress: (fraction, id) => {
          progress(fraction);
          this.#panel.say(`Making ${id}…`);
        },
      }));
      const seconds = (performance.now() - started) / 1000;
      download(set.blob, `stimuli_${set.count}.zip`);
      let line = `Saved stimuli_${set.count}.zip: ${set.count} stimuli made in ${seconds.toFixed(1)} s.`;
      if (check) {
        const expected = new Map(check.ids.map((id, i) => [id, check.csvSha256[i]]));
        const differ = set.stimuli.filter((st) => expected.get(st.id) !== st.csvSha256).map((st) => st.id);
        const equal = set.count - differ.length;
        line += ` ${equal} of ${set.count} CSV SHA-256 equal to the manifest's${differ.length ? `; different: ${differ.join(', ')}` : ''}.`;
        this.$('stim-manifest-status').textContent = line;
        this.$('stim-manifest-status').dataset.equal = String(equal);
      }
      this.#root.dataset.lastSet = JSON.stringify({ count: set.count, seconds });
      this.#panel.say(line);
    } catch (error) {
      const cancelled = error.message === 'cancelled';
      this.#panel.say(cancelled ? 'Making the set cancelled: nothing saved.' : error.message, cancelled ? 'info' : 'error');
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
      const opened = await readManifestFiles(files);
      const check = await this.#session.openManifest(opened);
      this.#panel.showModel();
      const { design } = JSON.parse(opened.manifestText);
      const [first] = await this.#session.expand({ ...designFormat, base: design.base });
      this.#panel.form.fill(first.parameters);
      this.table.fill(design.factors ?? []);
      this.$('stim-repetitions').value = String(design.repetitions ?? 1);
      status.textContent = `Manifest of ${check.ids.length} stimuli accepted; making them again…`;
      await this.#makeSet(JSON.stringify({ ...designFormat, ...design }), check);
    } catch (error) {
      status.textContent = `Refused: ${error.message}`;
      status.dataset.severity = 'error';
    }
  }
}
