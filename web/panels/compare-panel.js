// The Compare tab: pick a trial of the last analysis and play, side by side and in sync, its
// recorded cycle, its anechoic reconstruction and its PCA reconstruction with as many sources
// (the paper's validation). Names and notes are set as text.

// Okabe-Ito: recorded (grey-blue), anechoic (bluish green), PCA (vermillion).
const methods = [
  { key: 'original', color: 0xb8c4d0 },
  { key: 'anechoic', color: 0x009e73 },
  { key: 'pca', color: 0xd55e00 },
];

const percent = (v) => (Number.isFinite(v) ? `${(100 * v).toFixed(2)}%` : '—');

export function wireCompare({ getClient, stage, onShown, setStatus }) {
  const $ = (id) => document.getElementById(id);
  const picker = $('compare-trial');
  const show = $('compare-show');
  const empty = $('compare-empty');
  const details = $('compare-details');

  function setTrials(summary) {
    const trials = summary?.cancelled ? [] : (summary?.trials ?? []);
    const options = trials.map((t, i) => ({ t, i })).filter(({ t }) => t.usable).map(({ t, i }) => {
      const option = document.createElement('option');
      option.value = String(i);
      option.textContent = t.style ? `${t.name} (${t.style})` : t.name;
      return option;
    });
    picker.replaceChildren(...options);
    picker.disabled = show.disabled = options.length === 0;
    empty.hidden = options.length > 0;
    empty.textContent = summary?.cancelled ? 'The last analysis was cancelled: run it to the end to compare.'
      : 'Run the analysis first (tab 2).';
    details.replaceChildren();
  }

  async function compare() {
    const trial = Number(picker.value);
    show.disabled = true;
    setStatus('Reconstructing the walks…');
    try {
      const r = await getClient().call('compareTrial', { trial });
      const n = r.sources;
      const names = { original: 'Recorded', anechoic: `Anechoic, ${n} source${n === 1 ? '' : 's'}`, pca: `PCA, ${n} component${n === 1 ? '' : 's'}` };
      const vaf = { original: 1, anechoic: r.vaf.anechoic, pca: r.vaf.pca };
      stage.setActors(methods.map(({ key, color }, i) => ({ skeleton: r.skeleton, motion: r.motions[i], color,
        label: key === 'original' ? names.original : `${names[key]}\nVAF ${percent(vaf[key])}` })));
      renderDetails(r, names, vaf);
      onShown(r);
      setStatus(`Comparing ${r.name}`);
      document.body.dataset.compare = r.name;
    } catch (error) {
      details.replaceChildren(Object.assign(document.createElement('p'), { className: 'summary', textContent: error.message }));
      setStatus('');
    } finally {
      show.disabled = false;
    }
  }

  function renderDetails(r, names, vaf) {
    const table = document.createElement('table');
    table.className = 'compare-table';
    const head = table.createTHead().insertRow();
    for (const text of ['Left to right', 'Trial VAF']) head.append(Object.assign(document.createElement('th'), { scope: 'col', textContent: text }));
    const body = table.createTBody();
    methods.forEach(({ key }, i) => {
      const row = body.insertRow();
      row.dataset.method = key;
      const swatch = Object.assign(document.createElement('span'), { className: 'swatch' });
      swatch.style.background = `#${methods[i].color.toString(16).padStart(6, '0')}`;
      const cell = row.insertCell();
      cell.append(swatch, document.createTextNode(key === 'original' ? 'Recorded cycle' : names[key]));
      row.insertCell().textContent = percent(vaf[key]);
    });
    const info = document.createElement('p');
    info.className = 'help';
    info.textContent = `${r.name}: gait cycle ${r.cycle.index + 1}, frames ${r.cycle.startFrame}–${r.cycle.endFrame - 1}. ` +
      'VAF = 1 − ‖X − X̂‖² / ‖X − row means‖² over this trial\'s rows.';
    const notes = r.notes.map((note) => Object.assign(document.createElement('p'), { className: 'help', textContent: note }));
    details.replaceChildren(table, info, ...notes);
  }

  show.addEventListener('click', compare);
  setTrials(null);
  return { setTrials };
}
