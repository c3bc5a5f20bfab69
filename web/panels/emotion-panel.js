// The Emotions tab: the sparse matrix C along the gamma path (the paper's Fig. 3) as a signed heat
// map in one of two views — the amplitude change per joint that the words quote (beside the same
// change measured on the data), or the entries of C per joint and source as in the paper — and
// the non-zero features in words.
import * as Plot from '@observablehq/plot';
import { showFigure, toCsv } from '../plots/figure.js';
import { plotStyle, legendStyle, widthFor } from '../plots/plot-style.js';
import { plotWidth } from './analysis-panel.js';

const views = {
  amplitude: 'Amplitude change per joint (as the words say it)',
  entries: 'Entries of C per joint and source (as the paper draws it)',
};
let chosenView = 'amplitude'; // kept while the page lives: a new analysis or γ keeps the view

const signed = (v, digits = 0) => `${v > 0 ? '+' : ''}${v.toFixed(digits)}`;
// As the words write a change: one decimal below 10% (so small changes do not read as "+0"), in
// degrees when the neutral amplitude is 0 (no percentage).
const changeText = (percent, degrees) => (Number.isFinite(percent) ? signed(percent, Math.abs(percent) < 9.95 ? 1 : 0) : `${signed(degrees, 1)}°`);

/** The labelled choice between the two views (radio buttons: arrow keys move between them). */
function viewSwitch(onChange) {
  const fieldset = document.createElement('fieldset');
  fieldset.className = 'view-switch';
  fieldset.append(Object.assign(document.createElement('legend'), { textContent: 'Heat map shows' }));
  for (const [value, text] of Object.entries(views)) {
    const input = Object.assign(document.createElement('input'), { type: 'radio', name: 'emotion-view', id: `emotion-view-${value}`, value });
    input.checked = value === chosenView;
    input.addEventListener('change', () => input.checked && onChange(value));
    const label = Object.assign(document.createElement('label'), { htmlFor: input.id, textContent: ` ${text}` });
    label.prepend(input);
    fieldset.append(label);
  }
  return fieldset;
}

// The joints in the data's order (hip, knee, ... as the analysis lists them), not alphabetical.
const dofOrder = (features) => features.styles[0]?.dofs.map((d) => d.name) ?? [];

function amplitudeFigure(holder, features, stem) {
  const rows = features.styles.flatMap((s) => s.dofs.map((d) => ({
    style: s.style, joint: d.name, zero: d.zero,
    changePercent: d.zero ? 0 : d.changePercent, changeDegrees: d.zero ? 0 : d.changeDegrees,
    measuredChangePercent: d.measuredChangePercent ?? NaN,
  })));
  const measured = rows.filter((r) => Number.isFinite(r.measuredChangePercent));
  const limit = Math.max(5, ...rows.flatMap((r) => [r.changePercent, r.measuredChangePercent]).map(Math.abs).filter(Number.isFinite));
  showFigure(holder, {
    title: 'Amplitude change relative to neutral (Fig. 3)',
    help: 'Per joint and style, the change of the RMS amplitude of the modelled cycle, in percent, as the words below quote it. ' +
      'Orange: the style raises it; purple: lowers it; empty: not selected at this γ. γ selects the effects; their sizes are refitted without ' +
      'the penalty (relaxed lasso) and computed with each style’s own delays.' +
      (measured.length ? ' In brackets: the same change measured directly on the style’s rows of the data.' : ''),
    fileStem: `emotion-amplitude_${stem}`,
    csv: () => toCsv(rows),
    render: () => Plot.plot({
      // Cells wide and high enough for "+31" over "(+30.5)" at 14 px; more joints widen the plot (it scrolls).
      width: widthFor(plotWidth() + 10, dofOrder(features).length, 60, 80), height: 110 + 46 * features.styles.length, marginLeft: 70, marginBottom: 110,
      style: plotStyle,
      x: { label: null, tickRotate: -45, domain: dofOrder(features) }, y: { label: null, domain: features.styles.map((s) => s.style) },
      color: { type: 'diverging', scheme: 'PuOr', domain: [-limit, limit], legend: true, label: 'amplitude change (%)', style: legendStyle },
      marks: [
        Plot.cell(rows.filter((r) => !r.zero), { x: 'joint', y: 'style', fill: 'changePercent', inset: 0.5 }),
        Plot.cell(rows.filter((r) => r.zero), { x: 'joint', y: 'style', stroke: '#30363e', inset: 1 }),
        Plot.text(rows.filter((r) => !r.zero), { x: 'joint', y: 'style', text: (d) => changeText(d.changePercent, d.changeDegrees), dy: measured.length ? -8 : 0,
          fill: (d) => (Math.abs(d.changePercent) > 0.6 * limit ? 'white' : 'black') }),
        // The measurement sits under the model's number, or alone in the middle of an unselected cell.
        Plot.text(measured.filter((r) => !r.zero), { x: 'joint', y: 'style', text: (d) => `(${changeText(d.measuredChangePercent)})`, dy: 9,
          fill: (d) => (Math.abs(d.changePercent) > 0.6 * limit ? 'white' : 'black') }),
        Plot.text(measured.filter((r) => r.zero), { x: 'joint', y: 'style', text: (d) => `(${changeText(d.measuredChangePercent)})`, fill: '#a7adb7' }),
      ],
    }),
  });
}

function entriesFigure(holder, features, sources, stem) {
  const rows = features.styles.flatMap((s) => s.dofs.flatMap((d) => Array.from({ length: sources }, (_, j) => ({
    style: s.style, joint: d.name, source: `s${j + 1}`, entry: d.sourceZero[j] ? 0 : d.sourceEffects[j], zero: Boolean(d.sourceZero[j]),
  }))));
  const limit = Math.max(1e-9, ...rows.map((r) => Math.abs(r.entry)));
  showFigure(holder, {
    title: 'Emotion matrix C per joint and source (Fig. 3)',
    help: 'Each style’s change of the mixing weight of every joint and source (C = the style’s weights − neutral, degrees per unit source), ' +
      'as the paper draws it. Orange: the weight grows; purple: it shrinks; empty: exactly 0 at this γ (the L1 penalty removed it).',
    fileStem: `emotion-matrix-C_${stem}`,
    csv: () => toCsv(rows),
    render: () => Plot.plot({
      width: widthFor(plotWidth() + 10, dofOrder(features).length, 46, 130), height: 110 + 22 * sources * features.styles.length, marginLeft: 70, marginRight: 60,
      marginBottom: 110, style: plotStyle,
      x: { label: null, tickRotate: -45, domain: dofOrder(features) }, y: { label: null }, fy: { label: null, domain: features.styles.map((s) => s.style) },
      color: { type: 'diverging', scheme: 'PuOr', domain: [-limit, limit], legend: true, label: 'C entry (° per unit source)', style: legendStyle },
      marks: [
        Plot.cell(rows.filter((r) => !r.zero), { x: 'joint', y: 'source', fy: 'style', fill: 'entry', inset: 0.5 }),
        Plot.cell(rows.filter((r) => r.zero), { x: 'joint', y: 'source', fy: 'style', stroke: '#30363e', inset: 1 }),
        Plot.text(rows.filter((r) => !r.zero), { x: 'joint', y: 'source', fy: 'style', text: (d) => signed(d.entry, 1),
          fill: (d) => (Math.abs(d.entry) > 0.6 * limit ? 'white' : 'black') }),
      ],
    }),
  });
}

/**
 * emotion: {gammas, selectedIndex, featuresByGamma: [{styles: [{style, dofs: [...]}], description}],
 *           nonZeroCounts, delaySummary, crossValidated, warnings: string[]}
 */
export function renderEmotions(container, emotion, { onGamma } = {}) {
  container.replaceChildren();
  const controls = document.createElement('div');
  controls.className = 'row';
  const label = document.createElement('label');
  label.htmlFor = 'gamma';
  const slider = document.createElement('input');
  slider.type = 'range';
  slider.id = 'gamma';
  slider.min = '0';
  slider.max = String(emotion.gammas.length - 1);
  slider.step = '1';
  // Slider runs from strong (left, sparse) to weak regularisation (right): index 0 is gammaMax.
  slider.value = String(emotion.selectedIndex);
  controls.append(label, slider);
  const heat = document.createElement('div');
  const words = document.createElement('ul');
  words.className = 'feature-words';
  const delays = document.createElement('p');
  delays.className = 'help';
  delays.textContent = `Delays: ${emotion.delaySummary}`;
  // Where the data cannot answer (one file, or one actor per style), above the features.
  const warnings = document.createElement('ul');
  warnings.className = 'emotion-warnings';
  warnings.replaceChildren(...(emotion.warnings ?? []).map((w) => Object.assign(document.createElement('li'), { textContent: `Warning: ${w}` })));
  const sources = emotion.featuresByGamma[0]?.styles[0]?.dofs[0]?.sourceEffects?.length ?? 0;
  const draw = () => {
    const index = Number(slider.value);
    const stem = `gamma-${emotion.gammas[index].toPrecision(3)}`;
    if (chosenView === 'entries' && sources > 0) entriesFigure(heat, emotion.featuresByGamma[index], sources, stem);
    else amplitudeFigure(heat, emotion.featuresByGamma[index], stem);
  };
  container.append(controls, viewSwitch((view) => { chosenView = view; draw(); }), warnings, heat, words, delays);

  const show = (index) => {
    const features = emotion.featuresByGamma[index];
    const gamma = emotion.gammas[index];
    label.textContent = `Sparsity γ = ${gamma.toPrecision(3)}${index === emotion.selectedIndex ? (emotion.crossValidated ? ' (cross-validated)' : ' (chosen)') : ''} · ${emotion.nonZeroCounts[index]} non-zero`;
    draw();
    words.replaceChildren(...features.description.map((line) => Object.assign(document.createElement('li'), { textContent: line })));
    onGamma?.(index);
  };
  slider.addEventListener('input', () => show(Number(slider.value)));
  show(emotion.selectedIndex);
}
