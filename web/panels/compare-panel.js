// The Compare tab: pick a trial of the last analysis, and one of its analysed cycles, and play, side by side and in sync, its
// recorded cycle, its anechoic reconstruction and its PCA reconstruction with as many sources
// (the paper's validation). Names and notes are set as text.
import { parts } from './dom.js';

// Okabe-Ito: recorded (grey-blue), anechoic (bluish green), PCA (vermillion).
const methods = [
  { key: 'original', color: 0xb8c4d0 },
  { key: 'anechoic', color: 0x009e73 },
  { key: 'pca', color: 0xd55e00 },
];

const percent = (v) => (Number.isFinite(v) ? `${(100 * v).toFixed(2)}%` : '—');

// present({actors, ...}) puts the walkers on the stage (presentation.js); r is compareTrial's answer.
export function wireCompare(root, { getClient, present, setStatus }) {
  const $ = parts(root);
  const picker = $('compare-trial');
  const cyclePicker = $('compare-cycle');
  const show = $('compare-show');
  const empty = $('compare-empty');
  const details = $('compare-details');

  let samplesOfTrial = []; // analysed cycles (rows of X / DoFs) per trial
  let selection = 'middle';

  // The cycles of the chosen trial: every kept cycle when the analysis used each as a row, else the one it used.
  function listCycles() {
    const count = picker.value === '' ? 0 : (samplesOfTrial[Number(picker.value)] ?? 0);
    const text = (k) => (selection === 'every' ? `Cycle ${k + 1} of ${count}` : selection === 'mean' ? 'Mean cycle' : 'Middle cycle');
    cyclePicker.replaceChildren(...Array.from({ length: count }, (_, k) => Object.assign(document.createElement('option'), { value: String(k), textContent: text(k) })));
    cyclePicker.disabled = count <= 1;
  }

  function setTrials(summary, settings = null) {
    const trials = summary?.cancelled ? [] : (summary?.trials ?? []);
    selection = settings?.selection ?? 'middle';
    samplesOfTrial = trials.map(() => 0);
    for (const t of trials.length ? summary.rowTrial : []) samplesOfTrial[t]++;
    samplesOfTrial = samplesOfTrial.map((rows) => rows / (summary?.dofs?.length || 1));
    const options = trials.map((t, i) => ({ t, i })).filter(({ t }) => t.usable).map(({ t, i }) => {
      const option = document.createElement('option');
      option.value = String(i);
      option.textContent = t.style ? `${t.name} (${t.style})` : t.name;
      return option;
    });
    picker.replaceChildren(...options);
    picker.disabled = show.disabled = options.length === 0;
    listCycles();
    empty.hidden = options.length > 0;
    empty.textContent = summary?.cancelled ? 'The last analysis was cancelled: run it to the end to compare.'
      : 'Run the analysis first (tab 2).';
    details.replaceChildren();
  }

  async function compare() {
    const trial = Number(picker.value);
    const sample = Number(cyclePicker.value) || 0;
    show.disabled = true;
    setStatus('Reconstructing the walks…');
    try {
      const r = await getClient().call('compareTrial', { trial, sample });
      const n = r.sources;
      const names = { original: 'Recorded', anechoic: `Anechoic, ${n} source${n === 1 ? '' : 's'}`, pca: `PCA, ${n} component${n === 1 ? '' : 's'}` };
      const vaf = { original: 1, anechoic: r.vaf.anechoic, pca: r.vaf.pca };
      // With several cycles per trial the walkers show one of them: their captions give that cycle's VAF.
      const several = r.sampleCount > 1;
      const cycleVaf = { original: 1, ...r.cycleVaf };
      const actors = methods.map(({ key, color }, i) => ({ skeleton: r.skeleton, motion: r.motions[i], color,
        label: key === 'original' ? names.original
          : several ? `${names[key]}\nVAF ${percent(cycleVaf[key])} (this cycle)` : `${names[key]}\nVAF ${percent(vaf[key])}` }));
      renderDetails(r, names, vaf, several ? cycleVaf : null);
      present({
        kind: 'compare', actors, loaded: 'compare',
        name: `compare_${r.name.replace(/\.bvh$/i, '')}_recorded-anechoic-pca`,
        info: `Compare ${r.name}: recorded, anechoic and PCA reconstructions of one gait cycle ` +
          `(${(r.motions[0].frameCount * r.motions[0].frameTime).toFixed(2)} s)`,
      });
      setStatus(`Comparing ${r.name}`);
      document.body.dataset.compare = r.name;
      document.body.dataset.compareCycle = String(r.cycle.index);
    } catch (error) {
      details.replaceChildren(Object.assign(document.createElement('p'), { className: 'summary', textContent: error.message }));
      setStatus('');
    } finally {
      show.disabled = false;
    }
  }

  function renderDetails(r, names, vaf, cycleVaf) {
    const table = document.createElement('table');
    table.className = 'compare-table';
    const head = table.createTHead().insertRow();
    for (const text of ['Left to right', 'Trial VAF', ...(cycleVaf ? ['Cycle VAF'] : [])]) head.append(Object.assign(document.createElement('th'), { scope: 'col', textContent: text }));
    const body = table.createTBody();
    methods.forEach(({ key }, i) => {
      const row = body.insertRow();
      row.dataset.method = key;
      const swatch = Object.assign(document.createElement('span'), { className: 'swatch' });
      swatch.style.background = `#${methods[i].color.toString(16).padStart(6, '0')}`;
      const cell = row.insertCell();
      cell.append(swatch, document.createTextNode(key === 'original' ? 'Recorded cycle' : names[key]));
      row.insertCell().textContent = percent(vaf[key]);
      if (cycleVaf) row.insertCell().textContent = percent(cycleVaf[key]);
    });
    const info = document.createElement('p');
    info.className = 'help';
    info.textContent = `${r.name}: ${r.sampleCount > 1 ? `analysed cycle ${r.sample + 1} of ${r.sampleCount} = ` : ''}gait cycle ${r.cycle.index + 1}, frames ${r.cycle.startFrame}–${r.cycle.endFrame - 1}. ` +
      `VAF = 1 − ‖X − X̂‖² / ‖X − row means‖² over this trial's rows${cycleVaf ? ' (Trial VAF) or this cycle\'s rows (Cycle VAF)' : ''}.`;
    const notes = r.notes.map((note) => Object.assign(document.createElement('p'), { className: 'help', textContent: note }));
    details.replaceChildren(table, info, ...notes);
  }

  picker.addEventListener('change', listCycles);
  show.addEventListener('click', compare);
  setTrials(null);
  return { setTrials };
}
