// What is derived from the files (the analysis, its model, the views shown from them) and
// whether it is still theirs: one line in each derived view saying what data and settings it was
// computed from, an "out of date" note (one click re-runs) once the files in use changed since,
// and forgetting every result at once when the files they came from go.
import { Provenance, settingsInWords } from './panels/provenance.js';
import { part } from './panels/dom.js';

const views = [
  ['analysis', 'analysis-results'],
  ['emotions', 'emotion-results'],
  ['compare', 'compare-details'],
  ['styles', 'style-sliders'],
];
const sliders = 3; // the index of the sliders' view: its model may not come from the files at all

export class DerivedViews {
  #store;
  #synthesis;
  #provenance;
  #forgetters = [];

  /**
   * root: holds each view's `<view>-provenance` line and the element dimmed while out of date;
   * store: file-store.js; synthesis: the sliders' panel (its `source` says where the model came
   * from); onRerun(): runs the analysis again.
   */
  constructor(root, { store, synthesis, onRerun }) {
    this.#store = store;
    this.#synthesis = synthesis;
    this.#provenance = new Provenance(views.map(([view, dims]) => ({ holder: part(root, `${view}-provenance`), dims: part(root, dims) })), { onRerun });
  }

  /** `forget()` (may be async) runs, in the order given, whenever the results are forgotten. */
  onForget(forget) {
    this.#forgetters.push(forget);
  }

  /** The analysis, its model and everything shown from them forgotten (the files stay). */
  async forget() {
    this.#store.forgetResults();
    for (const forget of this.#forgetters) await forget();
    this.refresh();
  }

  /** Says again what each view came from and whether the files in use still match it. */
  refresh() {
    const store = this.#store;
    const r = store.results;
    const shown = { shipped: ' Precomputed when this page was built (“Re-run live” in the Analyse tab fits it again).',
      cache: ` Shown from this browser's cache (analysed ${new Date(r?.savedAt).toLocaleString()}).` }[r?.origin] ?? '';
    const from = r && `Computed from ${r.data ?? 'the files loaded then'} with ${settingsInWords(r.settings)}.${shown}`;
    // (Not while the demo corpus is being generated: its precomputed results are of the whole of it.)
    const stale = !store.loading && r?.dataKey !== undefined && r.dataKey !== store.dataKey()
      ? `The files in use have changed since (${r.data} then, ${store.describeData()} now): these results are out of date.` : null;
    this.#provenance.show({ text: from, stale }, [0, 1, 2]);
    const source = this.#synthesis.source;
    const model = !source ? null
      : source.kind === 'file' ? { text: `Model loaded from ${source.name}, not computed from the files here.` }
        : source.kind === 'link' ? { text: 'Model opened from a share link.' }
          : { text: from && `Model ${from[0].toLowerCase()}${from.slice(1)}`, stale };
    this.#provenance.show(model ?? { text: null }, [sliders]);
  }
}
