// The loaded files: the demo corpus or the user's own, with labels and "use" flags, kept in
// the worker (parsed motions) and in IndexedDB (so a reload restores them).
import { loadSession, saveSession, clearSession } from './session-store.js';
import { demoOptions } from './demo-options.js';

export { demoOptions };

const demoBatch = 39; // demo walks generated per worker request after the first

export class FileStore {
  // onSaved(saved): false when a save starts, true when every save started so far is written.
  constructor(client, { onChange, onStatus, onSaved = () => {} }) {
    this.client = client;
    this.files = [];
    this.demo = null; // options of the loaded demo corpus, or null
    this.shown = null;
    // The last analysis: {settings, summary, modelText, sweep (Fig. 1 rows), dataKey and data (what it was of)}
    this.results = null;
    // View settings kept with the session: {pointJoints: names | null, stage: stage.viewState(),
    // camera: viewer.cameraState(), styleValues: {style: value}, tab: id}
    this.view = {};
    this.gaitOptions = { useLoopingClips: false }; // as the analysis settings say
    // How files get their labels (actor, style, take): {rule} for the worker's parseLabels ('' the
    // default guess) or {table: {fileName, text}}, a label file; later files follow it too.
    this.labelRule = { rule: '' };
    this.nextId = 1;
    this.loading = null; // a promise while the demo corpus is being generated
    this.demoPlan = null; // meanwhile, every demo file it will hold ({name, actor, style, take, demo, included, roleEdits})
    this.onChange = onChange;
    this.onStatus = onStatus;
    this.onSaved = onSaved;
    this.unsaved = 0; // saves started and not yet written
  }

  get usable() {
    return this.files.filter((f) => f.summary);
  }

  byId(id) {
    return this.files.find((f) => f.id === id);
  }

  /** The files an analysis would use now: ticked, and labelled (a file the label rule does not match is left out, as in the CLI). */
  get inUse() {
    return this.usable.filter((f) => f.included && !f.labelError);
  }

  /** What the data in use are, as text equal for equal data: names, labels and role edits of the files in use. */
  dataKey(files = this.inUse) {
    return JSON.stringify(files.map(({ name, actor, style, take, roleEdits, demo }) => [name, actor ?? '', style, take ?? '', roleEdits ?? null, Boolean(demo)]));
  }

  /** The data in use in words: "195 demo walks", "3 of your files", "195 demo walks + 3 of your files". */
  describeData(files = this.inUse) {
    const demo = files.filter((f) => f.demo).length;
    const own = files.length - demo;
    const parts = [demo ? `${demo} demo walk${demo === 1 ? '' : 's'}` : '', own ? `${own} of your files` : ''].filter(Boolean);
    return parts.join(' + ') || 'no files';
  }

  /** The built-in synthetic corpus, generated in the worker; onFirst(file) runs as soon as the first walk exists. */
  loadDemo(options = demoOptions, { onFirst } = {}) {
    this.loading = this.#generateDemo(options, onFirst).finally(() => {
      this.loading = null;
      this.onChange();
    });
    return this.loading;
  }

  async #generateDemo(options, onFirst) {
    this.onStatus('Generating the demo corpus…');
    const firstId = this.nextId;
    const add = (files) => {
      for (const f of files) this.files.push({ ...f, demo: true, included: true, text: null });
      this.onChange();
    };
    this.demo = options;
    const first = await this.client.call('loadDemo', { options, firstId, from: 0, to: 1 });
    this.nextId = firstId + first.total; // reserved at once: files dropped meanwhile get other ids
    this.demoPlan = first.plan.map((f) => ({ ...f, demo: true, included: true, roleEdits: null }));
    add(first.files);
    await onFirst?.(this.files[this.files.length - 1]);
    // The rest in batches, so that other requests (the precomputed model's sliders) wait one batch at most.
    let milliseconds = first.milliseconds;
    for (let from = 1; from < first.total; from += demoBatch) {
      const batch = await this.client.call('loadDemo', { options, firstId, from, to: from + demoBatch });
      milliseconds += batch.milliseconds;
      add(batch.files);
      this.onStatus(`Generating the demo corpus: ${Math.min(first.total, from + demoBatch)} of ${first.total} walks…`);
    }
    this.demoPlan = null;
    this.persist();
    this.scanGait(this.files.filter((f) => f.demo));
    return { count: first.total, milliseconds };
  }

  /** Files dropped or picked: [{name, text(): Promise<string>, included?, style?}]. Returns error diagnostics. */
  async addFiles(sources) {
    const problems = [];
    for (const [i, source] of sources.entries()) {
      this.onStatus(`Parsing ${source.name} (${i + 1} of ${sources.length})…`);
      const id = this.nextId++;
      const file = { id, name: source.name, text: '', included: source.included ?? true, actor: source.actor ?? '', style: source.style ?? '',
        take: source.take ?? '', labelError: source.labelError ?? '', summary: null, diagnostics: [], demo: false };
      try {
        file.text = await source.text();
        const result = await this.client.call('addFile', { id, name: file.name, text: file.text });
        file.summary = result.summary;
        file.diagnostics = result.diagnostics;
        // Labels kept with the session, else the default guess (the rule, if any, follows below).
        Object.assign(file, { actor: source.actor ?? result.actor, style: source.style ?? result.style, take: source.take ?? result.take });
        file.roles = result.roles;
        file.jointNames = result.jointNames;
        file.roleEdits = source.roleEdits ?? null;
      } catch (error) {
        file.diagnostics = [{ severity: 'error', text: `${file.name}: ${error.message}` }];
      }
      this.files.push(file);
      problems.push(...file.diagnostics.filter((d) => d.severity === 'error'));
      this.onChange();
    }
    // slice(-0) would be every file: restoring a demo-only session adds none (and threw here, so the
    // page gave up the restore and generated the demo a second time: 390 walks).
    const added = sources.length ? this.files.slice(-sources.length) : [];
    // New files follow the rule in use; files restored with their labels keep them.
    const unlabelled = added.filter((f, i) => sources[i].style === undefined);
    if ((this.labelRule.rule || this.labelRule.table) && unlabelled.length) {
      try {
        await this.#label(unlabelled);
      } catch (error) {
        problems.push({ severity: 'error', text: `Labels: ${error.message}` });
      }
      this.onChange();
    }
    this.persist();
    this.scanGait(added);
    return problems;
  }

  /**
   * Gait cycles found in each file (file.gait = {found, kept, usable, reason}), asked of the
   * worker a few files at a time in the background; the file list shows them as they come.
   */
  async scanGait(files, batch = 8) {
    const pending = files.filter((f) => f.summary);
    for (let i = 0; i < pending.length; i += batch) {
      const chunk = pending.slice(i, i + batch).filter((f) => this.byId(f.id) === f);
      if (!chunk.length) continue;
      let results;
      try {
        ({ results } = await this.client.call('gaitSummary', { files: chunk.map(({ id, roleEdits }) => ({ id, roleEdits })), options: this.gaitOptions }));
      } catch {
        return; // the worker was replaced or the files cleared: the next load scans again
      }
      for (const { id, ...gait } of results) {
        const file = this.byId(id);
        if (file) file.gait = gait;
      }
      this.onChange();
    }
  }

  /** Gait options the analysis will use ({useLoopingClips}): the cycles column follows them. */
  setGaitOptions(options) {
    if (JSON.stringify(options) === JSON.stringify(this.gaitOptions)) return;
    this.gaitOptions = options;
    this.scanGait(this.files);
  }

  /** Forgets the analysis and its model (the files stay). */
  forgetResults() {
    this.results = null;
    this.persist();
  }

  async removeDemo() {
    for (const f of this.files.filter((file) => file.demo)) await this.client.call('removeFile', { id: f.id });
    this.files = this.files.filter((f) => !f.demo);
    this.demo = null;
    this.onChange();
    this.persist();
  }

  async clear() {
    await clearSession();
    await this.client.call('clearFiles');
    this.files = [];
    this.demo = null;
    this.shown = null;
    this.results = null;
    this.view = {};
    this.labelRule = { rule: '' };
    this.onChange();
  }

  setIncluded(id, included) {
    this.byId(id).included = included;
    this.onChange();
    this.persist();
  }

  /** One label field (actor, style or take) of one file, as edited in the list. */
  setLabel(id, field, value) {
    if (!['actor', 'style', 'take'].includes(field)) throw new Error(`setLabel: no label field "${field}"`);
    const file = this.byId(id);
    file[field] = value.trim();
    if (file.style) file.labelError = ''; // a typed-in style labels a file the rule did not match
    this.onChange();
    this.persist();
  }

  /**
   * Labels every file by `rule` (the CLI's --labels rules, parsed in the worker) or by a label file
   * `table` ({fileName, text}). A bad rule or label file throws and changes nothing; a file the rule
   * does not match gets no label and says why (labelError): it is left out of the analysis, as the
   * CLI leaves it out, until its label is typed in. Edits made in the list are replaced.
   */
  async applyLabels({ rule = '', table = null }) {
    const previous = this.labelRule;
    this.labelRule = table ? { table } : { rule };
    try {
      await this.#label(this.files);
    } catch (error) {
      this.labelRule = previous;
      throw error;
    }
    this.onChange();
    this.persist();
    const unmatched = this.files.filter((f) => f.labelError);
    return { labelled: this.files.length - unmatched.length, unmatched };
  }

  // Every name goes to the worker (a label file's rows must each name a loaded file); `files` take theirs.
  async #label(files) {
    const names = this.files.map((f) => f.name);
    const { labels } = await this.client.call('labelFiles', { names, ...this.labelRule });
    const byName = new Map(names.map((name, i) => [name, labels[i]]));
    for (const file of files) {
      const label = byName.get(file.name);
      if (label.error) Object.assign(file, { actor: '', style: '', take: '', labelError: label.error });
      else Object.assign(file, { actor: label.actor, style: label.style, take: label.take, labelError: '' });
    }
  }

  /** Edited joint roles {role: jointName}, used by the analysis instead of the automatic ones. */
  setRoleEdits(id, edits) {
    const file = this.byId(id);
    file.roleEdits = edits;
    file.gait = null;
    this.onChange();
    this.persist();
    this.scanGait([file]);
  }

  /** View settings kept with the session (stage view, camera, slider values, open tab): saved a moment after the last change. */
  setView(settings) {
    Object.assign(this.view, settings);
    clearTimeout(this.viewTimer);
    this.viewTimer = setTimeout(() => this.persist(), 200);
  }

  setResults(results) {
    this.results = results;
    this.persist();
  }

  setShown(id) {
    this.shown = this.byId(id)?.name ?? null;
    this.persist();
  }

  /** Saved after every change. Demo files are regenerated from their options, so only their flags are kept. */
  persist() {
    if (this.unsaved++ === 0) this.onSaved(false);
    saveSession({
      demo: this.demo,
      demoFlags: this.files.filter((f) => f.demo).map(({ name, included, actor, style, take, labelError }) => ({ name, included, actor, style, take, labelError })),
      files: this.files.filter((f) => !f.demo).map(({ name, text, included, actor, style, take, labelError, roleEdits }) =>
        ({ name, text, included, actor, style, take, labelError, roleEdits })),
      labelRule: this.labelRule,
      shown: this.shown,
      results: this.results,
      view: this.view,
    }).catch((error) => this.onStatus(`Could not save the session: ${error.message}`))
      .finally(() => --this.unsaved === 0 && this.onSaved(true));
  }

  /** After the worker was replaced: parse everything again in the new one (ids and flags kept). */
  async reattach(client) {
    this.client = client;
    if (this.demo) await client.call('loadDemo', { options: this.demo, firstId: this.files.find((f) => f.demo).id });
    for (const f of this.files.filter((file) => !file.demo && file.summary)) {
      await client.call('addFile', { id: f.id, name: f.name, text: f.text });
    }
  }

  /** True when a saved session was found and loaded. */
  async restore() {
    const session = await loadSession();
    if (!session || (!session.demo && !session.files?.length)) return false;
    this.view = session.view ?? {};
    if (session.demo) {
      await this.loadDemo(session.demo);
      const flags = new Map(session.demoFlags.map((f) => [f.name, f]));
      for (const f of this.files) {
        const saved = flags.get(f.name) ?? {};
        Object.assign(f, { included: saved.included ?? true, actor: saved.actor ?? f.actor, style: saved.style ?? f.style, take: saved.take ?? f.take, labelError: saved.labelError ?? '' });
      }
    }
    // Sessions saved before actor and take were kept have style only: the default guess gives the rest.
    await this.addFiles(session.files.map(({ name, text, included, actor, style, take, labelError, roleEdits }) =>
      ({ name, included, actor, style, take, labelError, roleEdits, text: async () => text })));
    this.labelRule = session.labelRule ?? { rule: '' };
    this.shown = session.shown;
    this.results = session.results ?? null;
    this.onChange();
    return true;
  }
}
