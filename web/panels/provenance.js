// What each derived view (the Analyse and Emotions results, the Compare tab, the sliders) was
// computed from, one line in each, and when the files in use have changed since, an "out of date"
// note in each with one button that re-runs the analysis. The views dim while out of date.

const dofWords = { paper: "the paper's 10 flexions", 'all flexion': 'all flexions', 'all angles': 'all angles' };
const cycleWords = { middle: 'the middle cycle', mean: 'the mean cycle', every: 'every cycle' };

/** Analysis settings in words: "the paper's 10 flexions, 3 sources (positive weights), the middle cycle of each trial at 100 samples". */
export function settingsInWords(s) {
  return `${dofWords[s.dofs] ?? s.dofs}, ${s.sources} source${s.sources === 1 ? '' : 's'} (${s.positive ? 'positive' : 'signed'} weights), ` +
    `${cycleWords[s.selection] ?? s.selection} of each trial at ${s.samples} samples`;
}

export class Provenance {
  #views;

  /** views: [{holder (an empty element for the lines), dims (the element dimmed while out of date)}]; onRerun(). */
  constructor(views, { onRerun }) {
    this.#views = views.map(({ holder, dims }) => {
      const text = Object.assign(document.createElement('p'), { className: 'provenance-text' });
      const note = Object.assign(document.createElement('div'), { className: 'stale-note', hidden: true });
      const noteText = document.createElement('p');
      const rerun = Object.assign(document.createElement('button'), { type: 'button', className: 'primary', textContent: 'Re-run the analysis' });
      rerun.addEventListener('click', onRerun);
      note.append(noteText, rerun);
      holder.replaceChildren(note, text);
      holder.hidden = true;
      return { holder, dims, text, note, noteText };
    });
  }

  /** text: where the results came from (null: none shown); stale: null or why they are out of date. Per view, `only` limits to some. */
  show({ text, stale = null }, only = null) {
    for (const [i, view] of this.#views.entries()) {
      if (only && !only.includes(i)) continue;
      view.holder.hidden = !text;
      view.text.textContent = text ?? '';
      view.note.hidden = !stale;
      view.noteText.textContent = stale ?? '';
      view.dims?.classList.toggle('stale', Boolean(text && stale));
    }
  }
}
